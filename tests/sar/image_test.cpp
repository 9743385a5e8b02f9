#include "abt/sar/image.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <optional>

#include <Eigen/Core>

#include "abt/errors.hpp"
#include "abt/random.hpp"
#include "abt/sar/camera.hpp"
#include "sar/sar_test_support.hpp"

namespace {

using abt::sar::Camera;
using abt::sar::CameraPose;
using abt::sar::test::error_of;
using abt::sar::test::kDeg;
using Eigen::Vector2d;
using Eigen::Vector3d;

CameraPose pose_at(double x, double y, double z) {
  CameraPose pose;
  pose.position = {x, y, z};
  return pose;
}


// ---------------------------------------------------------------- projection

/// The image corners in Footprint's order: back-left, back-right,
/// front-right, front-left (v = 0 is the image's forward edge).
std::array<Vector2d, 4> image_corners(const Camera& camera) {
  const double w = camera.width_px;
  const double h = camera.height_px;
  return {Vector2d(0.0, h), Vector2d(w, h), Vector2d(w, 0.0), Vector2d(0.0, 0.0)};
}

TEST(Projection, NadirImageCornersLandOnTheFootprintCorners) {
  Camera turned = Camera::rgb();
  turned.yaw_deg = 30.0;
  for (const Camera& camera : {Camera::rgb(), Camera::thermal(), turned}) {
    for (const double yaw : {0.0, 0.7, -2.5}) {
      for (const Vector3d& position : {Vector3d(0.0, 0.0, 16.0), Vector3d(12.0, 30.0, 5.25)}) {
        CameraPose pose;
        pose.position = position;
        pose.yaw = yaw;
        const abt::sar::Footprint footprint = abt::sar::project_footprint(camera, position, yaw);
        const std::array<Vector2d, 4> pixels = image_corners(camera);
        for (std::size_t i = 0; i < 4; ++i) {
          const std::optional<Vector2d> ground =
              abt::sar::ground_from_image(camera, pose, pixels[i]);
          ASSERT_TRUE(ground.has_value());
          EXPECT_NEAR((*ground - footprint.corners[i]).norm(), 0.0, 1e-9)
              << camera.name << " yaw " << yaw << " corner " << i;
          // Just inside the corner is in the image, just outside is not.
          const Vector2d centre = footprint.centre();
          const auto inward = abt::sar::project_to_image(
              camera, pose, centre + 0.999 * (footprint.corners[i] - centre));
          ASSERT_TRUE(inward.has_value());
          EXPECT_NEAR((*inward - pixels[i]).norm(), 0.0, 0.001 * camera.width_px);
          EXPECT_FALSE(abt::sar::project_to_image(camera, pose,
                                                  centre + 1.001 * (footprint.corners[i] - centre))
                           .has_value());
        }
        const auto middle = abt::sar::project_to_image(camera, pose, footprint.centre());
        ASSERT_TRUE(middle.has_value());
        EXPECT_NEAR(middle->x(), 0.5 * camera.width_px, 1e-9);
        EXPECT_NEAR(middle->y(), 0.5 * camera.height_px, 1e-9);
      }
    }
  }
}

TEST(Projection, ImageAxesAreTheBodyAxes) {
  const Camera camera = Camera::rgb();
  CameraPose pose = pose_at(0.0, 0.0, 16.0);
  // Right of the UAV is right in the image; forward is up (smaller v).
  EXPECT_GT(abt::sar::project_to_image(camera, pose, {1.0, 0.0})->x(), 320.0);
  EXPECT_LT(abt::sar::project_to_image(camera, pose, {0.0, 1.0})->y(), 240.0);
  // Yawed a quarter turn counter-clockwise the UAV faces west: its right is north.
  pose.yaw = std::numbers::pi / 2.0;
  EXPECT_GT(abt::sar::project_to_image(camera, pose, {0.0, 1.0})->x(), 320.0);
  EXPECT_NEAR(abt::sar::project_to_image(camera, pose, {0.0, 1.0})->y(), 240.0, 1e-9);
}

TEST(Projection, RoundTripsToANanometre) {
  Camera camera = Camera::rgb();
  camera.pitch_deg = 15.0;
  camera.roll_deg = -8.0;
  camera.yaw_deg = 40.0;
  abt::Rng rng(2024);
  for (int i = 0; i < 500; ++i) {
    CameraPose pose;
    pose.position = {abt::uniform_real(rng, -50.0, 50.0), abt::uniform_real(rng, -50.0, 50.0),
                     abt::uniform_real(rng, 2.0, 40.0)};
    pose.yaw = abt::uniform_real(rng, -4.0, 4.0);
    pose.shake_pitch = abt::uniform_real(rng, -3.0, 3.0) * kDeg;
    pose.shake_roll = abt::uniform_real(rng, -3.0, 3.0) * kDeg;
    const Vector2d pixel(abt::uniform_real(rng, 0.0, 640.0), abt::uniform_real(rng, 0.0, 480.0));
    const std::optional<Vector2d> ground = abt::sar::ground_from_image(camera, pose, pixel);
    ASSERT_TRUE(ground.has_value());
    const std::optional<Vector2d> back = abt::sar::project_to_image(camera, pose, *ground);
    ASSERT_TRUE(back.has_value());
    EXPECT_NEAR((*back - pixel).norm(), 0.0, 1e-9) << "pose " << i;
    const std::optional<Vector2d> again = abt::sar::ground_from_image(camera, pose, *back);
    EXPECT_NEAR((*again - *ground).norm(), 0.0, 1e-9) << "pose " << i;
  }
}

TEST(Projection, TiltMatchesTheFootprintAlongTheTilt) {
  // Eqs. footprint-1/2 are exact along the tilt (camera.hpp).
  Camera pitched = Camera::rgb();
  pitched.pitch_deg = 20.0;
  const CameraPose pose = pose_at(0.0, 0.0, 16.0);
  const abt::sar::FootprintExtent along_y = abt::sar::footprint_extent(pitched, 16.0);
  EXPECT_NEAR(abt::sar::ground_from_image(pitched, pose, {320.0, 0.0})->y(), along_y.front, 1e-9);
  EXPECT_NEAR(abt::sar::ground_from_image(pitched, pose, {320.0, 480.0})->y(), along_y.back, 1e-9);
  EXPECT_NEAR(abt::sar::ground_from_image(pitched, pose, {320.0, 0.0})->x(), 0.0, 1e-9);

  Camera rolled = Camera::thermal();
  rolled.roll_deg = 15.0;
  const abt::sar::FootprintExtent along_x = abt::sar::footprint_extent(rolled, 16.0);
  EXPECT_NEAR(abt::sar::ground_from_image(rolled, pose, {640.0, 256.0})->x(), along_x.right, 1e-9);
  EXPECT_NEAR(abt::sar::ground_from_image(rolled, pose, {0.0, 256.0})->x(), along_x.left, 1e-9);
}

TEST(Projection, ShakeTiltsTheBody) {
  // A shake forward looks where a camera pitched as far looks, and to the
  // body's forward whatever the camera's mounting yaw.
  Camera pitched = Camera::rgb();
  pitched.pitch_deg = 2.0;
  CameraPose shaken = pose_at(3.0, 4.0, 16.0);
  shaken.shake_pitch = 2.0 * kDeg;
  const Vector2d centre(320.0, 240.0);
  const Vector2d seen = *abt::sar::ground_from_image(Camera::rgb(), shaken, centre);
  EXPECT_NEAR(
      (seen - *abt::sar::ground_from_image(pitched, pose_at(3.0, 4.0, 16.0), centre)).norm(), 0.0,
      1e-9);
  EXPECT_NEAR(seen.y(), 4.0 + 16.0 * std::tan(2.0 * kDeg), 1e-9);
  Camera turned = Camera::rgb();
  turned.yaw_deg = 90.0;
  EXPECT_NEAR((*abt::sar::ground_from_image(turned, shaken, centre) - seen).norm(), 0.0, 1e-9);
  // A shake to the right looks right.
  CameraPose rolled = pose_at(0.0, 0.0, 10.0);
  rolled.shake_roll = 1.0 * kDeg;
  EXPECT_NEAR(abt::sar::ground_from_image(Camera::rgb(), rolled, centre)->x(),
              10.0 * std::tan(1.0 * kDeg), 1e-9);
}

TEST(Projection, OutsideBehindAndBadInput) {
  const Camera camera = Camera::rgb();
  EXPECT_FALSE(abt::sar::project_to_image(camera, pose_at(0.0, 0.0, 16.0), {4.0, 0.0}));
  EXPECT_FALSE(abt::sar::project_to_image(camera, pose_at(0.0, 0.0, 0.0), {0.0, 0.0}));
  EXPECT_FALSE(abt::sar::project_to_image(camera, pose_at(0.0, 0.0, -1.0), {0.0, 0.0}));
  EXPECT_FALSE(abt::sar::ground_from_image(camera, pose_at(0.0, 0.0, -1.0), {320.0, 240.0}));
  // On a camera pitched well forward, a pixel far off the top edge looks
  // above the horizon.
  Camera pitched = camera;
  pitched.pitch_deg = 60.0;
  EXPECT_TRUE(abt::sar::ground_from_image(pitched, pose_at(0.0, 0.0, 16.0), {320.0, 0.0}));
  EXPECT_FALSE(abt::sar::ground_from_image(pitched, pose_at(0.0, 0.0, 16.0), {320.0, -5000.0}));
  EXPECT_EQ(error_of([&] {
              (void)abt::sar::project_to_image(camera, pose_at(0.0, 0.0, 16.0), {NAN, 0.0});
            }),
            "project_to_image: the ground point must be finite, got (nan, 0)");
  CameraPose bad = pose_at(0.0, 0.0, 16.0);
  bad.yaw = INFINITY;
  EXPECT_EQ(error_of([&] {
              (void)abt::sar::ground_from_image(camera, bad, {1.0, 1.0});
            }),
            "ground_from_image: the camera pose must be finite, got position (0, 0, 16), yaw inf, "
            "shake 0 / 0");
}

// -------------------------------------------------------------- height curve
}  // namespace
