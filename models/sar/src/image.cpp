#include "abt/sar/image.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include <Eigen/Geometry>

#include "abt/errors.hpp"
#include "abt/sar/detail/format.hpp"

namespace abt::sar {

namespace {
constexpr double kDegree = std::numbers::pi / 180.0;
}  // namespace

CameraView::CameraView(const Camera& camera, const CameraPose& pose, std::string_view where)
    : camera_(camera), position_(pose.position) {
  if (!pose.position.allFinite() || !std::isfinite(pose.yaw) ||
      !std::isfinite(pose.shake_pitch) || !std::isfinite(pose.shake_roll)) {
    detail::raise<InvalidArgument>(
        std::string(where) + ": the camera pose must be finite, got position " +
        detail::format_point(pose.position) + ", yaw " + detail::format_number(pose.yaw) +
        ", shake " + detail::format_number(pose.shake_pitch) + " / " +
        detail::format_number(pose.shake_roll));
  }
  const auto tilt = [](double forward, double right) {
    return Eigen::AngleAxisd(-right, Eigen::Vector3d::UnitY()) *
           Eigen::AngleAxisd(forward, Eigen::Vector3d::UnitX());
  };
  const Eigen::AngleAxisd mount_yaw(camera.yaw_deg * kDegree, Eigen::Vector3d::UnitZ());
  const Eigen::AngleAxisd uav_yaw(pose.yaw, Eigen::Vector3d::UnitZ());
  to_world_ = (uav_yaw * tilt(pose.shake_pitch, pose.shake_roll) * mount_yaw *
               tilt(camera.pitch_deg * kDegree, camera.roll_deg * kDegree))
                  .toRotationMatrix();
}

std::optional<Eigen::Vector2d> CameraView::image(const Eigen::Vector2d& ground) const {
  const Eigen::Vector3d ray =
      to_world_.transpose() * (Eigen::Vector3d(ground.x(), ground.y(), 0.0) - position_);
  if (!(ray.z() < 0.0)) return std::nullopt;
  const double depth = -ray.z();
  const double f = camera_.focal_length_mm;
  return Eigen::Vector2d(camera_.width_px * (0.5 + ray.x() / depth * f / camera_.sensor_width_mm),
                         camera_.height_px * (0.5 - ray.y() / depth * f / camera_.sensor_height_mm));
}

std::optional<Eigen::Vector2d> CameraView::ground(const Eigen::Vector2d& pixel) const {
  const double f = camera_.focal_length_mm;
  const Eigen::Vector3d ray =
      to_world_ *
      Eigen::Vector3d((pixel.x() / camera_.width_px - 0.5) * camera_.sensor_width_mm / f,
                      (0.5 - pixel.y() / camera_.height_px) * camera_.sensor_height_mm / f, -1.0);
  if (!(position_.z() > 0.0) || !(ray.z() < 0.0)) return std::nullopt;
  return (position_ + (position_.z() / -ray.z()) * ray).head<2>();
}

bool CameraView::inside(const Eigen::Vector2d& pixel) const {
  return pixel.x() >= 0.0 && pixel.x() <= camera_.width_px && pixel.y() >= 0.0 &&
         pixel.y() <= camera_.height_px;
}

Eigen::Vector2d CameraView::clamp(const Eigen::Vector2d& pixel) const {
  return {std::clamp(pixel.x(), 0.0, static_cast<double>(camera_.width_px)),
          std::clamp(pixel.y(), 0.0, static_cast<double>(camera_.height_px))};
}

std::optional<Eigen::Vector2d> CameraView::project(const Eigen::Vector2d& ground) const {
  std::optional<Eigen::Vector2d> pixel = image(ground);
  if (pixel && !inside(*pixel)) pixel.reset();
  return pixel;
}

std::optional<Eigen::Vector2d> project_to_image(const Camera& camera, const CameraPose& pose,
                                                const Eigen::Vector2d& ground) {
  if (!ground.allFinite()) {
    detail::raise<InvalidArgument>("project_to_image: the ground point must be finite, got " +
                                   detail::format_point(ground));
  }
  return CameraView(camera, pose, "project_to_image").project(ground);
}

std::optional<Eigen::Vector2d> ground_from_image(const Camera& camera, const CameraPose& pose,
                                                 const Eigen::Vector2d& pixel) {
  if (!pixel.allFinite()) {
    detail::raise<InvalidArgument>("ground_from_image: the pixel must be finite, got " +
                                   detail::format_point(pixel));
  }
  return CameraView(camera, pose, "ground_from_image").ground(pixel);
}

}  // namespace abt::sar
