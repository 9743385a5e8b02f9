#pragma once
/// The onboard runtime: the paper's flight modes run in real time against a
/// vehicle, through three small interfaces that a binding implements (ROS in
/// examples/ros, the mission simulator in sim_vehicle.hpp):
///
/// - a PoseSource: the autopilot's position estimate, with its time stamp;
/// - a DetectorSource: the detector's frames, each with its detections (a
///   frame with none counts too: the confidence is the share of positive
///   frames);
/// - a SetpointSink: the position the autopilot is to fly to and hold.
///
/// Time comes from a RuntimeClock, so that a simulation (or ROS simulated
/// time) can run faster than the wall clock; the planner's deadline is always
/// wall-clock time, because that is what computing takes.
///
/// The loop (OnboardPlanner::run) polls the sources every `tick` seconds of
/// the clock and, in the planner's steps: flies the step's action for
/// time_step, forms the observation from the step's frames (the observation
/// server of mission.hpp), updates the belief and plans, and sends the next
/// action's setpoint. Its guarantees (docs/INTEGRATION.md, "Faults"):
///
/// - the planner answers within `step_deadline` of wall time from the
///   observation: planning runs on a worker thread, and when it is late the
///   UAV is told to hover and the step is recorded as late;
/// - a stale pose (older than `max_pose_age`), a silent detector (fewer frames
///   than `min_frame_share` of those expected in a step), or malformed input
///   (a non-finite position, a pixel outside the image, a score outside
///   [0, 1]) makes the UAV hold its position, and the fault is recorded with
///   its reason; after `max_hold` seconds of faults in a row the run ends;
/// - every setpoint passes a SetpointGuard: nothing leaves the survey polygon
///   or the altitude limits, whatever the planner says.
///
/// The library never blocks longer than the clock tells it to and never
/// prints; what happened is in the OnboardRecord, and an OnboardObserver
/// hears of each event as it happens.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <stop_token>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "abt/sar/detector.hpp"
#include "abt/sar/mission.hpp"
#include "abt/sar/scenario.hpp"
#include "abt/sar/victim_search.hpp"

namespace abt::sar {

/// The autopilot's position estimate in the scenario's local frame (x east,
/// y north, z up from the ground; m), stamped in the runtime clock's seconds.
struct PoseReading {
  double stamp = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

class PoseSource {
 public:
  virtual ~PoseSource() = default;
  /// The newest pose; nullopt while none has arrived.
  [[nodiscard]] virtual std::optional<PoseReading> latest_pose() = 0;
};

class DetectorSource {
 public:
  virtual ~DetectorSource() = default;
  /// Every frame that arrived since the last call, oldest first. Frame::time
  /// is the frame's stamp on the runtime clock; Detection::source is ignored.
  [[nodiscard]] virtual std::vector<Frame> take_frames() = 0;
};

class SetpointSink {
 public:
  virtual ~SetpointSink() = default;
  /// The position (local frame) the autopilot is to fly to and hold until
  /// the next one. The loop sends one at least every step; a binding streams
  /// the latest to the autopilot at the rate the autopilot needs.
  virtual void send(const Eigen::Vector3d& setpoint) = 0;
};

class RuntimeClock {
 public:
  virtual ~RuntimeClock() = default;
  /// Seconds on this clock (any origin).
  [[nodiscard]] virtual double now() = 0;
  /// Returns at `time` or later, or sooner when `stop` is requested.
  virtual void sleep_until(double time, std::stop_token stop) = 0;
};

/// std::chrono::steady_clock in seconds: the clock of a real flight.
class SteadyClock final : public RuntimeClock {
 public:
  [[nodiscard]] double now() override;
  void sleep_until(double time, std::stop_token stop) override;
};

/// Keeps setpoints inside the survey polygon, `margin` in from its edges, and
/// inside [z_min, z_max].
class SetpointGuard {
 public:
  enum class Action : std::uint8_t {
    passed,   ///< inside the limits: sent as asked
    clamped,  ///< moved to the nearest point inside the limits
    held,     ///< not finite: the last setpoint is held instead
  };
  struct Result {
    Eigen::Vector3d setpoint = Eigen::Vector3d::Zero();
    Action action = Action::passed;
  };

  /// Throws abt::InvalidArgument for fewer than three corners, a non-finite
  /// value, z_min >= z_max, a negative margin, or a polygon with no point
  /// `margin` inside its edges.
  SetpointGuard(std::vector<Eigen::Vector2d> area, double z_min, double z_max, double margin = 0.5);

