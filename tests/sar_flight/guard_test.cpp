// The setpoint guard (abt/sar/flight/guard.hpp): what it passes, clamps and
// holds, on convex and non-convex polygons, and the limits it refuses.
#include "abt/sar/flight/guard.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "abt/sar/flight/scenario.hpp"
#include "sar/sar_test_support.hpp"

namespace {

using abt::sar::Scenario;
using abt::sar::SetpointGuard;
using abt::sar::test::error_of;

const Scenario& trial() {
  static const Scenario scenario = abt::sar::default_scenario();
  return scenario;
}

// ---- SetpointGuard ----

std::vector<Eigen::Vector2d> square(double side) {
  return {{0.0, 0.0}, {side, 0.0}, {side, side}, {0.0, side}};
}

TEST(SetpointGuard, PassesWhatIsInsideTheLimits) {
  SetpointGuard guard(square(50.0), 5.0, 16.0, 0.5);
  const SetpointGuard::Result r = guard.apply({10.0, 20.0, 8.0});
  EXPECT_EQ(r.action, SetpointGuard::Action::passed);
  EXPECT_EQ(r.setpoint, Eigen::Vector3d(10.0, 20.0, 8.0));
}

TEST(SetpointGuard, ClampsAltitudeToTheLimits) {
  SetpointGuard guard(square(50.0), 5.25, 16.0, 0.5);
  EXPECT_DOUBLE_EQ(guard.apply({10.0, 10.0, 2.0}).setpoint.z(), 5.25);
  EXPECT_DOUBLE_EQ(guard.apply({10.0, 10.0, -3.0}).setpoint.z(), 5.25);
  EXPECT_DOUBLE_EQ(guard.apply({10.0, 10.0, 40.0}).setpoint.z(), 16.0);
  EXPECT_EQ(guard.apply({10.0, 10.0, 40.0}).action, SetpointGuard::Action::clamped);
}

TEST(SetpointGuard, PullsAPointOutsideToTheNearestEdgeWithinTheMargin) {
  SetpointGuard guard(square(50.0), 5.0, 16.0, 1.0);
  const SetpointGuard::Result r = guard.apply({80.0, 20.0, 8.0});
  EXPECT_EQ(r.action, SetpointGuard::Action::clamped);
  // The nearest edge is x = 50; the result is just inside its margin.
  EXPECT_NEAR(r.setpoint.x(), 49.0, 0.3);
  EXPECT_NEAR(r.setpoint.y(), 20.0, 0.5);
  EXPECT_TRUE(guard.admits(r.setpoint));
  // A point inside but within the margin of an edge is moved in as well.
  EXPECT_EQ(guard.apply({49.8, 20.0, 8.0}).action, SetpointGuard::Action::clamped);
}

TEST(SetpointGuard, HoldsTheLastSetpointForANonFiniteOne) {
  SetpointGuard guard(square(50.0), 5.0, 16.0, 0.5);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Before any setpoint, the anchor (inside, at z_min).
  const SetpointGuard::Result first = guard.apply({nan, 1.0, 8.0});
  EXPECT_EQ(first.action, SetpointGuard::Action::held);
  EXPECT_EQ(first.setpoint, Eigen::Vector3d(guard.anchor().x(), guard.anchor().y(), 5.0));
  (void)guard.apply({12.0, 13.0, 9.0});
  const SetpointGuard::Result held =
      guard.apply({1.0, std::numeric_limits<double>::infinity(), 8.0});
  EXPECT_EQ(held.action, SetpointGuard::Action::held);
  EXPECT_EQ(held.setpoint, Eigen::Vector3d(12.0, 13.0, 9.0));
}

TEST(SetpointGuard, NothingItSendsLeavesTheLimits) {
  // The trial's polygon (not a rectangle in the local frame) and anything at
  // all: far away, inside, on the edges, not finite.
  SetpointGuard guard(trial().area, trial().settings.z_min, trial().settings.z_max, 0.5);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coordinate(-300.0, 300.0);
  std::uniform_real_distribution<double> height(-50.0, 80.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < 3000; ++i) {
    Eigen::Vector3d wanted(coordinate(rng), coordinate(rng), height(rng));
    if (i % 10 == 3) wanted.y() = nan;
    if (i % 10 == 5) wanted.head<2>() = trial().area[static_cast<std::size_t>(i) % 4];
    const Eigen::Vector3d sent = guard.apply(wanted).setpoint;
    ASSERT_TRUE(guard.admits(sent)) << "for " << wanted.transpose() << " sent " << sent.transpose();
  }
}

TEST(SetpointGuard, RefusesLimitsItCannotKeep) {
  EXPECT_NE(error_of([] {
              SetpointGuard({{0, 0}, {1, 0}}, 5.0, 16.0);
            }).find("at least 3 corners, got 2"),
            std::string::npos);
  EXPECT_NE(error_of([] { SetpointGuard(square(10.0), 16.0, 5.0); }).find("z_min < z_max"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              SetpointGuard(square(10.0), 5.0, 16.0, -1.0);
            }).find("margin must be >= 0, got -1"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              SetpointGuard(square(2.0), 5.0, 16.0, 1.5);
            }).find("no point of the survey polygon lies 1.5 m inside"),
            std::string::npos);
}

