#pragma once
/// A downward-looking camera as data, and the projection of its field of view
/// onto flat ground (the paper's Eqs. footprint-1/2, tf and tf-simple).
///
/// Frames: the UAV body frame has x to the right and y forward; at yaw 0 they
/// point east and north of the local ENU frame. A footprint corner c in the
/// body frame goes to the world as c' = p + R(yaw) c (Eq. tf), with R the
/// counter-clockwise rotation; yaw is therefore measured counter-clockwise
/// from north-forward (a compass heading h is yaw = -h).

#include <array>
#include <span>
#include <string>
#include <string_view>

#include <Eigen/Core>

namespace abt::sar {

/// Intrinsics and mounting of one camera.
struct Camera {
  std::string name;
  double sensor_width_mm = 0.0;   ///< w: along the image's x axis (the UAV's left-right)
  double sensor_height_mm = 0.0;  ///< h: along the image's y axis (the UAV's forward-back)
  double focal_length_mm = 0.0;   ///< f
  int width_px = 0;
  int height_px = 0;
  double pitch_deg = 0.0;  ///< alpha: tilt from nadir, positive looks forward
  double roll_deg = 0.0;   ///< beta: tilt from nadir, positive looks right
  double yaw_deg = 0.0;    ///< mounting yaw relative to the UAV body, counter-clockwise

  /// The paper's RGB camera (Arducam B019701, Tab. survey_params_rgb):
  /// 2.06 x 1.52 mm sensor, f = 4.7 mm, 640 x 480 px, nadir.
  static Camera rgb();

  /// A FLIR Tau 2 class thermal camera (the paper's thermal payload): 640 x 512
  /// px of 17 um pitch (10.88 x 8.70 mm) behind a 19 mm lens, nadir. The values
  /// are the Tau 2 640 data sheet's; the paper does not list them.
  static Camera thermal();

  /// Throws abt::InvalidArgument naming the field (prefixed with `where`, for
  /// example "scenario.yaml: camera") when a value is non-finite or out of
  /// range: sizes and focal length must be positive, resolution at least 1 px,
  /// and the tilted field of view must stay below the horizon.
  void validate(std::string_view where = "camera") const;
};

/// Where the footprint reaches on the ground, in the body frame (metres from
/// the point below the UAV): x from `left` to `right`, y from `back` to `front`.
/// For a nadir camera left = -right and back = -front.
struct FootprintExtent {
  double left = 0.0;
  double right = 0.0;
  double back = 0.0;
  double front = 0.0;

  [[nodiscard]] double width() const { return right - left; }   ///< along x
  [[nodiscard]] double length() const { return front - back; }  ///< along y
};

/// The paper's Eqs. footprint-1/2 at height `altitude` above flat ground.
/// Exact for a nadir camera, and along the tilt for a pitched or rolled one;
/// across the tilt they keep the nadir width, where a real pinhole camera
/// sees a trapezoid that widens with distance (by 13 % at the far edge for
/// the RGB camera pitched 20 deg). The camera is assumed valid (validate()).
/// Throws abt::InvalidArgument for a negative or non-finite altitude.
[[nodiscard]] FootprintExtent footprint_extent(const Camera& camera, double altitude);

/// The projected footprint in the world frame: four corners, counter-clockwise
/// (back-left, back-right, front-right, front-left).
struct Footprint {
  std::array<Eigen::Vector2d, 4> corners;

  /// Whether `point` is inside or on the edge, by the sum of the angles the
  /// edges subtend at it (2 pi inside, 0 outside; Bourke 1997), as the paper
  /// tests a victim for detection.
  [[nodiscard]] bool contains(const Eigen::Vector2d& point) const;

  [[nodiscard]] Eigen::Vector2d centre() const;
};

/// The footprint of `camera` on a UAV at `position` (z is the height above
/// ground) with body yaw `uav_yaw_rad` (Eq. tf; with yaw 0 it is Eq.
/// tf-simple). The camera's own mounting yaw is added to the UAV's.
[[nodiscard]] Footprint project_footprint(const Camera& camera, const Eigen::Vector3d& position,
                                          double uav_yaw_rad = 0.0);

/// The angle-sum test on any simple polygon (corners in order, either
/// orientation): true inside and on the boundary.
[[nodiscard]] bool angle_sum_contains(std::span<const Eigen::Vector2d> polygon,
                                      const Eigen::Vector2d& point);

}  // namespace abt::sar
