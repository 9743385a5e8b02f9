// The test areas shipped beside the field trial
// (models/sar_flight/scenarios/): each reads with its world, its sites lie
// where its comments say (one in the open, one beside a tree), and each is
// the shape it is there to test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "abt/sar/camera.hpp"
#include "abt/sar/sim/scenario.hpp"

namespace {

const std::string kScenarios = std::string(ABT_SAR_FLIGHT_DIR) + "/scenarios/";

/// The distance from `p` to the nearest tree's canopy edge (m), negative
/// inside.
double to_canopy(const abt::sar::SimScenario& s, const Eigen::Vector2d& p) {
  double best = 1e9;
  for (const abt::sar::Cylinder& c : s.scene.cylinders) {
    best = std::min(best, (p - c.centre).norm() - c.radius);
  }
  return best;
}

void expect_sites_open_and_by_a_tree(const abt::sar::SimScenario& s) {
  const Eigen::Vector2d open = s.world.site("open").position;
  const Eigen::Vector2d tree = s.world.site("tree").position;
  // Farther than half the footprint's diagonal at 16 m (4.4 m): no canopy in
  // the frame that holds the victim in its middle.
  EXPECT_GT(to_canopy(s, open), 5.0) << "the open site is away from every canopy";
  EXPECT_GT(to_canopy(s, tree), 0.0) << "the tree site is outside the canopy";
  EXPECT_LT(to_canopy(s, tree), 2.0) << "the tree site is beside a canopy";
  EXPECT_TRUE(abt::sar::angle_sum_contains(s.area, open));
  EXPECT_TRUE(abt::sar::angle_sum_contains(s.area, tree));
}

TEST(ShippedScenarios, RotatedPaddockIsARotatedRectangleWithThreeTreesAndACar) {
  const abt::sar::SimScenario s = abt::sar::load_sim_scenario(kScenarios + "rotated_paddock.yaml");
  ASSERT_EQ(s.area.size(), 4U);
  const Eigen::Vector2d across = s.area[1] - s.area[0];
  const Eigen::Vector2d along = s.area[3] - s.area[0];
  EXPECT_NEAR(across.norm(), 40.0, 0.2);
  EXPECT_NEAR(along.norm(), 90.0, 0.3);
  EXPECT_NEAR(across.dot(along) / (across.norm() * along.norm()), 0.0, 1e-3);
  // Neither side runs along a local axis: 30 degrees off.
  EXPECT_NEAR(std::atan2(across.y(), across.x()) * 180.0 / std::numbers::pi, 30.0, 0.3);
  EXPECT_EQ(s.scene.cylinders.size(), 3U);
  EXPECT_EQ(s.scene.boxes.size(), 1U);
  ASSERT_EQ(s.world.look_alikes.size(), 1U);
  expect_sites_open_and_by_a_tree(s);
}

TEST(ShippedScenarios, LShapedFieldIsNotConvex) {
  const abt::sar::SimScenario s = abt::sar::load_sim_scenario(kScenarios + "l_shaped_field.yaml");
  ASSERT_EQ(s.area.size(), 6U);
  Eigen::Vector2d low = s.area[0];
  Eigen::Vector2d high = s.area[0];
  for (const Eigen::Vector2d& c : s.area) {
    low = low.cwiseMin(c);
    high = high.cwiseMax(c);
  }
  // The middle of its bounding box (and the corners' mean) lie outside it.
  EXPECT_FALSE(abt::sar::angle_sum_contains(s.area, 0.5 * (low + high)));
  EXPECT_EQ(s.scene.cylinders.size(), 2U);
  EXPECT_EQ(s.scene.boxes.size(), 1U);
  expect_sites_open_and_by_a_tree(s);
}

}  // namespace
