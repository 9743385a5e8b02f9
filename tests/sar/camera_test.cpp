#include "abt/sar/camera.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "abt/errors.hpp"
#include "sar/sar_test_support.hpp"

namespace {

using abt::sar::Camera;
using abt::sar::Footprint;
using Eigen::Vector2d;
using Eigen::Vector3d;

// error_of, kDeg, and Boost.Geometry (bg, BoostPoint, BoostPolygon, boost_polygon).
using namespace abt::sar::test;

/// The reference footprint, independent of the paper's equations: the rays
/// through the four sensor corners of a pinhole camera, tilted by pitch (about
/// the body x axis, positive forward) and roll (about the body y axis,
/// positive right), turned by yaw counter-clockwise, meet the ground z = 0.
/// Corner order as Footprint: back-left, back-right, front-right, front-left.
std::array<Vector2d, 4> pinhole_corners(const Camera& cam, const Vector3d& position,
                                        double yaw_rad) {
  const double w = cam.sensor_width_mm;
  const double h = cam.sensor_height_mm;
  const double f = cam.focal_length_mm;
  // Pitch alpha takes the optical axis (0, 0, -1) to (0, sin alpha, -cos alpha);
  // roll beta takes it to (sin beta, 0, -cos beta).
  const Eigen::Matrix3d pitch = Eigen::AngleAxisd(cam.pitch_deg * kDeg, Vector3d::UnitX()).matrix();
  const Eigen::Matrix3d roll = Eigen::AngleAxisd(-cam.roll_deg * kDeg, Vector3d::UnitY()).matrix();
  const Eigen::Matrix3d yaw =
      Eigen::AngleAxisd(yaw_rad + cam.yaw_deg * kDeg, Vector3d::UnitZ()).matrix();
  const std::array<Vector3d, 4> sensor = {Vector3d(-w / 2, -h / 2, -f), Vector3d(w / 2, -h / 2, -f),
                                          Vector3d(w / 2, h / 2, -f), Vector3d(-w / 2, h / 2, -f)};
  std::array<Vector2d, 4> out;
  for (std::size_t i = 0; i < 4; ++i) {
    const Vector3d d = yaw * roll * pitch * sensor[i];
    const double t = position.z() / -d.z();
    out[i] = (position + t * d).head<2>();
  }
  return out;
}

void expect_corners_near(const Footprint& got, const std::array<Vector2d, 4>& want, double tol) {
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(got.corners[i].x(), want[i].x(), tol) << "corner " << i;
    EXPECT_NEAR(got.corners[i].y(), want[i].y(), tol) << "corner " << i;
  }
}

void expect_paper_size(double altitude, double width, double length) {
  const auto e = abt::sar::footprint_extent(Camera::rgb(), altitude);
  EXPECT_NEAR(e.width(), width, 0.005) << "at " << altitude << " m";
  EXPECT_NEAR(e.length(), length, 0.005) << "at " << altitude << " m";
  EXPECT_DOUBLE_EQ(e.left, -e.right);
  EXPECT_DOUBLE_EQ(e.back, -e.front);
}

TEST(Footprint, PaperWorkedValuesAtSixteenMetres) { expect_paper_size(16.0, 7.01, 5.17); }
TEST(Footprint, PaperWorkedValuesAtTenMetres) { expect_paper_size(10.0, 4.38, 3.23); }
TEST(Footprint, PaperWorkedValuesAtFivePointTwoFiveMetres) { expect_paper_size(5.25, 2.30, 1.70); }

TEST(Footprint, ZeroAltitudeIsAPoint) {
  const auto e = abt::sar::footprint_extent(Camera::rgb(), 0.0);
  EXPECT_EQ(e.width(), 0.0);
  EXPECT_EQ(e.length(), 0.0);
}

