#pragma once
/// The paper's three flight modes (Sec. Flight Modes) as data: their
/// settings, the planner's budget, the observation server that turns a
/// step's frames into the planner's observation, and the record of a flight.
/// The flight controller (controller.hpp) flies them; the mission simulator
/// (abt/sar/sim/mission.hpp) and an onboard binding are two uses of it.
///
/// - mission: the lawnmower at the survey altitude and speed; every detection
///   is recorded, and the victims reported are the clusters of detections.
/// - offboard: from the start corner, the planner over the whole area: boot
///   planning, then every time step an action, the frames of the step
///   aggregated into an observation, a belief update and planning for the
///   next step; until the measured confidence reaches the threshold (the
///   victim is reported at the observation's estimate), the area is covered,
///   or t_max.
/// - hybrid: the lawnmower until a detection; the planner then inspects the
///   detection's footprint (a prior over that footprint, with a probability
///   that the detection was false) until it confirms, discards (the belief
///   holds the victim absent with at least `discard_belief`) or runs out of
///   inspection steps; the survey then resumes where it was left, until it
///   is flown (or, with `end_at_confirmation`, the flight ends at the first
///   confirmation).

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "abt/sar/flight/detection.hpp"
#include "abt/sar/flight/scenario.hpp"
#include "abt/sar/victim_search.hpp"

namespace abt::sar {

enum class FlightMode : std::uint8_t { mission, offboard, hybrid };

[[nodiscard]] std::string_view to_string(FlightMode mode);
/// "mission", "offboard" or "hybrid"; throws abt::InvalidArgument otherwise.
[[nodiscard]] FlightMode parse_flight_mode(std::string_view text);

/// How much the planner plans. With the wall-clock fields zero, planning is
/// counted in episodes (reproducible: the evaluation's setting); with them
/// set, it plans against the wall clock as onboard, and a step's wall time
/// covers the belief update as well as the planning after it.
struct PlannerBudget {
  std::size_t boot_episodes = 20000;  ///< before the first action (the paper's 4 s boot)
  std::size_t step_episodes = 2000;   ///< per time step
  std::chrono::milliseconds boot_wall{0};
  std::chrono::milliseconds step_wall{0};
  double exploration = 150.0;    ///< UCB constant
  std::size_t particles = 1000;  ///< initial and minimum particles
  std::size_t max_depth = 40;    ///< planning horizon (steps)
  /// Common random numbers at the root (abt::SolverOptions::paired_root):
  /// every action's k-th episode starts from the same particle with the same
  /// random draws, so that a detour off the sweep is not chosen for the
  /// particles it happened to draw (docs/SAR.md, "Paired root episodes").
  bool paired_root = true;
  /// With paired_root, offboard: the planner leaves the survey (the model's
  /// default action, the sweep) only for a move whose paired episodes beat
  /// it by this many standard errors (abt::SolverOptions::default_margin;
  /// docs/SAR.md, "The survey as the default").
  double default_margin = 3.0;
};

/// The settings of a flight mode, the same for the simulator and onboard.
struct FlightSettings {
  FlightMode mode = FlightMode::hybrid;
  DetectorProfile detector = DetectorProfile::builtin("rgb");
  PlannerBudget planner;
  /// A survey waypoint counts as passed within this distance (m).
  double acceptance_radius = 1.0;
  /// Hybrid: the prior probability that a detection being inspected is false.
  double inspection_absent_probability = 0.3;
  /// Hybrid: discard once the belief holds the victim absent with this probability.
  double discard_belief = 0.9;
  /// Hybrid: the most planner steps one inspection may take.
  std::size_t max_inspection_steps = 30;
  /// Hybrid: end the flight at the first confirmed victim. Off, as in the
  /// paper, the survey resumes after every inspection, a confirmed one too,
  /// until it is flown.
  bool end_at_confirmation = false;
  /// Mission mode: detections closer than this are one reported victim (m).
  double cluster_radius = 3.0;
  /// Mission mode: a cluster needs this many positive frames to be reported.
  std::size_t min_cluster_frames = 1;
  /// The survey of mission and hybrid modes (local frame); empty: the
  /// scenario's lawnmower (lawnmower.hpp). Set from a `.plan` to fly a plan
  /// drafted in QGroundControl.
  std::vector<Eigen::Vector3d> survey_waypoints;
  /// Planner steps whose belief particles are kept in the record (for pictures).
  std::vector<std::size_t> particle_steps;
  /// Keep the path, the frames' detections and the steps in the record.
  bool keep_trace = true;
  /// Throws abt::InvalidArgument naming the field after `where`.
  void validate(std::string_view where = "flight") const;
};

/// One detection of a frame, projected to the ground through the reported pose.
struct DetectionRecord {
  double time = 0.0;
  Eigen::Vector2d ground = Eigen::Vector2d::Zero();
  double score = 0.0;
  Detection::Source source = Detection::Source::victim;
};

/// The observation server (Sec. obs_model): it collects the frames of one
/// planner step and turns them into the planner's observation: the reported
/// position, a detection when the share of positive frames reaches zeta_min,
/// the victim's position as the mean of the frames' best detections projected
/// to the ground through the reported pose, the share of positive frames as
/// the measured confidence (Eq. det-conf), and the obstacle flag.
class ObservationServer {
 public:
  /// `zeta_min`: the least share of positive frames that counts as a
  /// detection. `in_view`: the share is of the frames that had the estimate
  /// in view (SearchSettings::confidence_in_view), not of all the step's,
  /// but of at least kLeastInView of them: a few positive frames whose
  /// estimate no other frame of the step had in view (a look-alike caught
  /// at the footprint's edge) are a few frames' evidence, not a share of 1.
  ObservationServer(Camera camera, double yaw, double zeta_min, bool in_view = false);

