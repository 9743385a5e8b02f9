#pragma once
/// The mission simulator as a vehicle for the flight controller
/// (abt/sar/flight/vehicle.hpp): the simulated world (victim, obstacles, wind,
/// GNSS error), the detector and the autopilot, behind the PoseSource,
/// DetectorSource, SetpointSink, RuntimeClock and WaypointMission interfaces. Its clock is simulated time: sleep_until() flies
/// the simulation forward in control periods, so a mission runs as fast as
/// the machine computes it. The ROS test node (examples/ros) drives one from
/// ROS messages instead, calling advance() itself.
///
/// A setpoint is held in the autopilot's own (GNSS) estimate of the position,
/// as PX4 holds it, so the true position is off by the GNSS error; poses are
/// reported with that error too.

#include <cstdint>
#include <optional>
#include <span>
#include <stop_token>
#include <vector>

#include <Eigen/Core>

#include "abt/sar/flight/vehicle.hpp"
#include "abt/sar/sim/autopilot.hpp"
#include "abt/sar/sim/detector.hpp"
#include "abt/sar/sim/scenario.hpp"
#include "abt/sar/sim/world.hpp"

namespace abt::sar {

class SimulatedVehicle final : public PoseSource,
                               public DetectorSource,
                               public SetpointSink,
                               public RuntimeClock,
                               public WaypointMission {
 public:
  /// The UAV starts at the scenario's start, holding it; the autopilot flies
  /// at the scenario's survey speed. Throws abt::InvalidArgument for invalid
  /// settings, a non-finite victim or a non-positive control period.
  SimulatedVehicle(const SimScenario& scenario, const DetectorProfile& detector,
                   AutopilotSettings autopilot, std::optional<Eigen::Vector2d> victim,
                   std::uint64_t seed, double control_period = 0.1);

  /// One control period or less (`dt` s): wind, GNSS, the autopilot towards
  /// its target, the crash test, and the frames whose time has come.
  void advance(double dt);
  /// Mission mode: fly these waypoints (the autopilot's own mission).
  void follow(std::vector<Eigen::Vector3d> waypoints, std::size_t index = 0);

  // ---- the onboard interfaces ----
  /// The GNSS position now, stamped now.
  [[nodiscard]] std::optional<PoseReading> latest_pose() override;
  [[nodiscard]] std::vector<Frame> take_frames() override;
  /// Holds `setpoint` (in the GNSS frame). A non-finite one is ignored and
  /// counted (the autopilot keeps its last target).
  void send(const Eigen::Vector3d& setpoint) override;
  [[nodiscard]] double now() override { return world_.time(); }
  /// Advances in control periods to `time`; stops early on `stop` or a crash.
  void sleep_until(double time, std::stop_token stop) override;
  /// The autopilot's own mission (follow()).
  void start_mission(std::span<const Eigen::Vector3d> waypoints, std::size_t from) override;
  [[nodiscard]] std::size_t mission_progress() override;

  /// Requested when the UAV crashes: a flight run with it ends there.
  [[nodiscard]] std::stop_token crash_token() const { return crash_.get_token(); }

  [[nodiscard]] const SimulatedWorld& world() const { return world_; }
  [[nodiscard]] const Autopilot& autopilot() const { return autopilot_; }
  [[nodiscard]] const Eigen::Vector3d& position() const { return autopilot_.position(); }
  [[nodiscard]] Eigen::Vector3d reported() const { return world_.reported(position()); }
  [[nodiscard]] bool crashed() const { return crashed_; }
  [[nodiscard]] double time() const { return world_.time(); }
  /// Frames taken so far.
  [[nodiscard]] std::size_t frames_taken() const { return frames_taken_; }
  /// Setpoints refused as non-finite.
  [[nodiscard]] std::size_t bad_setpoints() const { return bad_setpoints_; }

 private:
  void take_frame();

  double yaw_;
  double uav_radius_;
  SimulatedWorld world_;
  Detector detector_;
  Autopilot autopilot_;
  double control_period_;
  double frame_period_;
  double next_frame_;
  bool crashed_ = false;
  std::stop_source crash_;
  bool holding_ = false;
  Eigen::Vector3d setpoint_ = Eigen::Vector3d::Zero();
  std::vector<Frame> frames_;
  std::size_t frames_taken_ = 0;
  std::size_t bad_setpoints_ = 0;
};

}  // namespace abt::sar