TEST(Footprint, BadAltitudeThrows) {
  EXPECT_THROW((void)abt::sar::footprint_extent(Camera::rgb(), -1.0), abt::InvalidArgument);
  EXPECT_THROW((void)abt::sar::footprint_extent(Camera::rgb(), std::nan("")), abt::InvalidArgument);
  EXPECT_THROW((void)abt::sar::footprint_extent(Camera::rgb(), INFINITY), abt::InvalidArgument);
  const std::string message =
      error_of([] { (void)abt::sar::footprint_extent(Camera::rgb(), -2.5); });
  EXPECT_NE(message.find("altitude"), std::string::npos) << message;
  EXPECT_NE(message.find("-2.5"), std::string::npos) << message;
}

TEST(Footprint, NadirCornersAreCounterClockwiseAroundTheUav) {
  const Vector3d p(3.0, -4.0, 16.0);
  const Footprint f = abt::sar::project_footprint(Camera::rgb(), p);
  EXPECT_LT(f.corners[0].x(), p.x());  // back-left
  EXPECT_LT(f.corners[0].y(), p.y());
  EXPECT_GT(f.corners[2].x(), p.x());  // front-right
  EXPECT_GT(f.corners[2].y(), p.y());
  double twice_area = 0.0;
  for (std::size_t i = 0; i < 4; ++i) {
    const Vector2d& a = f.corners[i];
    const Vector2d& b = f.corners[(i + 1) % 4];
    twice_area += a.x() * b.y() - a.y() * b.x();
  }
  EXPECT_GT(twice_area, 0.0);
  EXPECT_NEAR(f.centre().x(), p.x(), 1e-12);
  EXPECT_NEAR(f.centre().y(), p.y(), 1e-12);
}

TEST(Footprint, NadirMatchesPinholeRaysAtYawZero) {
  const Vector3d p(1.5, 2.5, 16.0);
  expect_corners_near(abt::sar::project_footprint(Camera::rgb(), p),
                      pinhole_corners(Camera::rgb(), p, 0.0), 1e-9);
}

TEST(Footprint, NadirMatchesPinholeRaysAtYawThirty) {
  const Vector3d p(-7.0, 11.0, 10.0);
  expect_corners_near(abt::sar::project_footprint(Camera::rgb(), p, 30.0 * kDeg),
                      pinhole_corners(Camera::rgb(), p, 30.0 * kDeg), 1e-9);
}

TEST(Footprint, NadirMatchesPinholeRaysAtYawNinety) {
  const Vector3d p(0.0, 0.0, 16.0);
  const Footprint f = abt::sar::project_footprint(Camera::rgb(), p, 90.0 * kDeg);
  expect_corners_near(f, pinhole_corners(Camera::rgb(), p, 90.0 * kDeg), 1e-9);
  // Turned a quarter counter-clockwise, the 7.01 m width now lies along y.
  EXPECT_NEAR(std::abs(f.corners[1].y() - f.corners[0].y()), 7.01, 0.005);
  EXPECT_NEAR(std::abs(f.corners[2].x() - f.corners[1].x()), 5.17, 0.005);
}

TEST(Footprint, MountingYawAddsToUavYaw) {
  Camera cam = Camera::rgb();
  cam.yaw_deg = 10.0;
  const Vector3d p(4.0, 5.0, 12.0);
  const Footprint a = abt::sar::project_footprint(cam, p, 20.0 * kDeg);
  const Footprint b = abt::sar::project_footprint(Camera::rgb(), p, 30.0 * kDeg);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_TRUE(a.corners[i].isApprox(b.corners[i], 1e-12));
  expect_corners_near(a, pinhole_corners(cam, p, 20.0 * kDeg), 1e-9);
}

/// Along the tilt the paper's Eqs. are exact: they are the pinhole camera's
/// near and far reach. Checked in the body frame (undoing the yaw).
void expect_tilted_reach_matches(const Camera& cam, double yaw_rad, bool along_y) {
  const Vector3d p(2.0, -3.0, 14.0);
  const Footprint got = abt::sar::project_footprint(cam, p, yaw_rad);
  const auto want = pinhole_corners(cam, p, yaw_rad);
  const Eigen::Matrix2d unturn = Eigen::Rotation2Dd(-yaw_rad).toRotationMatrix();
  for (std::size_t i = 0; i < 4; ++i) {
    const Vector2d g = unturn * (got.corners[i] - p.head<2>());
    const Vector2d w = unturn * (want[i] - p.head<2>());
    if (along_y) {
      EXPECT_NEAR(g.y(), w.y(), 1e-9) << "corner " << i;
    } else {
      EXPECT_NEAR(g.x(), w.x(), 1e-9) << "corner " << i;
    }
  }
}