  /// What may be sent for `wanted`; a non-finite one holds the last result
  /// (before any, the guard's anchor point: inside the polygon, at z_min).
  [[nodiscard]] Result apply(const Eigen::Vector3d& wanted);
  /// Whether `p` is inside the limits (the margin included).
  [[nodiscard]] bool admits(const Eigen::Vector3d& p) const;
  /// A point well inside the polygon.
  [[nodiscard]] const Eigen::Vector2d& anchor() const { return anchor_; }

 private:
  [[nodiscard]] bool inside(const Eigen::Vector2d& p) const;
  [[nodiscard]] Eigen::Vector2d into_area(const Eigen::Vector2d& p) const;

  std::vector<Eigen::Vector2d> area_;
  double z_min_;
  double z_max_;
  double margin_;
  Eigen::Vector2d anchor_ = Eigen::Vector2d::Zero();
  std::optional<Eigen::Vector3d> last_;
};

/// The belief and the planning of the loop's planner steps. AbtPlanner is the
/// real one (ABT on the VictimSearchModel); tests wrap it to make it slow.
/// The loop calls one method at a time, never two at once.
class SearchPlanner {
 public:
  virtual ~SearchPlanner() = default;
  /// Starts planning anew: the UAV at `uav` (inside the area and altitude
  /// limits), the victim as `prior` says, `seen` the ground seen so far, a
  /// horizon of `max_steps` planner steps (and t_max); then the boot
  /// planning, until its budget is spent or `stop`.
  virtual void start(const VictimPrior& prior, const Eigen::Vector3d& uav,
                     std::shared_ptr<const FootprintMap> seen, std::size_t max_steps,
                     std::stop_token stop) = 0;
  /// The action to fly next (hover when the planner has none).
  [[nodiscard]] virtual Move best_action() const = 0;
  struct StepResult {
    std::string update;  ///< the update's status ("ok", "replenished", ..., "depleted")
    bool depleted = false;
    std::size_t episodes = 0;
    std::size_t particles = 0;
    std::size_t episodes_repaired = 0;
    double update_ms = 0.0;
    double repair_ms = 0.0;
  };
  /// The belief update for `action` flown and `o` seen, the repair for the
  /// ground seen during the step, then planning until `deadline` (wall
  /// clock) or `stop`.
  virtual StepResult step(Move action, const SearchObservation& o,
                          std::span<const SearchChange> seen,
                          std::chrono::steady_clock::time_point deadline, std::stop_token stop) = 0;
  /// The share of the belief's particles without a victim.
  [[nodiscard]] virtual double absent_share() const = 0;
  /// The planner's model (for setpoints and the obstacle flag).
  [[nodiscard]] virtual const VictimSearchModel& model() const = 0;
};

/// ABT (abt::Solver) on the VictimSearchModel, with the budget of `budget`:
/// episode counts when its wall fields are zero (each capped by the step's
/// deadline), else wall-clock time.
class AbtPlanner final : public SearchPlanner {
 public:
  AbtPlanner(const Scenario& scenario, PlannerBudget budget, std::uint64_t seed);
  ~AbtPlanner() override;
  AbtPlanner(const AbtPlanner&) = delete;
  AbtPlanner& operator=(const AbtPlanner&) = delete;

