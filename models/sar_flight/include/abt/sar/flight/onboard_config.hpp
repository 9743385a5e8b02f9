#pragma once
/// What an onboard program runs: the scenario, the flight controller's
/// settings and the planner's seed, read from one YAML file. The format is
/// documented in docs/INTEGRATION.md and shown in models/sar_flight/onboard/;
/// every key is optional:
///
///     scenario: trial.yaml      # relative to this file; omitted: the built-in
///     mode: hybrid              # mission | offboard | hybrid
///     detector: rgb             # a shipped profile, or a profile file
///     preset: revised           # revised | paper: the planner preset (preset.hpp)
///     seed: 1
///     planner: {boot_episodes, step_episodes, boot_wall_ms, step_wall_ms,
///               exploration, particles, max_depth}
///     hybrid: {inspection_absent_probability, discard_belief, max_inspection_steps,
///              end_at_confirmation}
///     onboard: {step_deadline_ms, boot_deadline_ms, tick, max_pose_age,
///               min_frame_share, max_hold, first_pose_timeout, guard_margin,
///               acceptance_radius}

#include <cstdint>
#include <filesystem>
#include <string_view>

#include "abt/sar/flight/controller.hpp"
#include "abt/sar/flight/preset.hpp"
#include "abt/sar/flight/scenario.hpp"

namespace abt::sar {

struct OnboardConfig {
  /// The scenario, its planner settings under `preset` for the detector.
  Scenario scenario;
  ControllerSettings settings;
  std::uint64_t seed = 1;
  PlannerPreset preset = PlannerPreset::revised;
};

/// Reads and checks an onboard configuration file; errors name the file,
/// line, column and key, as scenario files do (abt::InvalidArgument).
[[nodiscard]] OnboardConfig load_onboard_config(const std::filesystem::path& path);
/// The same from text; `source` names it in messages, `base` resolves paths.
[[nodiscard]] OnboardConfig parse_onboard_config(std::string_view yaml, std::string_view source,
                                                 const std::filesystem::path& base = {});
/// The built-in scenario with the default settings.
[[nodiscard]] OnboardConfig default_onboard_config();

}  // namespace abt::sar