TEST(Footprint, PitchedReachAlongTrackMatchesPinholeRays) {
  Camera cam = Camera::rgb();
  cam.pitch_deg = 20.0;
  expect_tilted_reach_matches(cam, 0.0, true);
  expect_tilted_reach_matches(cam, 30.0 * kDeg, true);
  const auto e = abt::sar::footprint_extent(cam, 14.0);
  EXPECT_GT(e.back, 0.0);  // 20 deg exceeds the 9.2 deg half FOV: all ahead
  EXPECT_NEAR(e.front, 14.0 * std::tan(20.0 * kDeg + std::atan(1.52 / 9.4)), 1e-12);
}

TEST(Footprint, RolledReachAcrossTrackMatchesPinholeRays) {
  Camera cam = Camera::rgb();
  cam.roll_deg = -25.0;
  expect_tilted_reach_matches(cam, 0.0, false);
  expect_tilted_reach_matches(cam, 90.0 * kDeg, false);
  const auto e = abt::sar::footprint_extent(cam, 14.0);
  EXPECT_LT(e.right, 0.0);  // rolled left beyond the half FOV
  EXPECT_NEAR(e.left, 14.0 * std::tan(-25.0 * kDeg - std::atan(2.06 / 9.4)), 1e-12);
}

TEST(Footprint, PitchedCrossTrackIsThePapersRectangleNotThePinholeTrapezoid) {
  // A tilted pinhole camera sees a trapezoid (wider at the far edge); Eqs.
  // footprint-1/2 keep the width of the nadir footprint at both ends. This
  // pins down that project_footprint implements the paper's rectangle.
  Camera cam = Camera::rgb();
  cam.pitch_deg = 20.0;
  const Vector3d p(0.0, 0.0, 16.0);
  const Footprint got = abt::sar::project_footprint(cam, p);
  const auto want = pinhole_corners(cam, p, 0.0);
  const double paper_width = 16.0 * 2.06 / 4.7;
  EXPECT_NEAR(got.corners[1].x() - got.corners[0].x(), paper_width, 1e-12);
  EXPECT_NEAR(got.corners[2].x() - got.corners[3].x(), paper_width, 1e-12);
  const double pinhole_far = want[2].x() - want[3].x();
  const double pinhole_near = want[1].x() - want[0].x();
  EXPECT_GT(pinhole_far, 1.1 * paper_width);
  EXPECT_GT(pinhole_far, pinhole_near);
}

TEST(Footprint, ContainsAgreesWithBoostOnRandomPoints) {
  std::mt19937_64 rng(20220305);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int inside = 0;
  int total = 0;
  for (int trial = 0; trial < 8; ++trial) {
    Camera cam = Camera::rgb();
    cam.pitch_deg = -30.0 + 60.0 * unit(rng);
    cam.roll_deg = -30.0 + 60.0 * unit(rng);
    const Vector3d p(-50.0 + 100.0 * unit(rng), -50.0 + 100.0 * unit(rng), 5.0 + 11.0 * unit(rng));
    const Footprint f = abt::sar::project_footprint(cam, p, 2.0 * std::numbers::pi * unit(rng));
    const BoostPolygon polygon = boost_polygon(f);
    Vector2d low = f.corners[0];
    Vector2d high = f.corners[0];
    for (const Vector2d& c : f.corners) {
      low = low.cwiseMin(c);
      high = high.cwiseMax(c);
    }
    const double x0 = low.x();
    const double y0 = low.y();
    const double dx = high.x() - x0;
    const double dy = high.y() - y0;
    for (int i = 0; i < 500; ++i) {
      const Vector2d q(x0 - 0.2 * dx + 1.4 * dx * unit(rng), y0 - 0.2 * dy + 1.4 * dy * unit(rng));
      const bool want = bg::covered_by(BoostPoint(q.x(), q.y()), polygon);
      ASSERT_EQ(f.contains(q), want)
          << "trial " << trial << " point (" << q.x() << ", " << q.y() << ")";
      inside += want ? 1 : 0;
      ++total;
    }
  }
  // The sample must exercise both answers.
  EXPECT_GT(inside, total / 5);
  EXPECT_LT(inside, total * 4 / 5);
}