TEST(SetpointGuard, PullsAPointInANonConvexNotchToTheNearestInsidePoint) {
  // A U: two 10 m arms over a 10 m base, the notch between them open to the
  // north. A point in the notch goes to the nearer arm's inner edge, not
  // towards the middle of the polygon (which lies in the notch's mouth).
  const std::vector<Eigen::Vector2d> u = {{0.0, 0.0},   {30.0, 0.0},  {30.0, 30.0}, {20.0, 30.0},
                                          {20.0, 10.0}, {10.0, 10.0}, {10.0, 30.0}, {0.0, 30.0}};
  SetpointGuard guard(u, 5.0, 16.0, 0.5);
  const SetpointGuard::Result r = guard.apply({12.0, 25.0, 10.0});
  EXPECT_EQ(r.action, SetpointGuard::Action::clamped);
  // Boost.Geometry's buffer places the shrunk edges to about a micrometre.
  constexpr double kBuffer = 1e-5;
  EXPECT_NEAR(r.setpoint.x(), 9.5, kBuffer);
  EXPECT_NEAR(r.setpoint.y(), 25.0, kBuffer);
  EXPECT_TRUE(guard.admits(r.setpoint));
  // Below the notch: up against the base's top edge, less the margin.
  const SetpointGuard::Result below = guard.apply({15.0, 12.0, 10.0});
  EXPECT_NEAR(below.setpoint.x(), 15.0, kBuffer);
  EXPECT_NEAR(below.setpoint.y(), 9.5, kBuffer);
  // Every point of a grid over and around the U lands inside the limits,
  // and a point already inside stays where it is.
  for (double x = -5.0; x <= 35.0; x += 0.7) {
    for (double y = -5.0; y <= 35.0; y += 0.7) {
      const Eigen::Vector3d wanted(x, y, 10.0);
      const Eigen::Vector3d sent = guard.limit(wanted);
      EXPECT_TRUE(guard.admits(sent)) << x << ", " << y << " -> " << sent.transpose();
      if (guard.admits(wanted)) {
        EXPECT_EQ(sent, wanted);
      }
    }
  }
  EXPECT_TRUE(guard.admits({guard.anchor().x(), guard.anchor().y(), 10.0}));
}

TEST(SetpointGuard, RefusesAPolygonWhoseEdgesCross) {
  const std::vector<Eigen::Vector2d> bow_tie = {{0.0, 0.0}, {10.0, 10.0}, {10.0, 0.0}, {0.0, 10.0}};
  const std::string what = error_of([&] { SetpointGuard(bow_tie, 5.0, 16.0); });
  EXPECT_NE(what.find("SetpointGuard: the survey polygon is not a simple polygon"),
            std::string::npos)
      << what;
}

}  // namespace
