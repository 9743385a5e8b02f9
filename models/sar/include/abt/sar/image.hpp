#pragma once
/// The camera's pinhole projection between the ground and the image: where a
/// ground point appears in a frame (the simulated detector's view) and which
/// ground point a pixel shows (how a detection is placed on the map).
///
/// Camera frame: x to the image's right, y to its top (forward), the optical
/// axis along -z, so that at nadir it is the body frame. The camera's mounting
/// (pitch, then roll, then yaw about its own axes) takes it to the body; the
/// shake (the same tilts, of the body) and the UAV's yaw take the body to the
/// world. A tilt forward by a is a turn about x by +a, a tilt to the right by b
/// a turn about y by -b: with them a ray at the image's top edge meets the
/// ground at z tan(a + atan(h / 2f)), as in Eqs. footprint-1/2.

#include <optional>
#include <string_view>

#include <Eigen/Core>

#include "abt/sar/camera.hpp"

namespace abt::sar {

/// The camera's pose: the UAV's position (z the height above flat ground),
/// its yaw (counter-clockwise, as in camera.hpp), and the shake of the frame
/// as small extra pitch and roll (rad) of the body, signed as the camera's
/// pitch and roll (positive looks forward, right). The shake angle a
/// detector degrades with is hypot(shake_pitch, shake_roll).
struct CameraPose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  double shake_pitch = 0.0;
  double shake_roll = 0.0;
};

/// The pinhole camera of one pose. It keeps a reference to `camera`, which
/// must outlive it.
class CameraView {
 public:
  /// Throws abt::InvalidArgument, naming `where`, for a non-finite pose. The
  /// camera is assumed valid (Camera::validate()).
  CameraView(const Camera& camera, const CameraPose& pose, std::string_view where);

  /// The pixel of a ground point, inside the image or not; nullopt behind
  /// the camera (or level with it).
  [[nodiscard]] std::optional<Eigen::Vector2d> image(const Eigen::Vector2d& ground) const;
  /// The ground point (z = 0) seen at a pixel; nullopt when the ray does not
  /// go down to the ground from above it.
  [[nodiscard]] std::optional<Eigen::Vector2d> ground(const Eigen::Vector2d& pixel) const;
  [[nodiscard]] bool inside(const Eigen::Vector2d& pixel) const;
  /// The nearest pixel of the image: a box cut by the border has its centre inside.
  [[nodiscard]] Eigen::Vector2d clamp(const Eigen::Vector2d& pixel) const;
  /// The pixel of a ground point when it is in the image.
  [[nodiscard]] std::optional<Eigen::Vector2d> project(const Eigen::Vector2d& ground) const;

 private:
  const Camera& camera_;
  Eigen::Vector3d position_;
  Eigen::Matrix3d to_world_;
};

/// Where a ground point (z = 0) appears in the image: pixel (u, v) with u
/// along the image's x axis (the UAV's right) from the left edge and v along
/// its y axis from the top (forward) edge; nullopt when it falls outside the
/// image or behind the camera. The camera's own pitch, roll and mounting yaw
/// are applied, then the shake. At nadir without shake the image's corners
/// land on project_footprint()'s corners. The camera is assumed valid
/// (Camera::validate()); throws abt::InvalidArgument for a non-finite pose
/// or point.
[[nodiscard]] std::optional<Eigen::Vector2d> project_to_image(const Camera& camera,
                                                              const CameraPose& pose,
                                                              const Eigen::Vector2d& ground);

/// The inverse: the ground point (z = 0) seen at pixel (u, v); nullopt when
/// the ray does not meet the ground.
[[nodiscard]] std::optional<Eigen::Vector2d> ground_from_image(const Camera& camera,
                                                               const CameraPose& pose,
                                                               const Eigen::Vector2d& pixel);

}  // namespace abt::sar