TEST(Footprint, ContainsEdgesAndCornersButNotJustOutside) {
  Camera cam = Camera::rgb();
  cam.pitch_deg = 12.0;
  const Footprint f = abt::sar::project_footprint(cam, Vector3d(5.0, 7.0, 16.0), 30.0 * kDeg);
  const double size = (f.corners[2] - f.corners[0]).norm();
  for (std::size_t i = 0; i < 4; ++i) {
    const Vector2d& a = f.corners[i];
    const Vector2d& b = f.corners[(i + 1) % 4];
    EXPECT_TRUE(f.contains(a)) << "corner " << i;
    const Vector2d edge = b - a;
    const Vector2d outward = Vector2d(edge.y(), -edge.x()).normalized();  // counter-clockwise
    for (double t : {0.0, 0.1, 0.25, 0.5, 0.9, 1.0}) {
      const Vector2d on = a + t * edge;
      EXPECT_TRUE(f.contains(on)) << "edge " << i << " t " << t;
      EXPECT_FALSE(f.contains(on + 1e-6 * size * outward)) << "edge " << i << " t " << t;
      EXPECT_TRUE(f.contains(on - 1e-6 * size * outward)) << "edge " << i << " t " << t;
    }
    // Beyond a corner along the edge's line: outside.
    EXPECT_FALSE(f.contains(b + 1e-6 * edge)) << "edge " << i;
  }
  EXPECT_TRUE(f.contains(f.centre()));
}

TEST(AngleSumContains, NonConvexPolygonInEitherOrientationAgreesWithBoost) {
  // An L shape: the notch is outside although inside the bounding box.
  std::vector<Vector2d> shape = {{0, 0}, {10, 0}, {10, 3}, {3, 3}, {3, 8}, {0, 8}};
  const BoostPolygon polygon = boost_polygon(shape);
  std::vector<Vector2d> reversed(shape.rbegin(), shape.rend());
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> x(-1.0, 11.0);
  std::uniform_real_distribution<double> y(-1.0, 9.0);
  for (int i = 0; i < 3000; ++i) {
    const Vector2d q(x(rng), y(rng));
    const bool want = bg::covered_by(BoostPoint(q.x(), q.y()), polygon);
    ASSERT_EQ(abt::sar::angle_sum_contains(shape, q), want) << q.transpose();
    ASSERT_EQ(abt::sar::angle_sum_contains(reversed, q), want) << q.transpose();
  }
  EXPECT_FALSE(abt::sar::angle_sum_contains(shape, Vector2d(6.0, 5.0)));
  EXPECT_TRUE(abt::sar::angle_sum_contains(shape, Vector2d(3.0, 5.0)));  // on the notch edge
  EXPECT_TRUE(abt::sar::angle_sum_contains(shape, Vector2d(3.0, 3.0)));  // reflex corner
  EXPECT_TRUE(abt::sar::angle_sum_contains(shape, Vector2d(6.0, 3.0)));  // on an edge
  EXPECT_FALSE(abt::sar::angle_sum_contains(shape, Vector2d(6.0, 3.0 + 1e-6)));
}

TEST(Camera, RgbPresetIsThePapers) {
  const Camera c = Camera::rgb();
  EXPECT_EQ(c.sensor_width_mm, 2.06);
  EXPECT_EQ(c.sensor_height_mm, 1.52);
  EXPECT_EQ(c.focal_length_mm, 4.7);
  EXPECT_EQ(c.width_px, 640);
  EXPECT_EQ(c.height_px, 480);
  EXPECT_EQ(c.pitch_deg, 0.0);
  EXPECT_EQ(c.roll_deg, 0.0);
  EXPECT_EQ(c.yaw_deg, 0.0);
  EXPECT_NO_THROW(c.validate());
}

