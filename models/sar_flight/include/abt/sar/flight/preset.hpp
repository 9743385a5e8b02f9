#pragma once
/// Planner presets: the paper's configuration, and this project's revision of
/// it where the paper's falls short in the mission simulator (docs/SAR.md,
/// "Presets", has the measurements behind each change).
///
/// - `paper`: the planner's settings exactly as the scenario gives them (the
///   shipped field trial gives Sandino et al.'s Tab. initial_conds and
///   reward_vars), so that the paper's tables can be reproduced;
/// - `revised` (the default): the same, with two changes:
///   - the confirmation threshold zeta is the detector's own
///     (`DetectorProfile::confirmation_threshold`): the share of a step's
///     frames that its payload delivers over a victim in view in the
///     trials' strongest wind, where the paper's 0.85 is out of reach;
///   - the confirmation bonus r_conf is raised to at least 2 r_dtc / (1 -
///     gamma), the most that hovering over a detected victim can ever earn
///     under Algorithm 1, so that confirming is never worth less than
///     hovering short of the threshold (with the paper's 50, hovering low is
///     worth about ten times more).

#include <cstdint>
#include <string_view>

#include "abt/sar/flight/detection.hpp"
#include "abt/sar/victim_search.hpp"

namespace abt::sar {

enum class PlannerPreset : std::uint8_t { paper, revised };

[[nodiscard]] std::string_view to_string(PlannerPreset preset);

/// "paper" or "revised"; throws abt::InvalidArgument naming `where` (when
/// not empty) and the value otherwise.
[[nodiscard]] PlannerPreset parse_planner_preset(std::string_view text, std::string_view where);

/// The planner's settings under `preset` for the payload of `detector`,
/// from the scenario's `settings` (see above). Throws abt::InvalidArgument
/// when the revised preset meets a detector whose confirmation threshold is
/// not above the planner's zeta_min.
[[nodiscard]] SearchSettings preset_settings(const SearchSettings& settings,
                                             const DetectorProfile& detector, PlannerPreset preset);

}  // namespace abt::sar
