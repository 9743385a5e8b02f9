#include "abt/sar/sim/autopilot.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "abt/errors.hpp"
#include "abt/sar/detail/format.hpp"

namespace abt::sar {

namespace {

void require_positive(std::string_view where, std::string_view field, double value) {
  if (std::isfinite(value) && value > 0.0) return;
  detail::raise<InvalidArgument>(std::string(where) + "." + std::string(field) + ": must be " +
                                 (std::isfinite(value) ? "positive" : "finite") + ", got " +
                                 detail::format_number(value));
}

void require_finite(const Eigen::Vector3d& value, std::string_view where, std::string_view what) {
  if (value.allFinite()) return;
  detail::raise<InvalidArgument>(std::string(where) + ": " + std::string(what) +
                                 " must be finite, got " + detail::format_point(value));
}

}  // namespace

void AutopilotSettings::validate(std::string_view where) const {
  require_positive(where, "speed", speed);
  require_positive(where, "acceleration", acceleration);
  require_positive(where, "acceptance_radius", acceptance_radius);
  require_positive(where, "climb_speed", climb_speed);
}

Autopilot::Autopilot(AutopilotSettings settings, const Eigen::Vector3d& position)
    : settings_(std::move(settings)), position_(position), setpoint_(position) {
  settings_.validate("autopilot");
  require_finite(position, "abt::sar::Autopilot", "the initial position");
}

void Autopilot::follow(std::vector<Eigen::Vector3d> waypoints) { follow(std::move(waypoints), 0); }

void Autopilot::follow(std::vector<Eigen::Vector3d> waypoints, std::size_t index) {
  constexpr std::string_view where = "abt::sar::Autopilot::follow";
  if (waypoints.empty()) detail::raise<InvalidArgument>(std::string(where) + ": no waypoints");
  if (index >= waypoints.size()) {
    detail::raise<InvalidArgument>(std::string(where) + ": index " + std::to_string(index) +
                                   " is past the last of " + std::to_string(waypoints.size()) +
                                   " waypoints");
  }
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    require_finite(waypoints[i], where, "waypoint " + std::to_string(i));
  }
  waypoints_ = std::move(waypoints);
  next_ = index;
  mission_ = true;
  pass_reached();
}

void Autopilot::hold(const Eigen::Vector3d& setpoint) {
  require_finite(setpoint, "abt::sar::Autopilot::hold", "the setpoint");
  setpoint_ = setpoint;
  mission_ = false;
}

void Autopilot::advance(double dt, const Eigen::Vector3d& disturbance) {
  constexpr std::string_view where = "abt::sar::Autopilot::advance";
  require_positive(where, "dt", dt);
  require_finite(disturbance, where, "the disturbance");

  // The command: towards the target at the cruise speed, braking so as to
  // stop on it, and never more than reaches it within this step. The braking
  // speed is sqrt(2 a d) made exact for steps of dt: braking from v by a dt
  // a step covers v^2 / (2 a) + v dt / 2, so v = sqrt((a dt / 2)^2 + 2 a d) -
  // a dt / 2 stops within d, where sqrt(2 a d) would overshoot by v dt / 2.
  const Eigen::Vector3d to_target = target() - position_;
  const double distance = to_target.norm();
  Eigen::Vector3d command = Eigen::Vector3d::Zero();
  if (distance > 0.0) {
    const double a = settings_.acceleration;
    const double half_step = 0.5 * a * dt;
    const double braking = std::sqrt(half_step * half_step + 2.0 * a * distance) - half_step;
    const double speed = std::min({settings_.speed, braking, distance / dt});
    command = to_target * (speed / distance);
  }
  command.z() = std::clamp(command.z(), -settings_.climb_speed, settings_.climb_speed);

  // The airframe follows the command horizontally within its acceleration,
  // vertically at once.
  Eigen::Vector2d change = command.head<2>() - velocity_.head<2>();
  const double max_change = settings_.acceleration * dt;
  if (change.norm() > max_change) change *= max_change / change.norm();
  velocity_.head<2>() += change;
  velocity_.z() = command.z();

  const Eigen::Vector3d step = (velocity_ + disturbance) * dt;
  position_ += step;
  distance_ += step.norm();
  if (mission_) pass_reached();
}

bool Autopilot::finished() const {
  if (mission_) return next_ >= waypoints_.size();
  return (position_ - setpoint_).norm() <= settings_.acceptance_radius;
}

Eigen::Vector3d Autopilot::target() const {
  if (!mission_) return setpoint_;
  return waypoints_[std::min(next_, waypoints_.size() - 1)];
}

void Autopilot::pass_reached() {
  while (next_ < waypoints_.size() &&
         (waypoints_[next_] - position_).norm() <= settings_.acceptance_radius) {
    ++next_;
  }
}

}  // namespace abt::sar
