#include "abt/sar/camera.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include <Eigen/Geometry>

#include "abt/errors.hpp"
#include "abt/sar/detail/format.hpp"

namespace abt::sar {

namespace {

[[noreturn]] void reject(std::string_view where, std::string_view field, std::string_view why,
                         const std::string& got) {
  std::string message(where);
  message += '.';
  message += field;
  message += ": ";
  message += why;
  message += ", got ";
  message += got;
  detail::raise<InvalidArgument>(message);
}

void require_positive(std::string_view where, std::string_view field, double value) {
  if (!std::isfinite(value)) reject(where, field, "must be finite", detail::format_number(value));
  if (!(value > 0.0)) reject(where, field, "must be positive", detail::format_number(value));
}

void require_finite(std::string_view where, std::string_view field, double value) {
  if (!std::isfinite(value)) reject(where, field, "must be finite", detail::format_number(value));
}

void require_pixels(std::string_view where, std::string_view field, int value) {
  if (value < 1) reject(where, field, "must be at least 1 px", std::to_string(value));
}

/// The tilt plus the half field of view on that side must stay below 90 deg,
/// or the far edge of the footprint is at or beyond the horizon and infinite.
void require_below_horizon(std::string_view where, std::string_view field, double tilt_deg,
                           double half_fov_rad) {
  const double half_fov_deg = half_fov_rad * 180.0 / std::numbers::pi;
  if (!(std::abs(tilt_deg) + half_fov_deg < 90.0)) {
    reject(where, field,
           "with the half field of view of " + detail::format_number(half_fov_deg) +
               " deg it must stay below 90 deg in magnitude so that the footprint is finite",
           detail::format_number(tilt_deg));
  }
}

/// z tan(tilt -+ atan(t)) and z tan(tilt +- atan(t)), the near and far reach of
/// Eqs. footprint-1/2. The angle-sum identity tan(a +- b) = (tan a +- tan b) /
/// (1 -+ tan a tan b) with tan b = t gives them from one tan() and no atan():
/// project_footprint runs inside the planner's simulation. The denominators
/// are positive for every camera that passes validate().
struct Reach {
  double low;
  double high;
};
Reach reach(double altitude, double tilt_rad, double half_tan) {
  const double tilt_tan = std::tan(tilt_rad);
  return {altitude * (tilt_tan - half_tan) / (1.0 + tilt_tan * half_tan),
          altitude * (tilt_tan + half_tan) / (1.0 - tilt_tan * half_tan)};
}

constexpr double kDegree = std::numbers::pi / 180.0;

/// Distance from p to the segment [a, b]; a zero-length segment is a point.
double distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                           const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double length_sq = ab.squaredNorm();
  double t = 0.0;
  if (length_sq > 0.0) t = std::clamp((p - a).dot(ab) / length_sq, 0.0, 1.0);
  return (a + t * ab - p).norm();
}

}  // namespace

Camera Camera::rgb() {
  Camera camera;
  camera.name = "rgb";
  camera.sensor_width_mm = 2.06;
  camera.sensor_height_mm = 1.52;
  camera.focal_length_mm = 4.7;
  camera.width_px = 640;
  camera.height_px = 480;
  return camera;
}

Camera Camera::thermal() {
  // FLIR Tau 2 640 data sheet values, not the paper's (it names the camera but
  // lists no optics): 640 x 512 px at 17 um pitch, the 19 mm lens option.
  constexpr double kPitchMm = 0.017;
  Camera camera;
  camera.name = "thermal";
  camera.width_px = 640;
  camera.height_px = 512;
  camera.sensor_width_mm = camera.width_px * kPitchMm;    // 10.88 mm
  camera.sensor_height_mm = camera.height_px * kPitchMm;  // 8.704 mm
  camera.focal_length_mm = 19.0;
  return camera;
}

void Camera::validate(std::string_view where) const {
  require_positive(where, "sensor_width_mm", sensor_width_mm);
  require_positive(where, "sensor_height_mm", sensor_height_mm);
  require_positive(where, "focal_length_mm", focal_length_mm);
  require_pixels(where, "width_px", width_px);
  require_pixels(where, "height_px", height_px);
  require_finite(where, "pitch_deg", pitch_deg);
  require_finite(where, "roll_deg", roll_deg);
  require_finite(where, "yaw_deg", yaw_deg);
  // Pitch tilts along the image's y axis (h), roll along its x axis (w).
  require_below_horizon(where, "pitch_deg", pitch_deg,
                        std::atan(sensor_height_mm / (2.0 * focal_length_mm)));
  require_below_horizon(where, "roll_deg", roll_deg,
                        std::atan(sensor_width_mm / (2.0 * focal_length_mm)));
}

FootprintExtent footprint_extent(const Camera& camera, double altitude) {
  if (!std::isfinite(altitude) || altitude < 0.0) {
    detail::raise<InvalidArgument>(
        "footprint_extent: altitude must be finite and non-negative, got " +
        detail::format_number(altitude));
  }
  const double two_f = 2.0 * camera.focal_length_mm;
  const Reach along_y =
      reach(altitude, camera.pitch_deg * kDegree, camera.sensor_height_mm / two_f);
  const Reach along_x = reach(altitude, camera.roll_deg * kDegree, camera.sensor_width_mm / two_f);
  return {along_x.low, along_x.high, along_y.low, along_y.high};
}

Footprint project_footprint(const Camera& camera, const Eigen::Vector3d& position,
                            double uav_yaw_rad) {
  const FootprintExtent e = footprint_extent(camera, position.z());
  const Eigen::Rotation2Dd rotation(uav_yaw_rad + camera.yaw_deg * kDegree);
  const Eigen::Matrix2d r = rotation.toRotationMatrix();
  const Eigen::Vector2d p = position.head<2>();
  Footprint footprint;
  footprint.corners = {
      p + r * Eigen::Vector2d(e.left, e.back), p + r * Eigen::Vector2d(e.right, e.back),
      p + r * Eigen::Vector2d(e.right, e.front), p + r * Eigen::Vector2d(e.left, e.front)};
  return footprint;
}

bool Footprint::contains(const Eigen::Vector2d& point) const {
  return angle_sum_contains(corners, point);
}

Eigen::Vector2d Footprint::centre() const {
  return 0.25 * (corners[0] + corners[1] + corners[2] + corners[3]);
}

bool angle_sum_contains(std::span<const Eigen::Vector2d> polygon, const Eigen::Vector2d& point) {
  const std::size_t n = polygon.size();
  if (n == 0) return false;
  // The angle an edge subtends is undefined for a point on it (and jumps by pi
  // across it), so the boundary is decided by distance, with a tolerance that
  // scales with the polygon so that it means the same at any unit.
  double size = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    size = std::max(size, (polygon[(i + 1) % n] - polygon[i]).lpNorm<Eigen::Infinity>());
  }
  const double tolerance = 1e-9 * size;
  double angle_sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[(i + 1) % n];
    if (distance_to_segment(point, a, b) <= tolerance) return true;
    const Eigen::Vector2d u = a - point;
    const Eigen::Vector2d v = b - point;
    angle_sum += std::atan2(u.x() * v.y() - u.y() * v.x(), u.dot(v));
  }
  // Off the boundary the sum is +-2 pi or 0 up to rounding; pi splits them.
  return std::abs(angle_sum) > std::numbers::pi;
}

}  // namespace abt::sar