TEST(Camera, ThermalPresetSizes) {
  const Camera c = Camera::thermal();
  EXPECT_NEAR(c.sensor_width_mm, 10.88, 1e-12);
  EXPECT_NEAR(c.sensor_height_mm, 8.704, 1e-12);
  EXPECT_EQ(c.focal_length_mm, 19.0);
  EXPECT_EQ(c.width_px, 640);
  EXPECT_EQ(c.height_px, 512);
  EXPECT_EQ(c.pitch_deg, 0.0);
  EXPECT_NO_THROW(c.validate());
  const auto e = abt::sar::footprint_extent(c, 16.0);
  EXPECT_NEAR(e.width(), 16.0 * 10.88 / 19.0, 1e-12);   // 9.16 m
  EXPECT_NEAR(e.length(), 16.0 * 8.704 / 19.0, 1e-12);  // 7.33 m
}

struct BadField {
  std::string field;
  std::function<void(Camera&)> spoil;
};

TEST(Camera, ValidateNamesEachBadField) {
  const std::vector<BadField> cases = {
      {"sensor_width_mm", [](Camera& c) { c.sensor_width_mm = 0.0; }},
      {"sensor_width_mm", [](Camera& c) { c.sensor_width_mm = std::nan(""); }},
      {"sensor_height_mm", [](Camera& c) { c.sensor_height_mm = -1.52; }},
      {"sensor_height_mm", [](Camera& c) { c.sensor_height_mm = INFINITY; }},
      {"focal_length_mm", [](Camera& c) { c.focal_length_mm = -1.0; }},
      {"focal_length_mm", [](Camera& c) { c.focal_length_mm = 0.0; }},
      {"width_px", [](Camera& c) { c.width_px = 0; }},
      {"height_px", [](Camera& c) { c.height_px = -480; }},
      {"pitch_deg", [](Camera& c) { c.pitch_deg = std::nan(""); }},
      {"pitch_deg", [](Camera& c) { c.pitch_deg = 81.0; }},  // + 9.19 deg half FOV
      {"pitch_deg", [](Camera& c) { c.pitch_deg = -85.0; }},
      {"roll_deg", [](Camera& c) { c.roll_deg = -INFINITY; }},
      {"roll_deg", [](Camera& c) { c.roll_deg = 78.0; }},  // + 12.36 deg half FOV
      {"yaw_deg", [](Camera& c) { c.yaw_deg = std::nan(""); }},
  };
  for (const BadField& bad : cases) {
    Camera cam = Camera::rgb();
    bad.spoil(cam);
    SCOPED_TRACE(bad.field);
    const std::string message = error_of([&] { cam.validate("scenario.yaml: camera"); });
    EXPECT_NE(message.find("scenario.yaml: camera." + bad.field + ": "), std::string::npos)
        << message;
  }
}

TEST(Camera, ValidateMessageShowsTheValue) {
  Camera cam = Camera::rgb();
  cam.focal_length_mm = -1.0;
  EXPECT_EQ(error_of([&] { cam.validate(); }), "camera.focal_length_mm: must be positive, got -1");
}

TEST(Camera, ValidateAcceptsTiltsJustBelowTheHorizon) {
  Camera cam = Camera::rgb();
  cam.pitch_deg = 80.0;  // 80 + 9.19 < 90
  cam.roll_deg = -77.0;  // 77 + 12.36 < 90
  EXPECT_NO_THROW(cam.validate());
  const auto e = abt::sar::footprint_extent(cam, 16.0);
  EXPECT_TRUE(std::isfinite(e.front));
  EXPECT_GT(e.front, e.back);
  EXPECT_TRUE(std::isfinite(e.left));
  EXPECT_GT(e.right, e.left);
}

}  // namespace
