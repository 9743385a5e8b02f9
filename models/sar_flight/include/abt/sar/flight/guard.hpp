#pragma once
/// The setpoint guard: whatever the planner or a survey asks for, the vehicle
/// is sent a point inside the survey polygon, `margin` in from its edges, and
/// inside the altitude limits. It is the one way the flight layer pulls a
/// point into the area (the planner's start, every setpoint, every survey
/// waypoint). Polygons may be non-convex: the allowed region is the polygon
/// shrunk by the margin (Boost.Geometry's buffer), and a point outside it
/// goes to the region's nearest point.

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

namespace abt::sar {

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
  /// value, a polygon that is not simple (Boost.Geometry's validity: its edges
  /// cross or it has no area), z_min >= z_max, a negative margin, or a
  /// polygon with no point `margin` inside its edges.
  SetpointGuard(std::vector<Eigen::Vector2d> area, double z_min, double z_max, double margin = 0.5);
  ~SetpointGuard();
  SetpointGuard(const SetpointGuard& other);
  SetpointGuard& operator=(const SetpointGuard& other);
  SetpointGuard(SetpointGuard&&) noexcept;
  SetpointGuard& operator=(SetpointGuard&&) noexcept;

  /// What may be sent for `wanted`; a non-finite one holds the last result
  /// (before any, the guard's anchor point: inside the polygon, at z_min).
  [[nodiscard]] Result apply(const Eigen::Vector3d& wanted);
  /// The nearest point to `p` inside the limits (p itself when it is); `p`
  /// must be finite.
  [[nodiscard]] Eigen::Vector3d limit(const Eigen::Vector3d& p) const;
  /// Whether `p` is inside the limits (the margin included).
  [[nodiscard]] bool admits(const Eigen::Vector3d& p) const;
  /// A point well inside the polygon.
  [[nodiscard]] const Eigen::Vector2d& anchor() const { return anchor_; }

 private:
  struct Region;
  [[nodiscard]] bool inside(const Eigen::Vector2d& p) const;
  [[nodiscard]] Eigen::Vector2d into_area(const Eigen::Vector2d& p) const;

  std::unique_ptr<Region> region_;
  double z_min_;
  double z_max_;
  Eigen::Vector2d anchor_ = Eigen::Vector2d::Zero();
  std::optional<Eigen::Vector3d> last_;
};

}  // namespace abt::sar