  /// The least share of a step's frames that an in-view share is taken of:
  /// a quarter, under the third of a step (at the survey's 2 m/s, at 16 m)
  /// that a victim passed at a leg's end stays in view.
  static constexpr double kLeastInView = 0.25;

  /// Adds a frame seen from `reported` (the GNSS position at the frame).
  void add(const Frame& frame, const Eigen::Vector3d& reported);
  /// The observation of the frames added since the last clear().
  [[nodiscard]] SearchObservation observe(const Eigen::Vector3d& reported,
                                          bool obstacle_ahead) const;
  void clear();

  [[nodiscard]] std::size_t frames() const { return frames_; }
  [[nodiscard]] std::size_t positive_frames() const { return positive_; }
  /// Every detection of the current frames, projected to the ground.
  [[nodiscard]] const std::vector<DetectionRecord>& detections() const { return detections_; }

 private:
  Camera camera_;
  double yaw_ = 0.0;
  double zeta_min_ = 0.0;
  bool in_view_ = false;
  std::size_t frames_ = 0;
  std::vector<Eigen::Vector3d> poses_;  ///< of the frames without a detection (in_view)
  std::size_t positive_ = 0;
  Eigen::Vector2d best_sum_ = Eigen::Vector2d::Zero();
  std::vector<DetectionRecord> detections_;
};

/// A point of the flown path.
struct PathSample {
  double time = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< the truth
  bool planning = false;  ///< under the planner's control (offboard, or a hybrid inspection)
};

/// One planner step.
struct StepRecord {
  std::size_t step = 0;  ///< counted from the mission's start
  double time = 0.0;     ///< when the action was sent
  Move action = Move::hover;
  SearchObservation observation;  ///< what the observation server made of the step
  std::size_t frames = 0;         ///< frames the observation aggregates
  double planning_ms = 0.0;       ///< wall time of the update and improve() for this step (ms)
  double update_ms = 0.0;         ///< of which the belief update (ms)
  /// Of which the tree's repair for the ground the camera saw during the step
  /// (ms): the planner's model is told of it as GroundSeen changes.
  double repair_ms = 0.0;
  std::size_t episodes_repaired = 0;  ///< episodes that repair recomputed
  std::size_t episodes = 0;
  std::size_t particles = 0;  ///< root particles after the update
  /// The update's status (abt::to_string(UpdateStatus)); also "late" (the
  /// planner missed a hard deadline), "skipped: <fault>" (the step taught
  /// nothing) or "inspection" (offboard: the detection went to an inspection,
  /// SearchSettings::offboard_inspections).
  std::string update;
};

/// The victim part of the belief at one step (for pictures).
struct ParticleSnapshot {
  std::size_t step = 0;
  double time = 0.0;
  Eigen::Vector3d uav = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector2d> victims;  ///< particles with a victim present
  std::size_t absent = 0;                ///< particles without one
};

/// A victim location the mission reports to the rescue team.
struct VictimReport {
  double time = 0.0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< local frame (m)
  double confidence = 0.0;  ///< measured (planner modes) or share of frames (mission)
  std::size_t frames = 0;   ///< positive frames behind it
};

struct InspectionRecord {
  double start = 0.0;
  double end = 0.0;
  Eigen::Vector2d at = Eigen::Vector2d::Zero();  ///< the detection that started it
  std::size_t steps = 0;
  bool confirmed = false;
};

/// What a flight did, as the UAV knows it (the simulator adds the truth:
/// abt/sar/sim/mission.hpp).
struct FlightRecord {
  FlightMode mode = FlightMode::mission;
  double flight_time = 0.0;  ///< s, from the flight's start to its end
  std::string end_reason;    ///< "survey complete", "confirmed", "t_max", ...
  std::vector<VictimReport> reports;
  std::vector<InspectionRecord> inspections;
  std::vector<PathSample> path;  ///< as reported by the pose source (the simulator: the truth)
  std::vector<DetectionRecord> detections;
  std::vector<StepRecord> steps;
  std::vector<ParticleSnapshot> particles;
  double max_planning_ms = 0.0;   ///< the longest planning of a step (update and improve)
  double boot_planning_ms = 0.0;  ///< the longest boot planning of the flight
  std::size_t frames = 0;         ///< frames processed
};

/// Mission mode's reading of the detections: each joins the first cluster
/// whose mean lies within `radius` of it (else starts one), and each cluster
/// of at least `min_frames` detections is a victim reported at `time`, at
/// the cluster's mean with its mean score.
[[nodiscard]] std::vector<VictimReport> cluster_detections(
    std::span<const DetectionRecord> detections, double radius, std::size_t min_frames,
    double time);

/// The scenario's lawnmower: its survey altitude and overlap, its camera,
/// from the corner nearest its start.
[[nodiscard]] std::vector<Eigen::Vector3d> survey_lawnmower(const Scenario& scenario);

}  // namespace abt::sar
