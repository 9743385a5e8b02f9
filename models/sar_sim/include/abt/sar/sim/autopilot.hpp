#pragma once
/// A simulated multirotor autopilot: a point mass that flies towards a target
/// at a limited speed and acceleration, pushed by the wind and pulled back by
/// its position controller. It follows a list of waypoints (mission mode,
/// passing each within an acceptance radius) or holds a position setpoint
/// (offboard mode).

#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace abt::sar {

/// The defaults are a PX4 multirotor's at the paper's survey speed. PX4
/// limits auto-mode acceleration to MPC_ACC_HOR = 3 m/s^2 but also its jerk
/// (MPC_JERK_AUTO = 4 m/s^3), so a change of 2 m/s (a start or stop) or 2.8
/// m/s (a right-angle turn at 2 m/s) takes 1.4 to 1.7 s: 1.4 to 1.7 m/s^2 on
/// average; a point mass without a jerk limit at 2 m/s^2 lies between that
/// average and the limit.
/// PX4's default acceptance radius (NAV_ACC_RAD, 10 m) is for long legs; it
/// would skip the 4.9 m turns of the paper's survey, so the radius is 1 m,
/// about the distance in which 2 m/s^2 stops 2 m/s.
struct AutopilotSettings {
  double speed = 2.0;              ///< m/s: cruise speed (mission) and setpoint speed (offboard)
  double acceleration = 2.0;       ///< m/s^2: the most the speed may change per second
  double acceptance_radius = 1.0;  ///< m: a waypoint counts as passed inside this distance
  double climb_speed = 1.0;        ///< m/s: vertical speed limit
  /// Throws abt::InvalidArgument naming the field after `where` for a non-
  /// positive or non-finite value.
  void validate(std::string_view where = "autopilot") const;
};

class Autopilot {
 public:
  Autopilot(AutopilotSettings settings, const Eigen::Vector3d& position);

  /// Mission mode: fly the waypoints in order from the first; finished()
  /// once the last is reached (within the acceptance radius, and then it
  /// holds there). Replaces any setpoint or earlier mission.
  void follow(std::vector<Eigen::Vector3d> waypoints);
  /// Mission mode from waypoint `index` on (resuming a survey). Both throw
  /// abt::InvalidArgument for no waypoints, a non-finite one or an index past
  /// the last.
  void follow(std::vector<Eigen::Vector3d> waypoints, std::size_t index);
  /// Offboard mode: fly to `setpoint` and hold it. The mission's waypoints
  /// and next_waypoint() are kept, so that it can be resumed with follow().
  void hold(const Eigen::Vector3d& setpoint);

  /// Advances `dt` seconds with the wind adding `disturbance` (m/s) to the
  /// commanded velocity. The command points at target() at the speed, or
  /// less where it must brake at `acceleration` to stop on the target (so an
  /// intermediate waypoint, passed at the acceptance radius, is flown through
  /// and a final one stopped on); the velocity follows it horizontally by at
  /// most acceleration * dt, and climbs or sinks at most at climb_speed.
  /// Throws abt::InvalidArgument for a non-positive or non-finite dt or a
  /// non-finite disturbance.
  void advance(double dt, const Eigen::Vector3d& disturbance = Eigen::Vector3d::Zero());

  [[nodiscard]] const Eigen::Vector3d& position() const { return position_; }
  [[nodiscard]] const Eigen::Vector3d& velocity() const { return velocity_; }
  /// The waypoint being flown to (mission mode); equals the count when done.
  [[nodiscard]] std::size_t next_waypoint() const { return next_; }
  [[nodiscard]] bool in_mission() const { return mission_; }
  /// Mission: the last waypoint was reached. Offboard: within the acceptance
  /// radius of the setpoint.
  [[nodiscard]] bool finished() const;
  /// The point flown to now.
  [[nodiscard]] Eigen::Vector3d target() const;
  /// Distance flown so far over the ground, the wind's push included (m).
  [[nodiscard]] double distance_flown() const { return distance_; }

 private:
  /// Mission mode: moves next_ past every waypoint within the acceptance radius.
  void pass_reached();

  AutopilotSettings settings_;
  Eigen::Vector3d position_;
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> waypoints_;
  std::size_t next_ = 0;
  bool mission_ = false;
  Eigen::Vector3d setpoint_;
  double distance_ = 0.0;
};

}  // namespace abt::sar
