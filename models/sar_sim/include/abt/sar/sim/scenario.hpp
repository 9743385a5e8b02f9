#pragma once
/// A scenario for the mission simulator: the flight layer's scenario
/// (abt/sar/flight/scenario.hpp) and the file's `world` section, the truth the
/// planner does not see: the victim's named sites, the look-alikes, the wind
/// and the GNSS error (world.hpp). Every value is checked when the file is
/// read; a bad one is reported with the file, the line and the key.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "abt/sar/flight/scenario.hpp"
#include "abt/sar/sim/world.hpp"

namespace abt::sar {

struct SimScenario : Scenario {
  WorldSettings world;  ///< the simulated world (`world:`)
};

/// Reads and checks a scenario file with its world section: a site must be
/// one where the victim can lie (victim_site_fault), and a look-alike must be
/// within the camera's reach of the area (beyond_camera_reach in
/// abt/sar/flight/scenario.hpp). Throws abt::InvalidArgument naming the
/// file, line, column and key.
[[nodiscard]] SimScenario load_sim_scenario(const std::filesystem::path& path);

/// The same from text; `source` names it in messages and `base` resolves
/// relative paths.
[[nodiscard]] SimScenario parse_sim_scenario(std::string_view yaml, std::string_view source,
                                             const std::filesystem::path& base = {});

/// Why the victim cannot lie at `position` (local metres): "is not finite",
/// "is outside the survey area", or "is inside the obstacle 'tree'" (the
/// occupancy map is occupied there kVictimBodyHeight above the ground; the
/// obstacle named is the scenario's shape there, or "an obstacle of the
/// occupancy map" for an OctoMap file). The victim's own size is not
/// counted: a site beside an obstacle is fine. nullopt when it can lie there.
[[nodiscard]] std::optional<std::string> victim_site_fault(const Scenario& scenario,
                                                           const Eigen::Vector2d& position);

/// The paper's field trial with its world (the built-in scenario).
[[nodiscard]] SimScenario default_sim_scenario();

/// `scenario` with the world section of the file it was read from
/// (Scenario::source; "<built-in>": the built-in scenario's), for simulating
/// a flight whose scenario came from elsewhere (an onboard configuration,
/// with its payload's camera). Throws abt::InvalidArgument as
/// load_sim_scenario does.
[[nodiscard]] SimScenario with_world(const Scenario& scenario);

}  // namespace abt::sar
