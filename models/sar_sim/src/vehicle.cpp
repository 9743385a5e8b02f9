#include "abt/sar/sim/vehicle.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "abt/errors.hpp"
#include "abt/random.hpp"

namespace abt::sar {

namespace {

AutopilotSettings at_survey_speed(AutopilotSettings settings, const Scenario& scenario) {
  settings.speed = scenario.survey.speed;
  return settings;
}

double checked_period(double period) {
  if (!std::isfinite(period) || period <= 0.0) {
    detail::raise<InvalidArgument>("SimulatedVehicle: the control period must be positive, got " +
                                   std::to_string(period));
  }
  return period;
}

}  // namespace

SimulatedVehicle::SimulatedVehicle(const SimScenario& scenario, const DetectorProfile& detector,
                                   AutopilotSettings autopilot,
                                   std::optional<Eigen::Vector2d> victim, std::uint64_t seed,
                                   double control_period)
    : yaw_(scenario.settings.yaw),
      uav_radius_(scenario.settings.uav_radius),
      world_(scenario.world, scenario.occupancy, victim, derive_seed(seed, 1)),
      detector_(detector, scenario.camera),
      autopilot_(at_survey_speed(std::move(autopilot), scenario), scenario.start),
      control_period_(checked_period(control_period)),
      frame_period_(1.0 / detector.frame_rate),
      next_frame_(frame_period_) {}

void SimulatedVehicle::advance(double dt) {
  if (!std::isfinite(dt) || dt <= 0.0) {
    detail::raise<InvalidArgument>("SimulatedVehicle::advance: dt must be positive, got " +
                                   std::to_string(dt));
  }
  // The autopilot holds the setpoint in its own (GNSS) estimate of the
  // position, so the true position is off by the GNSS error.
  if (holding_) autopilot_.hold(setpoint_ - world_.gnss_error());
  world_.advance(dt);
  autopilot_.advance(dt, world_.disturbance());
  if (world_.collides(autopilot_.position(), uav_radius_)) {
    crashed_ = true;
    crash_.request_stop();
  }
  while (next_frame_ <= world_.time() + 1e-9) {
    take_frame();
    next_frame_ += frame_period_;
  }
}

void SimulatedVehicle::follow(std::vector<Eigen::Vector3d> waypoints, std::size_t index) {
  holding_ = false;
  autopilot_.follow(std::move(waypoints), index);
}

void SimulatedVehicle::start_mission(std::span<const Eigen::Vector3d> waypoints,
                                     std::size_t from) {
  follow(std::vector<Eigen::Vector3d>(waypoints.begin(), waypoints.end()), from);
}

std::size_t SimulatedVehicle::mission_progress() { return autopilot_.next_waypoint(); }

void SimulatedVehicle::take_frame() {
  CameraPose truth;
  truth.position = autopilot_.position();
  truth.yaw = yaw_;
  // The shake's direction turns at random from frame to frame.
  const double angle = uniform_real(world_.rng(), 0.0, 2.0 * std::numbers::pi);
  truth.shake_pitch = world_.shake() * std::cos(angle);
  truth.shake_roll = world_.shake() * std::sin(angle);
  frames_.push_back(detector_.frame(truth, world_));
  ++frames_taken_;
}

std::optional<PoseReading> SimulatedVehicle::latest_pose() {
  return PoseReading{world_.time(), reported()};
}

std::vector<Frame> SimulatedVehicle::take_frames() { return std::exchange(frames_, {}); }

void SimulatedVehicle::send(const Eigen::Vector3d& setpoint) {
  if (!setpoint.allFinite()) {
    ++bad_setpoints_;
    return;
  }
  setpoint_ = setpoint;
  holding_ = true;
}

void SimulatedVehicle::sleep_until(double time, std::stop_token stop) {
  while (world_.time() < time - 1e-9 && !crashed_ && !stop.stop_requested()) {
    advance(std::min(control_period_, time - world_.time()));
  }
}

}  // namespace abt::sar