  void start(const VictimPrior& prior, const Eigen::Vector3d& uav,
             std::shared_ptr<const FootprintMap> seen, std::size_t max_steps,
             std::stop_token stop) override;
  [[nodiscard]] Move best_action() const override;
  StepResult step(Move action, const SearchObservation& o, std::span<const SearchChange> seen,
                  std::chrono::steady_clock::time_point deadline, std::stop_token stop) override;
  [[nodiscard]] double absent_share() const override;
  [[nodiscard]] const VictimSearchModel& model() const override;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

struct OnboardSettings {
  /// The flight mode, the detector (its frame rate sets the frames expected),
  /// the planner's budget and the hybrid mode's inspection settings.
  /// `autopilot.acceptance_radius` is the survey's waypoint radius; the
  /// autopilot's other fields are the vehicle's, not the loop's.
  MissionSettings mission;
  /// Wall time from an observation to the next setpoint (a hard bound).
  std::chrono::milliseconds step_deadline{1000};
  /// Wall time the boot planning may take (a hard bound).
  std::chrono::milliseconds boot_deadline{5000};
  double tick = 0.1;                 ///< s of the clock between polls of the sources
  double max_pose_age = 0.5;         ///< s: an older pose is stale
  double min_frame_share = 0.5;      ///< of frame_rate * time_step, per planner step
  double max_hold = 30.0;            ///< s of faults in a row before the run ends
  double first_pose_timeout = 30.0;  ///< s to wait for the first pose
  double guard_margin = 0.5;         ///< m: setpoints stay this far inside the polygon
  /// Throws abt::InvalidArgument naming the field after `where`.
  void validate(std::string_view where = "onboard") const;
};

/// What an onboard program runs: the scenario, the loop's settings and the
/// planner's seed. The YAML format is documented in docs/INTEGRATION.md and
/// shown in examples/ros/config/; every key is optional:
///
///     scenario: trial.yaml      # relative to this file; omitted: the built-in
///     mode: hybrid              # mission | offboard | hybrid
///     detector: rgb             # a shipped profile, or a profile file
///     seed: 1
///     planner: {boot_episodes, step_episodes, boot_wall_ms, step_wall_ms,
///               exploration, particles, max_depth}
///     hybrid: {inspection_absent_probability, discard_belief, max_inspection_steps}
///     onboard: {step_deadline_ms, boot_deadline_ms, tick, max_pose_age,
///               min_frame_share, max_hold, first_pose_timeout, guard_margin,
///               acceptance_radius}
struct OnboardConfig {
  Scenario scenario;
  OnboardSettings settings;
  std::uint64_t seed = 1;
};

/// Reads and checks an onboard configuration file; errors name the file,
/// line, column and key, as scenario files do (abt::InvalidArgument).
[[nodiscard]] OnboardConfig load_onboard_config(const std::filesystem::path& path);
/// The same from text; `source` names it in messages, `base` resolves paths.
[[nodiscard]] OnboardConfig parse_onboard_config(std::string_view yaml, std::string_view source,
                                                 const std::filesystem::path& base = {});
/// The built-in scenario with the default settings.
[[nodiscard]] OnboardConfig default_onboard_config();

/// Something the loop did that the vehicle's operator should know about.
struct FaultRecord {
  double time = 0.0;
  std::string reason;  ///< "pose stale (0.8 s old)", "planner late (1203 ms)", ...
};

struct SetpointRecord {
  double time = 0.0;
  Eigen::Vector3d wanted = Eigen::Vector3d::Zero();  ///< what the loop asked for
  Eigen::Vector3d sent = Eigen::Vector3d::Zero();    ///< what the guard let through
  SetpointGuard::Action guard = SetpointGuard::Action::passed;
};

struct OnboardRecord {
  /// The flight as the simulator records it (the truth fields stay empty:
  /// the loop does not know where the victim is): steps, reports,
  /// inspections, detections, the path as reported, the end reason.
  RunRecord run;
  std::vector<FaultRecord> faults;
  std::vector<SetpointRecord> setpoints;
  std::size_t late_steps = 0;  ///< steps whose planning missed the deadline
  /// The longest wall time from an observation to the setpoint sent (ms).
  double max_response_ms = 0.0;
};

/// Hears of the loop's events as they happen (a binding logs or publishes
/// them); every method has an empty default. Called on the loop's thread.
class OnboardObserver {
 public:
  virtual ~OnboardObserver() = default;
  virtual void on_fault(const FaultRecord&) {}
  virtual void on_step(const StepRecord&) {}
  virtual void on_report(const VictimReport&) {}
};

class OnboardPlanner {
 public:
  /// Validates the settings and the scenario's limits; throws
  /// abt::InvalidArgument. The planner defaults to AbtPlanner seeded by `seed`.
  OnboardPlanner(Scenario scenario, OnboardSettings settings, std::uint64_t seed = 1);
  OnboardPlanner(Scenario scenario, OnboardSettings settings,
                 std::unique_ptr<SearchPlanner> planner);
  ~OnboardPlanner();
  OnboardPlanner(const OnboardPlanner&) = delete;
  OnboardPlanner& operator=(const OnboardPlanner&) = delete;

  /// Flies the mode until it ends (a confirmed victim, the survey or area
  /// covered, t_max, `max_hold` of faults) or `stop` is requested, then
  /// returns what happened. The sources and the sink are used on the
  /// calling thread only. Throws only for misuse (it was run before).
  [[nodiscard]] OnboardRecord run(PoseSource& pose, DetectorSource& detector, SetpointSink& sink,
                                  RuntimeClock& clock, std::stop_token stop = {},
                                  OnboardObserver* observer = nullptr);

 private:
  class Loop;
  Scenario scenario_;
  OnboardSettings settings_;
  std::unique_ptr<SearchPlanner> planner_;
  bool ran_ = false;
};

}  // namespace abt::sar
