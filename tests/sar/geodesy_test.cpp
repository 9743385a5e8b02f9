#include "abt/sar/geodesy.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <numbers>
#include <string>

#include "sar/sar_test_support.hpp"

namespace {

using abt::sar::GeoPoint;
using abt::sar::LocalFrame;
using abt::sar::test::error_of;

/// The survey corners of Tab. survey_params_rgb (Sandino et al. 2022).
constexpr GeoPoint bottom_left{-27.3892765, 152.8727722, 0.0};
constexpr GeoPoint bottom_right{-27.3892746, 152.8730164, 0.0};
constexpr GeoPoint top_right{-27.3887138, 152.8730164, 0.0};
constexpr GeoPoint top_left{-27.3887138, 152.8727722, 0.0};
/// The paper's home position p_u0.
constexpr GeoPoint home{-27.3897972, 152.8732300, 0.0};

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double inf = std::numeric_limits<double>::infinity();

void show(const char* name, const Eigen::Vector3d& p) {
  std::cout << std::fixed << std::setprecision(4) << "  " << name << " -> (" << p.x() << ", "
            << p.y() << ", " << p.z() << ") m\n";
}

TEST(LocalFrame, PaperCornersMapToTheSurveyRectangle) {
  const LocalFrame frame(bottom_left);
  const Eigen::Vector3d bl = frame.to_local(bottom_left);
  const Eigen::Vector3d br = frame.to_local(bottom_right);
  const Eigen::Vector3d tr = frame.to_local(top_right);
  const Eigen::Vector3d tl = frame.to_local(top_left);
  show("bottom-left", bl);
  show("bottom-right", br);
  show("top-right", tr);
  show("top-left", tl);

  EXPECT_NEAR(bl.norm(), 0.0, 1e-9);
  // On WGS84 the area is 24.15 m wide and 62.35 m tall. A sphere of radius
  // 6371 km gives 24.11 x 62.57 m, which is where the often quoted 62.6 m comes
  // from; the ellipsoid's meridian radius at 27 deg S is 0.35 % shorter.
  EXPECT_NEAR(br.x(), 24.15, 0.01);
  EXPECT_NEAR(br.y(), 0.21, 0.01);
  EXPECT_NEAR(tr.x(), 24.15, 0.01);
  EXPECT_NEAR(tr.y(), 62.35, 0.01);
  EXPECT_NEAR(tl.x(), 0.0, 0.01);
  EXPECT_NEAR(tl.y(), 62.35, 0.01);
  // The tangent plane drops below the ellipsoid by d^2 / 2R: well under 1 cm
  // here.
  for (const auto& corner : {br, tr, tl}) EXPECT_NEAR(corner.z(), 0.0, 0.01);
}

/// Metres per radian of latitude (the meridian radius M) and of longitude
/// (N cos phi) on WGS84: closed forms, independent of GeographicLib.
Eigen::Vector2d wgs84_metres_per_radian(double latitude_deg) {
  constexpr double a = 6378137.0;
  constexpr double f = 1.0 / 298.257223563;
  constexpr double e2 = f * (2.0 - f);
  const double phi = latitude_deg * std::numbers::pi / 180.0;
  const double w = 1.0 - e2 * std::sin(phi) * std::sin(phi);
  const double meridian = a * (1.0 - e2) / (w * std::sqrt(w));
  const double normal = a / std::sqrt(w);
  return {normal * std::cos(phi), meridian};
}

TEST(LocalFrame, PaperCornersAgreeWithTheEllipsoidsRadiiOfCurvature) {
  const LocalFrame frame(bottom_left);
  constexpr double to_rad = std::numbers::pi / 180.0;
  for (const GeoPoint& corner : {bottom_right, top_right, top_left}) {
    const double mid_lat = 0.5 * (corner.latitude_deg + bottom_left.latitude_deg);
    const Eigen::Vector2d scale = wgs84_metres_per_radian(mid_lat);
    const double east = scale.x() * (corner.longitude_deg - bottom_left.longitude_deg) * to_rad;
    const double north = scale.y() * (corner.latitude_deg - bottom_left.latitude_deg) * to_rad;
    const Eigen::Vector3d local = frame.to_local(corner);
    EXPECT_NEAR(local.x(), east, 0.005);
    EXPECT_NEAR(local.y(), north, 0.005);
  }
}

TEST(LocalFrame, RoundTripIsWithinAMillimetreOverTheSurvey) {
  const LocalFrame frame(bottom_left);
  double max_error = 0.0;
  int points = 0;
  // A margin of 10 m around the 24 x 63 m area, from the ground to 30 m.
  for (double x = -10.0; x <= 35.0; x += 2.5) {
    for (double y = -10.0; y <= 75.0; y += 2.5) {
      for (double z = 0.0; z <= 30.0; z += 5.0) {
        const Eigen::Vector3d local(x, y, z);
        const Eigen::Vector3d back = frame.to_local(frame.to_geodetic(local));
        max_error = std::max(max_error, (back - local).norm());
        ++points;
      }
    }
  }
  std::cout << std::scientific << std::setprecision(3) << "  round trip over " << points
            << " points: max error " << max_error << " m\n";
  EXPECT_LT(max_error, 1e-3);
}

TEST(LocalFrame, EastIsPlusXNorthIsPlusYUpIsPlusZ) {
  const LocalFrame frame(bottom_left);
  GeoPoint east = bottom_left;
  east.longitude_deg += 1e-4;
  GeoPoint north = bottom_left;
  north.latitude_deg += 1e-4;
  GeoPoint up = bottom_left;
  up.altitude_m += 10.0;

  const Eigen::Vector3d e = frame.to_local(east);
  const Eigen::Vector3d n = frame.to_local(north);
  const Eigen::Vector3d u = frame.to_local(up);
  EXPECT_GT(e.x(), 9.0);
  EXPECT_NEAR(e.y(), 0.0, 0.01);
  EXPECT_GT(n.y(), 10.0);
  EXPECT_NEAR(n.x(), 0.0, 0.01);
  EXPECT_NEAR(u.z(), 10.0, 1e-6);
  EXPECT_NEAR(u.head<2>().norm(), 0.0, 1e-6);
}

TEST(LocalFrame, PaperHomeIsSouthOfTheAreaAndEastOfItsEastEdge) {
  const LocalFrame frame(bottom_left);
  const Eigen::Vector3d p = frame.to_local(home);
  const Eigen::Vector3d east_edge = frame.to_local(bottom_right);
  show("home p_u0", p);
  EXPECT_NEAR(p.y(), -57.7, 0.5);  // south of the origin
  EXPECT_NEAR(p.x(), 45.2, 0.5);   // east of the origin ...
  EXPECT_NEAR(p.x() - east_edge.x(), 21.1,
              0.5);  // ... and 21 m east of the east edge
}

TEST(LocalFrame, KeepsItsOriginAndCopiesConvertAlike) {
  const LocalFrame frame(bottom_left);
  EXPECT_EQ(frame.origin(), bottom_left);
  const LocalFrame copy = frame;  // NOLINT(performance-unnecessary-copy-initialization)
  EXPECT_EQ(copy.origin(), bottom_left);
  EXPECT_EQ(copy.to_local(top_right), frame.to_local(top_right));
}

TEST(LocalFrame, AcceptsTheLimitsOfTheRanges) {
  EXPECT_NO_THROW(LocalFrame(GeoPoint{90.0, 180.0, 0.0}));
  EXPECT_NO_THROW(LocalFrame(GeoPoint{-90.0, -180.0, -100.0}));
}

TEST(LocalFrame, BadOriginThrowsWithTheValueInTheMessage) {
  const std::string lat_nan = error_of([] { LocalFrame(GeoPoint{nan, 152.0, 0.0}); });
  EXPECT_NE(lat_nan.find("latitude nan"), std::string::npos) << lat_nan;
  EXPECT_NE(lat_nan.find("origin"), std::string::npos) << lat_nan;

  const std::string lat_91 = error_of([] { LocalFrame(GeoPoint{91.0, 152.0, 0.0}); });
  EXPECT_NE(lat_91.find("latitude 91 "), std::string::npos) << lat_91;

  const std::string lon_181 = error_of([] { LocalFrame(GeoPoint{-27.0, 181.0, 0.0}); });
  EXPECT_NE(lon_181.find("longitude 181 "), std::string::npos) << lon_181;

  const std::string alt_inf = error_of([] { LocalFrame(GeoPoint{-27.0, 152.0, inf}); });
  EXPECT_NE(alt_inf.find("altitude inf"), std::string::npos) << alt_inf;
}

TEST(LocalFrame, BadPointThrowsWithTheValueInTheMessage) {
  const LocalFrame frame(bottom_left);
  const std::string lat_91 = error_of([&] { (void)frame.to_local(GeoPoint{91.0, 152.0, 0.0}); });
  EXPECT_NE(lat_91.find("to_local"), std::string::npos) << lat_91;
  EXPECT_NE(lat_91.find("latitude 91 "), std::string::npos) << lat_91;

  const std::string lon_181 = error_of([&] { (void)frame.to_local(GeoPoint{-27.0, 181.0, 0.0}); });
  EXPECT_NE(lon_181.find("longitude 181 "), std::string::npos) << lon_181;

  const std::string lon_nan = error_of([&] { (void)frame.to_local(GeoPoint{-27.0, nan, 0.0}); });
  EXPECT_NE(lon_nan.find("longitude nan"), std::string::npos) << lon_nan;

  const std::string y_nan =
      error_of([&] { (void)frame.to_geodetic(Eigen::Vector3d(1.0, nan, 0.0)); });
  EXPECT_NE(y_nan.find("to_geodetic"), std::string::npos) << y_nan;
  EXPECT_NE(y_nan.find("y nan"), std::string::npos) << y_nan;
}

}  // namespace
