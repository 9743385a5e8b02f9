#pragma once
/// What the flight controller (controller.hpp) needs of a vehicle: small
/// interfaces that a binding implements (ROS in examples/ros, the mission
/// simulator in abt/sar/sim/vehicle.hpp):
///
/// - a PoseSource: the autopilot's position estimate, with its time stamp;
/// - a DetectorSource: the detector's frames, each with its detections (a
///   frame with none counts too: the confidence is the share of positive
///   frames);
/// - a SetpointSink: the position the autopilot is to fly to and hold;
/// - a RuntimeClock: the time the flight runs on, so that a simulation (or ROS
///   simulated time) can run faster than the wall clock;
/// - optionally a WaypointMission: an autopilot that flies a survey itself
///   (PX4's mission mode); without one the controller streams the survey as
///   a moving setpoint.
///
/// Positions are in the scenario's local frame: x east, y north, z up from
/// the ground (m).

#include <cstddef>
#include <optional>
#include <span>
#include <stop_token>
#include <vector>

#include <Eigen/Core>

#include "abt/sar/flight/detection.hpp"

namespace abt::sar {

/// The autopilot's position estimate, stamped in the runtime clock's seconds.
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
  /// The position the autopilot is to fly to and hold until the next one.
  /// The controller sends one at least every planner step; a binding streams
  /// the latest to the autopilot at the rate the autopilot needs.
  virtual void send(const Eigen::Vector3d& setpoint) = 0;
};

/// An autopilot that flies a list of waypoints on its own. A setpoint sent
/// after start_mission() takes the vehicle out of the mission (it holds the
/// setpoint); start_mission() resumes it.
class WaypointMission {
 public:
  virtual ~WaypointMission() = default;
  /// Flies `waypoints` in order from index `from` on.
  virtual void start_mission(std::span<const Eigen::Vector3d> waypoints, std::size_t from) = 0;
  /// The index of the waypoint being flown to; the count once the last is reached.
  [[nodiscard]] virtual std::size_t mission_progress() = 0;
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

/// The vehicle a flight runs against. The four references must outlive the
/// run; `mission` is optional.
struct VehicleLink {
  PoseSource& pose;
  DetectorSource& detector;
  SetpointSink& setpoints;
  RuntimeClock& clock;
  WaypointMission* mission = nullptr;
};

}  // namespace abt::sar
