#pragma once
/// A simulated survey mission: the flight controller
/// (abt/sar/flight/controller.hpp) flies the simulated UAV (vehicle.hpp) in
/// one of the paper's three flight modes, on simulated time; the planner runs
/// on the simulator's thread with episode budgets (reproducible: the
/// evaluation's setting) or, with the planner budget's wall fields set,
/// against the wall clock. The run is then scored against the truth (Sec.
/// results): a report within the match radius of the victim is a true
/// positive, a report elsewhere a false positive, no report at the victim a
/// false negative.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "abt/sar/flight/flight.hpp"
#include "abt/sar/sim/autopilot.hpp"
#include "abt/sar/sim/scenario.hpp"

namespace abt::sar {

/// A flight mode's settings with the simulated vehicle's.
struct MissionSettings : FlightSettings {
  /// The simulated autopilot; it passes waypoints at the flight's
  /// acceptance_radius (the field of the same name here is not used).
  AutopilotSettings autopilot;
  /// s: the simulation step of the autopilot and the wind, and the period at
  /// which the controller polls the vehicle.
  double control_period = 0.1;
  /// Throws abt::InvalidArgument naming the field after `where`.
  void validate(std::string_view where = "mission") const;
};

/// A flight with its truth and the paper's outcome.
struct RunRecord : FlightRecord {
  std::string site;  ///< the victim's site name ("L1", "random", ...)
  std::uint64_t seed = 0;
  std::optional<Eigen::Vector2d> victim;  ///< the truth
  double mean_wind = 0.0;                 ///< m/s
  double distance = 0.0;                  ///< m flown
  bool crashed = false;
  bool true_positive = false;
  bool false_positive = false;
  bool false_negative = false;
  /// Time of the first true report (mission mode: the survey's end, when
  /// the recorded detections are read, as in the paper).
  std::optional<double> time_to_locate;
  /// Planner steps that ended with the victim inside the camera's footprint
  /// at the reported pose, and of them those that reported no detection:
  /// what DetectorProfile::miss_probability is fitted to.
  std::size_t steps_over_victim = 0;
  std::size_t silent_over_victim = 0;
  /// The (reported height m, measured confidence) of the steps over the
  /// victim that reported a detection: what DetectorProfile::
  /// planner_confidence is fitted to.
  std::vector<std::pair<double, double>> confidence_over_victim;
};

/// The paper's outcome of `run`'s reports against its victim: sets the
/// true/false positive and false negative flags and the time to locate.
void score_reports(RunRecord& run, double match_radius);

/// Sets `run`'s steps_over_victim, silent_over_victim and
/// confidence_over_victim from its planner
/// steps, with the footprint of `camera` at each step's reported pose.
void count_steps_over_victim(RunRecord& run, const Camera& camera, double yaw);

/// Runs one mission. The victim is at `victim` (nullopt: none); `site`
/// names it in the record. The path in the record is the truth. Throws
/// abt::InvalidArgument for invalid settings. The world (sites,
/// look-alikes, wind, GNSS) is the scenario's.
[[nodiscard]] RunRecord run_mission(const SimScenario& scenario, const MissionSettings& settings,
                                    std::optional<Eigen::Vector2d> victim, std::string site,
                                    std::uint64_t seed);

}  // namespace abt::sar
