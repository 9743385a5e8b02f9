#pragma once
/// The flight controller: the paper's three flight modes (flight.hpp),
/// written once, flown against a vehicle's interfaces (vehicle.hpp). The
/// mission simulator runs it against the simulated UAV on simulated time with
/// episode budgets (abt/sar/sim/mission.hpp); an onboard binding runs it
/// against a real autopilot, the wall clock and hard deadlines (examples/ros).
///
/// The controller polls the sources every `tick` seconds of the clock and,
/// in the planner's steps: flies the step's action for time_step, forms the
/// observation from the step's frames (the observation server), updates the
/// belief and plans, and sends the next action's setpoint. Its guarantees
/// (docs/INTEGRATION.md, "Faults"):
///
/// - with `hard_deadlines`, the planner answers within `step_deadline` of wall
///   time from the observation: planning runs on a worker thread, and when it
///   is late the UAV is told to hover and the step is recorded as late;
///   without, the planner runs on the calling thread and is waited for (a
///   simulated clock does not move meanwhile, so a run is reproducible);
/// - a stale pose (older than `max_pose_age`), a silent detector (fewer frames
///   than `min_frame_share` of those expected in a step), or malformed input
///   (a non-finite position, a pixel outside the image, a score outside
///   [0, 1]) makes the UAV hold its position, and the fault is recorded with
///   its reason; after `max_hold` seconds of faults in a row the flight ends;
/// - every setpoint and survey waypoint passes a SetpointGuard: nothing
///   leaves the survey polygon or the altitude limits, whatever the planner
///   says.
///
/// The library never blocks longer than the clock tells it to and never
/// prints; what happened is in the ControllerRecord, and a ControllerObserver
/// hears of each event as it happens.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stop_token>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "abt/sar/flight/flight.hpp"
#include "abt/sar/flight/guard.hpp"
#include "abt/sar/flight/planner.hpp"
#include "abt/sar/flight/scenario.hpp"
#include "abt/sar/flight/vehicle.hpp"

namespace abt::sar {

struct ControllerSettings {
  /// The flight mode, the detector (its frame rate sets the frames expected),
  /// the planner's budget, the survey and the hybrid mode's inspection settings.
  FlightSettings flight;
  /// Planning on a worker thread against the two deadlines below (onboard);
  /// false: on the calling thread, waited for (the simulator).
  bool hard_deadlines = true;
  /// Wall time from an observation to the next setpoint (a hard bound).
  std::chrono::milliseconds step_deadline{1000};
  /// Wall time the boot planning may take (a hard bound).
  std::chrono::milliseconds boot_deadline{5000};
  double tick = 0.1;                 ///< s of the clock between polls of the sources
  double max_pose_age = 0.5;         ///< s: an older pose is stale
  double min_frame_share = 0.5;      ///< of frame_rate * time_step, per planner step
  double max_hold = 30.0;            ///< s of faults in a row before the flight ends
  double first_pose_timeout = 30.0;  ///< s to wait for the first pose
  double guard_margin = 0.5;         ///< m: setpoints stay this far inside the polygon
  /// Throws abt::InvalidArgument naming the field after `where`.
  void validate(std::string_view where = "onboard") const;
};

/// Something the controller did that the vehicle's operator should know about.
struct FaultRecord {
  double time = 0.0;
  std::string reason;  ///< "pose stale (0.8 s old)", "planner late (1203 ms)", ...
};

struct SetpointRecord {
  double time = 0.0;
  Eigen::Vector3d wanted = Eigen::Vector3d::Zero();  ///< what the controller asked for
  Eigen::Vector3d sent = Eigen::Vector3d::Zero();    ///< what the guard let through
  SetpointGuard::Action guard = SetpointGuard::Action::passed;
};

struct ControllerRecord {
  /// The flight: steps, reports, inspections, detections, the path as
  /// reported, the end reason.
  FlightRecord run;
  std::vector<FaultRecord> faults;
  std::vector<SetpointRecord> setpoints;
  std::size_t late_steps = 0;  ///< steps whose planning missed the deadline
  /// The longest wall time from an observation to the setpoint sent (ms).
  double max_response_ms = 0.0;
};

/// Hears of the controller's events as they happen (a binding logs or
/// publishes them); every method has an empty default. Called on the
/// controller's thread.
class ControllerObserver {
 public:
  virtual ~ControllerObserver() = default;
  virtual void on_fault(const FaultRecord&) {}
  virtual void on_step(const StepRecord&) {}
  virtual void on_report(const VictimReport&) {}
  /// A point of the path, every 0.5 s of the clock (also when the record
  /// keeps no trace).
  virtual void on_path(const PathSample&) {}
};

class FlightController {
 public:
  /// Validates the settings and the scenario's limits; throws
  /// abt::InvalidArgument. The planner defaults to AbtPlanner seeded by `seed`.
  FlightController(Scenario scenario, ControllerSettings settings, std::uint64_t seed = 1);
  FlightController(Scenario scenario, ControllerSettings settings,
                   std::unique_ptr<SearchPlanner> planner);
  ~FlightController();
  FlightController(const FlightController&) = delete;
  FlightController& operator=(const FlightController&) = delete;

  /// Flies the mode until it ends (a confirmed victim, the survey or area
  /// covered, t_max, `max_hold` of faults) or `stop` is requested, then
  /// returns what happened. The vehicle's interfaces are used on the calling
  /// thread only. Throws only for misuse (it was run before).
  [[nodiscard]] ControllerRecord run(const VehicleLink& vehicle, std::stop_token stop = {},
                                     ControllerObserver* observer = nullptr);
  /// The same for a vehicle without a waypoint mission.
  [[nodiscard]] ControllerRecord run(PoseSource& pose, DetectorSource& detector,
                                     SetpointSink& sink, RuntimeClock& clock,
                                     std::stop_token stop = {},
                                     ControllerObserver* observer = nullptr);

 private:
  class Loop;
  Scenario scenario_;
  ControllerSettings settings_;
  std::unique_ptr<SearchPlanner> planner_;
  bool ran_ = false;
};

}  // namespace abt::sar
