#include "abt/sar/occupancy.hpp"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "sar/sar_test_support.hpp"

namespace {

namespace fs = std::filesystem;
using abt::sar::Box;
using abt::sar::Cylinder;
using abt::sar::OccupancyMap;
using abt::sar::Scene;
using abt::sar::test::error_of;
using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kRes = 0.25;

/// The paper's field (24 x 62 m): a 5 m tree near L2 and the car that caused
/// the false positives. The tree's centre sits on a voxel corner, so its
/// voxel columns are symmetric about it.
Cylinder paper_tree() { return {"tree", Vector2d(6.0, 20.0), 2.0, 0.0, 5.0}; }
Box paper_car() { return {"car", Vector3d(15.0, 40.0, 0.0), Vector3d(19.5, 41.8, 1.5)}; }

Scene paper_scene() {
  Scene scene;
  scene.resolution = kRes;
  scene.boxes.push_back(paper_car());
  scene.cylinders.push_back(paper_tree());
  return scene;
}

const OccupancyMap& paper_map() {
  static const OccupancyMap map = OccupancyMap::from_scene(paper_scene());
  return map;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// Voxel centres of the grid OctoMap uses: (k + 0.5) * res.
double centre(int k) { return (k + 0.5) * kRes; }

/// Counts the voxel centres inside the shapes, independently of the map.
std::size_t centres_in_tree(const Cylinder& c) {
  std::size_t n = 0;
  for (int x = -100; x < 100; ++x) {
    for (int y = -100; y < 200; ++y) {
      const double dx = centre(x) - c.centre.x();
      const double dy = centre(y) - c.centre.y();
      if (dx * dx + dy * dy > c.radius * c.radius) continue;
      for (int z = -10; z < 40; ++z) {
        if (centre(z) >= c.base && centre(z) <= c.base + c.height) ++n;
      }
    }
  }
  return n;
}

std::size_t centres_in_box(const Box& b) {
  std::size_t n = 0;
  for (int x = -100; x < 200; ++x) {
    for (int y = -100; y < 400; ++y) {
      for (int z = -10; z < 40; ++z) {
        const Vector3d c(centre(x), centre(y), centre(z));
        if ((c.array() >= b.min.array()).all() && (c.array() <= b.max.array()).all()) ++n;
      }
    }
  }
  return n;
}

/// The oracle: every occupied leaf of the tree as a cube, from OctoMap's own
/// key-to-coordinate conversion and node size.
struct Leaf {
  Vector3d low;
  Vector3d high;
};

std::vector<Leaf> occupied_leaves(const octomap::OcTree& tree) {
  std::vector<Leaf> leaves;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const unsigned depth = it.getDepth();
    const Vector3d c(tree.keyToCoord(it.getKey()[0], depth), tree.keyToCoord(it.getKey()[1], depth),
                     tree.keyToCoord(it.getKey()[2], depth));
    const double half = it.getSize() / 2.0;
    leaves.push_back({c.array() - half, c.array() + half});
  }
  return leaves;
}

double leaf_distance2(const Vector3d& p, const Leaf& leaf) {
  const Vector3d below = (leaf.low - p).cwiseMax(0.0);
  const Vector3d above = (p - leaf.high).cwiseMax(0.0);
  return (below + above).squaredNorm();
}

bool brute_collides(const std::vector<Leaf>& leaves, const Vector3d& p, double r) {
  return std::any_of(leaves.begin(), leaves.end(),
                     [&](const Leaf& leaf) { return leaf_distance2(p, leaf) <= r * r; });
}

/// Least squared distance from the segment to the leaf: the distance along
/// the segment is convex, so golden-section search finds it; both ends are
/// evaluated exactly as well.
double segment_distance2(const Vector3d& a, const Vector3d& b, const Leaf& leaf) {
  const auto f = [&](double t) { return leaf_distance2(a + t * (b - a), leaf); };
  double best = std::min(leaf_distance2(a, leaf), leaf_distance2(b, leaf));
  const double ratio = (std::sqrt(5.0) - 1.0) / 2.0;
  double lo = 0.0;
  double hi = 1.0;
  double x1 = hi - ratio * (hi - lo);
  double x2 = lo + ratio * (hi - lo);
  double f1 = f(x1);
  double f2 = f(x2);
  for (int i = 0; i < 90; ++i) {
    if (f1 <= f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - ratio * (hi - lo);
      f1 = f(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + ratio * (hi - lo);
      f2 = f(x2);
    }
  }
  return std::min({best, f1, f2});
}

bool brute_blocked(const std::vector<Leaf>& leaves, const Vector3d& a, const Vector3d& b,
                   double r) {
  const Vector3d low = a.cwiseMin(b).array() - r;
  const Vector3d high = a.cwiseMax(b).array() + r;
  for (const Leaf& leaf : leaves) {
    if ((leaf.high.array() < low.array()).any() || (leaf.low.array() > high.array()).any())
      continue;
    if (segment_distance2(a, b, leaf) <= r * r) return true;
  }
  return false;
}

/// Each test reads and writes its map files in a scratch directory of its own.
class OccupancyFiles : public abt::sar::test::ScratchDirectory {
 protected:
  /// load()'s error for the file, checked to name the path and to leave
  /// stderr alone.
  static std::string load_error(const fs::path& path) {
    testing::internal::CaptureStderr();
    const std::string message = error_of([&] { (void)OccupancyMap::load(path); });
    const std::string printed = testing::internal::GetCapturedStderr();
    EXPECT_EQ(printed, "") << "loading " << path << " printed";
    EXPECT_TRUE(contains(message, path.string())) << message;
    return message;
  }
};

/// A hand-made .bt payload: a chain of first children from the root down to
/// one leaf at `depth`, occupied (binary code 10) unless `free_leaf`.
std::string chain_bt(int depth, double resolution, bool free_leaf = false) {
  std::string data;
  for (int level = 0; level + 1 < depth; ++level) data += std::string("\x03\x00", 2);
  data += free_leaf ? std::string("\x01\x00", 2) : std::string("\x02\x00", 2);
  std::ostringstream out;
  out << "# Octomap OcTree binary file\nid OcTree\nsize " << depth + 1 << "\nres " << resolution
      << "\ndata\n"
      << data;
  return out.str();
}

// ---------------------------------------------------------------- building

TEST(OccupancyMap, VoxelCountsMatchTheShapes) {
  const std::size_t tree_voxels = centres_in_tree(paper_tree());
  const std::size_t car_voxels = centres_in_box(paper_car());
  EXPECT_EQ(car_voxels, 18U * 7U * 6U);  // 4.5 / 0.25, 1.75 / 0.25 (41.875 > 41.8), 1.5 / 0.25
  EXPECT_EQ(paper_map().occupied_voxels(), tree_voxels + car_voxels);

  const double voxel = kRes * kRes * kRes;
  const double tree_volume = std::numbers::pi * 2.0 * 2.0 * 5.0 / voxel;
  const double car_volume = 4.5 * 1.8 * 1.5 / voxel;
  EXPECT_NEAR(static_cast<double>(tree_voxels), tree_volume, 0.05 * tree_volume);
  EXPECT_NEAR(static_cast<double>(car_voxels), car_volume, 0.05 * car_volume);
  EXPECT_DOUBLE_EQ(paper_map().resolution(), kRes);
  EXPECT_FALSE(paper_map().empty());
}

TEST(OccupancyMap, PrunedLeavesCountAtTheFinestResolution) {
  const octomap::OcTree* tree = paper_map().tree();
  ASSERT_NE(tree, nullptr);
  std::size_t leaves = 0;
  std::size_t coarse = 0;
  std::uint64_t voxels = 0;
  for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
    ASSERT_TRUE(tree->isNodeOccupied(*it));
    ++leaves;
    const auto span = static_cast<std::uint64_t>(std::llround(it.getSize() / kRes));
    if (span > 1) ++coarse;
    voxels += span * span * span;
  }
  EXPECT_GT(coarse, 0U) << "the solid shapes should prune into coarser leaves";
  EXPECT_LT(leaves, paper_map().occupied_voxels());
  EXPECT_EQ(voxels, paper_map().occupied_voxels());
}

TEST(OccupancyMap, EmptyMaps) {
  const OccupancyMap none;
  EXPECT_EQ(none.tree(), nullptr);
  EXPECT_TRUE(none.empty());
  EXPECT_EQ(none.occupied_voxels(), 0U);
  EXPECT_DOUBLE_EQ(none.resolution(), Scene{}.resolution);
  EXPECT_FALSE(none.collides(Vector3d::Zero(), 100.0));
  EXPECT_FALSE(none.path_blocked(Vector3d::Zero(), Vector3d(100, 0, 0), 10.0));

  Scene scene;
  scene.resolution = 0.5;
  const OccupancyMap blank = OccupancyMap::from_scene(scene);
  ASSERT_NE(blank.tree(), nullptr);
  EXPECT_TRUE(blank.empty());
  EXPECT_DOUBLE_EQ(blank.resolution(), 0.5);
  EXPECT_FALSE(blank.collides(Vector3d::Zero(), 100.0));
}

TEST(OccupancyMap, CopiesShareTheMap) {
  const OccupancyMap copy = paper_map();
  EXPECT_EQ(copy.tree(), paper_map().tree());
  EXPECT_TRUE(copy.collides(Vector3d(6.0, 20.0, 2.5), 0.0));
}

TEST(OccupancyMap, ObstaclesFarApartStayExact) {
  // 8 km apart: the collision index covers them without a dense grid.
  Scene scene;
  scene.boxes.push_back({"west", Vector3d(-4000.0, -4000.0, 0.0), Vector3d(-3999.0, -3999.0, 1.0)});
  scene.boxes.push_back({"east", Vector3d(4000.0, 4000.0, 0.0), Vector3d(4001.0, 4001.0, 1.0)});
  const OccupancyMap map = OccupancyMap::from_scene(scene);
  EXPECT_EQ(map.occupied_voxels(), 2U * 4U * 4U * 4U);
  EXPECT_TRUE(map.collides(Vector3d(-3999.5, -3999.5, 0.5), 0.0));
  EXPECT_TRUE(map.collides(Vector3d(4000.5, 4000.5, 0.5), 0.0));
  EXPECT_TRUE(map.collides(Vector3d(4001.25, 4000.5, 0.5), 0.25));
  EXPECT_FALSE(map.collides(Vector3d(4001.25, 4000.5, 0.5), 0.2));
  EXPECT_FALSE(map.collides(Vector3d(0.0, 0.0, 0.5), 10.0));
  EXPECT_TRUE(
      map.path_blocked(Vector3d(-4010.0, -3999.5, 0.5), Vector3d(4010.0, -3999.5, 0.5), 0.1));
  EXPECT_FALSE(map.path_blocked(Vector3d(-4010.0, 0.0, 0.5), Vector3d(4010.0, 0.0, 0.5), 1.0));
}

// ---------------------------------------------------------------- collides

TEST(OccupancyMap, CrashesIntoTheTreeCanopy) {
  const OccupancyMap& map = paper_map();
  EXPECT_TRUE(map.collides(Vector3d(6.0, 20.0, 2.5), 0.2));
  EXPECT_TRUE(map.collides(Vector3d(7.5, 20.0, 4.5), 0.0));
  // The row y in [20, 20.25] ends at x = 8.0: the centre 7.875 is inside the
  // circle (1.875^2 + 0.125^2 <= 4), 8.125 is not.
  EXPECT_TRUE(map.collides(Vector3d(8.25, 20.125, 2.5), 0.25));  // touching counts
  EXPECT_FALSE(map.collides(Vector3d(8.25, 20.125, 2.5), 0.24));
  // Rows up to y = 20.75 reach x = 8.0, the two above only 7.75: near that
  // step the nearest point is the cube's edge at (8.0, 20.75), 0.625 away
  // (its voxel's centre is 0.8 away).
  EXPECT_TRUE(map.collides(Vector3d(8.5, 21.125, 2.5), 0.625));
  EXPECT_FALSE(map.collides(Vector3d(8.5, 21.125, 2.5), 0.6));
}

TEST(OccupancyMap, FliesOverTheTreeAtTheLowestAltitude) {
  // Voxels are aligned to multiples of 0.25 m and the tree is 5 m tall, so
  // its top voxels span z in [4.75, 5.0]: the centre 5.125 is above 5 m.
  const OccupancyMap& map = paper_map();
  const Vector3d uav(6.125, 20.125, 5.25);  // z_min of the paper
  EXPECT_FALSE(map.collides(uav, 0.2));
  EXPECT_TRUE(map.collides(uav, 0.25));  // exactly the 0.25 m to the top
  EXPECT_TRUE(map.collides(Vector3d(6.125, 20.125, 4.99), 0.0));
  EXPECT_FALSE(map.collides(Vector3d(6.125, 20.125, 5.01), 0.0));
}

TEST(OccupancyMap, CrashesIntoTheCar) {
  const OccupancyMap& map = paper_map();
  EXPECT_TRUE(map.collides(Vector3d(17.0, 41.0, 0.7), 0.0));
  // Car voxels: x in [15, 19.5], y in [40, 41.75], z in [0, 1.5].
  EXPECT_FALSE(map.collides(Vector3d(17.0, 41.0, 1.75), 0.2));
  EXPECT_TRUE(map.collides(Vector3d(17.0, 41.0, 1.75), 0.25));
  EXPECT_FALSE(map.collides(Vector3d(17.0, 41.875, 0.5), 0.1));
  EXPECT_TRUE(map.collides(Vector3d(17.0, 41.875, 0.5), 0.125));
  EXPECT_TRUE(map.collides(Vector3d(14.75, 39.75, 0.75), std::sqrt(2.0) * 0.25 + 1e-9));
  EXPECT_FALSE(map.collides(Vector3d(14.75, 39.75, 0.75), std::sqrt(2.0) * 0.25 - 1e-9));
}

TEST(OccupancyMap, OpenAirIsFree) {
  const OccupancyMap& map = paper_map();
  EXPECT_FALSE(map.collides(Vector3d(12.0, 10.0, 8.0), 1.0));
  EXPECT_FALSE(map.collides(Vector3d(12.0, 30.0, 16.0), 2.0));
  EXPECT_FALSE(map.collides(Vector3d(1000.0, -1000.0, 50.0), 5.0));
  EXPECT_FALSE(map.collides(Vector3d(3.0, 3.0, 0.1), 0.0));  // the ground is not an obstacle
  EXPECT_FALSE(map.collides(Vector3d(6.0, 20.0, -0.1), 0.05));
  EXPECT_TRUE(map.collides(Vector3d(6.0, 20.0, -0.125), 0.125));
}

// ------------------------------------------------------------ path_blocked

/// The path from `a` to `b` passes the paper's obstacles with a clearance in
/// (clear, blocked]: free for a UAV of radius `clear`, blocked for one of
/// radius `blocked`.
void expect_clearance_between(const Vector3d& a, const Vector3d& b, double clear, double blocked) {
  const OccupancyMap& map = paper_map();
  EXPECT_FALSE(map.path_blocked(a, b, clear))
      << "from " << a.transpose() << " to " << b.transpose() << " r " << clear;
  EXPECT_TRUE(map.path_blocked(a, b, blocked))
      << "from " << a.transpose() << " to " << b.transpose() << " r " << blocked;
}

TEST(OccupancyMap, PathThroughTheTreeIsBlocked) {
  const OccupancyMap& map = paper_map();
  EXPECT_TRUE(map.path_blocked(Vector3d(0.0, 20.0, 2.5), Vector3d(12.0, 20.0, 2.5), 0.2));
  EXPECT_TRUE(map.path_blocked(Vector3d(12.0, 20.0, 2.5), Vector3d(0.0, 20.0, 2.5), 0.0));
  EXPECT_TRUE(map.path_blocked(Vector3d(2.0, 16.0, 1.0), Vector3d(10.0, 24.0, 4.0), 0.2));
  // Descending onto the canopy from 10 m.
  EXPECT_FALSE(map.path_blocked(Vector3d(6.0, 20.0, 10.0), Vector3d(6.0, 20.0, 5.25), 0.2));
  EXPECT_TRUE(map.path_blocked(Vector3d(6.0, 20.0, 10.0), Vector3d(6.0, 20.0, 5.1), 0.2));
}

TEST(OccupancyMap, PathBesideOrOverTheTreeIsClear) {
  const OccupancyMap& map = paper_map();
  // The canopy's voxels reach y = 22.0 and z = 5.0.
  EXPECT_FALSE(map.path_blocked(Vector3d(0.0, 23.0, 2.5), Vector3d(12.0, 23.0, 2.5), 0.2));
  EXPECT_FALSE(map.path_blocked(Vector3d(0.0, 20.1, 5.5), Vector3d(12.0, 20.1, 5.5), 0.2));
  EXPECT_FALSE(map.path_blocked(Vector3d(0.0, 0.0, 16.0), Vector3d(24.0, 62.0, 16.0), 1.0));
  expect_clearance_between(Vector3d(1.0, 10.0, 2.5), Vector3d(1.0, 30.0, 2.5), 2.0, 3.0);
}

TEST(OccupancyMap, PathGrazingTheTreeWithinTheRadiusIsBlocked) {
  // 0.125 m beside the row of voxels that reaches y = 22.0 (x in [5.25, 6.75]).
  expect_clearance_between(Vector3d(0.0, 22.125, 2.5), Vector3d(12.0, 22.125, 2.5), 0.1, 0.125);
  // The segment stops short: only its end comes near.
  expect_clearance_between(Vector3d(0.0, 20.125, 2.5), Vector3d(3.75, 20.125, 2.5), 0.2, 0.25);
}

TEST(OccupancyMap, ZeroLengthPathIsACollisionCheck) {
  const OccupancyMap& map = paper_map();
  for (const Vector3d& p :
       {Vector3d(6.125, 20.125, 5.25), Vector3d(17.0, 41.875, 0.5), Vector3d(12.0, 10.0, 8.0)}) {
    for (const double r : {0.0, 0.1, 0.125, 0.25, 1.0}) {
      EXPECT_EQ(map.path_blocked(p, p, r), map.collides(p, r)) << p.transpose() << " r " << r;
    }
  }
}

// ------------------------------------------------------------ vs the oracle

/// Random queries against the brute-force check over every occupied leaf:
/// half near an obstacle's surface, some on the 1/8 m lattice (where the
/// boundaries are met exactly), some axis-aligned moves like the planner's.
/// `lattice`: only for a resolution that is a power of two, where the oracle's
/// cube faces (centre +- half size) are exact too.
void expect_agrees_with_brute_force(const OccupancyMap& map, const std::vector<Vector3d>& focus,
                                    double spread, double max_radius, bool use_lattice, int queries,
                                    std::uint64_t seed) {
  ASSERT_NE(map.tree(), nullptr);
  const std::vector<Leaf> leaves = occupied_leaves(*map.tree());
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto pick = [&](int n) { return static_cast<int>(unit(rng) * n) % n; };
  const auto point = [&](bool lattice) {
    const Vector3d& c = focus[static_cast<std::size_t>(pick(static_cast<int>(focus.size())))];
    Vector3d p = c + spread * Vector3d(2 * unit(rng) - 1, 2 * unit(rng) - 1, 2 * unit(rng) - 1);
    if (lattice) p = (p * 8.0).array().round() / 8.0;
    return p;
  };
  int hits = 0;
  int path_hits = 0;
  for (int q = 0; q < queries; ++q) {
    const bool lattice = use_lattice && pick(4) == 0;
    const Vector3d a = point(lattice);
    const double r =
        lattice ? pick(static_cast<int>(max_radius * 16) + 1) / 16.0 : max_radius * unit(rng);
    Vector3d b;
    const int kind = pick(3);
    if (kind == 0) {
      b = point(lattice);
    } else if (kind == 1) {
      b = a;
      b[pick(3)] += (lattice ? pick(49) / 8.0 : 6.0 * unit(rng)) - 3.0;
    } else {
      b = a + Vector3d(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5) * 0.5;
    }
    const bool collides = map.collides(a, r);
    ASSERT_EQ(collides, brute_collides(leaves, a, r))
        << "collides at " << a.transpose() << " r " << r << " (query " << q << ")";
    const bool blocked = map.path_blocked(a, b, r);
    ASSERT_EQ(blocked, brute_blocked(leaves, a, b, r))
        << "path from " << a.transpose() << " to " << b.transpose() << " r " << r << " (query " << q
        << ")";
    hits += collides ? 1 : 0;
    path_hits += blocked ? 1 : 0;
  }
  // Both answers are well represented, or the agreement means little.
  EXPECT_GT(hits, queries / 10);
  EXPECT_LT(hits, queries - queries / 10);
  EXPECT_GT(path_hits, queries / 10);
  EXPECT_LT(path_hits, queries - queries / 10);
}

TEST(OccupancyMap, AgreesWithBruteForceOnTheScene) {
  expect_agrees_with_brute_force(
      paper_map(),
      {Vector3d(6.0, 20.0, 2.5), Vector3d(17.25, 40.9, 0.75), Vector3d(8.0, 22.0, 5.0)}, 3.0, 1.2,
      true, 4000, 20220305);
}

/// A tree as a mapping run leaves it: occupied and free leaves of several
/// sizes at a resolution that is not a power of two.
std::unique_ptr<octomap::OcTree> surveyed_tree() {
  auto tree = std::make_unique<octomap::OcTree>(0.1);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coordinate(-1.5, 1.5);
  for (int i = 0; i < 400; ++i) {
    const octomap::point3d p(static_cast<float>(coordinate(rng)),
                             static_cast<float>(coordinate(rng)),
                             static_cast<float>(coordinate(rng)));
    tree->updateNode(p, i % 3 != 0);
  }
  const float occupied = tree->getClampingThresMaxLog();
  const float free = tree->getClampingThresMinLog();
  // Keys 32752..32767 (x in [-1.6, 0)): a 16-voxel aligned block, and an
  // 8-voxel one at [0.8, 1.6), and a free 4-voxel one at [-3.2, -2.8).
  const auto fill = [&](int k0, int span, float value) {
    for (int x = k0; x < k0 + span; ++x) {
      for (int y = k0; y < k0 + span; ++y) {
        for (int z = k0; z < k0 + span; ++z) {
          tree->setNodeValue(octomap::OcTreeKey(static_cast<octomap::key_type>(x),
                                                static_cast<octomap::key_type>(y),
                                                static_cast<octomap::key_type>(z)),
                             value, true);
        }
      }
    }
  };
  fill(32752, 16, occupied);
  fill(32776, 8, occupied);
  fill(32736, 4, free);
  tree->updateInnerOccupancy();
  tree->prune();
  return tree;
}

TEST_F(OccupancyFiles, AgreesWithBruteForceOnALoadedSurvey) {
  const auto original = surveyed_tree();
  const fs::path full = dir_ / "survey.ot";
  const fs::path binary = dir_ / "survey.bt";
  ASSERT_TRUE(original->write(full.string()));
  testing::internal::CaptureStderr();  // OctoMap's writeBinary reports progress
  ASSERT_TRUE(original->writeBinaryConst(binary.string()));
  (void)testing::internal::GetCapturedStderr();

  std::size_t coarse = 0;
  for (auto it = original->begin_leafs(), end = original->end_leafs(); it != end; ++it) {
    if (original->isNodeOccupied(*it) && it.getDepth() <= 12) ++coarse;
  }
  ASSERT_GT(coarse, 0U) << "the 16-voxel block should be one leaf";

  const std::vector<Leaf> truth = occupied_leaves(*original);
  std::uint64_t voxels = 0;
  for (const Leaf& leaf : truth) {
    const auto span =
        static_cast<std::uint64_t>(std::llround((leaf.high.x() - leaf.low.x()) / 0.1));
    voxels += span * span * span;
  }
  for (const fs::path& path : {full, binary}) {
    SCOPED_TRACE(path.string());
    const OccupancyMap map = OccupancyMap::load(path);
    EXPECT_DOUBLE_EQ(map.resolution(), 0.1);
    EXPECT_EQ(map.occupied_voxels(), voxels);
    EXPECT_TRUE(map.collides(Vector3d(-0.8, -0.8, -0.8), 0.0));
    EXPECT_FALSE(map.collides(Vector3d(-3.0, -3.0, -3.0), 0.0)) << "a free leaf";
    expect_agrees_with_brute_force(map, {Vector3d::Zero(), Vector3d(-0.8, -0.8, -0.8)}, 3.0, 0.5,
                                   false, 2000, 99);
  }
}

// ------------------------------------------------------------------- files

TEST_F(OccupancyFiles, SaveThenLoadGivesTheSameMap) {
  const fs::path path = dir_ / "scene.bt";
  paper_map().save(path);
  const OccupancyMap loaded = OccupancyMap::load(path);
  EXPECT_EQ(loaded.occupied_voxels(), paper_map().occupied_voxels());
  EXPECT_DOUBLE_EQ(loaded.resolution(), kRes);
  EXPECT_EQ(loaded.tree()->size(), paper_map().tree()->size());

  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> x(0.0, 24.0);
  std::uniform_real_distribution<double> y(0.0, 62.0);
  std::uniform_real_distribution<double> z(-1.0, 7.0);
  std::uniform_real_distribution<double> r(0.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const Vector3d a(x(rng), y(rng), z(rng));
    const Vector3d b = a + Vector3d(r(rng) - 0.5, r(rng) - 0.5, r(rng) - 0.5) * 8.0;
    const double radius = r(rng);
    ASSERT_EQ(loaded.collides(a, radius), paper_map().collides(a, radius));
    ASSERT_EQ(loaded.path_blocked(a, b, radius), paper_map().path_blocked(a, b, radius));
  }
}

TEST_F(OccupancyFiles, FullFormatRoundTrip) {
  // Written by OctoMap itself, and by save() for a .ot name.
  const fs::path by_octomap = dir_ / "octomap.ot";
  ASSERT_TRUE(paper_map().tree()->write(by_octomap.string()));
  const fs::path by_save = dir_ / "saved.ot";
  paper_map().save(by_save);
  EXPECT_TRUE(read(by_save).starts_with("# Octomap OcTree file\n"));
  for (const fs::path& path : {by_octomap, by_save}) {
    const OccupancyMap loaded = OccupancyMap::load(path);
    EXPECT_EQ(loaded.occupied_voxels(), paper_map().occupied_voxels());
    EXPECT_TRUE(loaded.collides(Vector3d(6.0, 20.0, 2.5), 0.0));
    EXPECT_FALSE(loaded.collides(Vector3d(6.125, 20.125, 5.25), 0.2));
    EXPECT_TRUE(loaded.collides(Vector3d(6.125, 20.125, 5.25), 0.25));
  }
}

TEST_F(OccupancyFiles, OctomapReadsWhatSaveWrites) {
  Scene scene = paper_scene();
  scene.resolution = 0.123456789;  // OctoMap's own writer would keep 6 digits
  const OccupancyMap map = OccupancyMap::from_scene(scene);
  const fs::path path = dir_ / "scene.bt";
  map.save(path);
  octomap::OcTree tree(1.0);
  testing::internal::CaptureStderr();  // OctoMap's readBinary reports progress
  const bool read_ok = tree.readBinary(path.string());
  (void)testing::internal::GetCapturedStderr();
  ASSERT_TRUE(read_ok);
  EXPECT_EQ(tree.getResolution(), 0.123456789);
  EXPECT_EQ(tree.size(), map.tree()->size());
  EXPECT_EQ(occupied_leaves(tree).size(), occupied_leaves(*map.tree()).size());
  EXPECT_EQ(OccupancyMap::load(path).tree()->getResolution(), 0.123456789);
}

TEST_F(OccupancyFiles, DefaultMapSavesAnEmptyTree) {
  const fs::path path = dir_ / "none.bt";
  OccupancyMap().save(path);
  const OccupancyMap loaded = OccupancyMap::load(path);
  ASSERT_NE(loaded.tree(), nullptr);
  EXPECT_TRUE(loaded.empty());
  EXPECT_DOUBLE_EQ(loaded.resolution(), Scene{}.resolution);
}

TEST_F(OccupancyFiles, LoadsCoarseLeaves) {
  // One occupied leaf at depth 8: 256 voxels a side from the range's corner.
  const fs::path path = write("coarse.bt", chain_bt(8, 1.0));
  const OccupancyMap map = OccupancyMap::load(path);
  EXPECT_EQ(map.occupied_voxels(), 256U * 256U * 256U);
  const double corner = -32768.0;
  EXPECT_TRUE(map.collides(Vector3d(corner + 128, corner + 128, corner + 128), 0.0));
  EXPECT_TRUE(map.collides(Vector3d(corner + 256.5, corner + 10, corner + 10), 0.5));
  EXPECT_FALSE(map.collides(Vector3d(corner + 256.5, corner + 10, corner + 10), 0.4));
  EXPECT_TRUE(
      map.path_blocked(Vector3d(0, 0, 0), Vector3d(corner + 1, corner + 1, corner + 1), 0.0));
  // And one free leaf: nothing occupied.
  EXPECT_TRUE(OccupancyMap::load(write("free.bt", chain_bt(8, 1.0, true))).empty());
  // A 16-voxel leaf (depth 12) at res 0.5.
  const OccupancyMap small = OccupancyMap::load(write("small.bt", chain_bt(12, 0.5)));
  EXPECT_EQ(small.occupied_voxels(), 16U * 16U * 16U);
  EXPECT_TRUE(small.collides(Vector3d(-16384 + 7.9, -16384 + 0.1, -16384 + 4.0), 0.0));
  EXPECT_FALSE(small.collides(Vector3d(-16384 + 8.1, -16384 + 0.1, -16384 + 4.0), 0.0));
}

TEST_F(OccupancyFiles, LoadingPrintsNothing) {
  const fs::path path = dir_ / "scene.bt";
  const fs::path full = dir_ / "scene.ot";
  testing::internal::CaptureStderr();
  paper_map().save(path);
  paper_map().save(full);
  (void)OccupancyMap::load(path);
  (void)OccupancyMap::load(full);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

// ------------------------------------------------------------------ errors

TEST_F(OccupancyFiles, MissingFile) {
  EXPECT_TRUE(contains(load_error(dir_ / "absent.bt"), "no such file"));
}

TEST_F(OccupancyFiles, DirectoryIsNotAMap) {
  EXPECT_TRUE(contains(load_error(dir_), "is a directory"));
}

TEST_F(OccupancyFiles, TextFileIsNotAnOctomap) {
  EXPECT_TRUE(contains(load_error(write("notes.bt", "hello, world\n")), "not an OctoMap file"));
  EXPECT_TRUE(contains(load_error(write("empty.ot", "")), "not an OctoMap file"));
}

TEST_F(OccupancyFiles, TruncatedOrMalformedData) {
  const fs::path path = dir_ / "scene.bt";
  paper_map().save(path);
  const std::string bytes = read(path);
  EXPECT_TRUE(contains(load_error(write("cut.bt", bytes.substr(0, bytes.size() - 7))),
                       "truncated or malformed"));
  const fs::path full = dir_ / "scene.ot";
  paper_map().save(full);
  const std::string full_bytes = read(full);
  EXPECT_TRUE(contains(load_error(write("cut.ot", full_bytes.substr(0, full_bytes.size() - 3))),
                       "truncated or malformed"));
  // Inner nodes below the tree's 16 levels.
  EXPECT_TRUE(contains(load_error(write("deep.bt", chain_bt(17, 1.0))), "truncated or malformed"));
  // The header's node count disagrees with the data.
  std::string wrong = chain_bt(8, 1.0);
  wrong.replace(wrong.find("size 9"), 6, "size 8");
  EXPECT_TRUE(contains(load_error(write("count.bt", wrong)), "header says 8 nodes"));
}

TEST_F(OccupancyFiles, MalformedHeaders) {
  const std::string head = "# Octomap OcTree binary file\n";
  EXPECT_TRUE(
      contains(load_error(write("a.bt", head + "id OcTree\nsize 0\ndata\n")), "no 'res' line"));
  EXPECT_TRUE(contains(load_error(write("b.bt", head + "id OcTree\nsize 0\nres -1\ndata\n")),
                       "positive resolution"));
  EXPECT_TRUE(contains(load_error(write("c.bt", head + "id OcTree\nsize x\nres 1\ndata\n")),
                       "not a node count"));
  EXPECT_TRUE(contains(load_error(write("d.bt", head + "id OcTree\ncolour red\nsize 0\nres 1\n")),
                       "unexpected header line 'colour red'"));
  EXPECT_TRUE(contains(load_error(write("e.bt", head + "id OcTree\nsize 0\nres 1\n")),
                       "ends before its 'data' line"));
  EXPECT_TRUE(contains(
      load_error(write("f.ot", "# Octomap OcTree file\nid ColorOcTree\nsize 0\nres 0.1\ndata\n")),
      "'ColorOcTree', not an OcTree"));
}

TEST_F(OccupancyFiles, SaveIntoAMissingDirectory) {
  const fs::path path = dir_ / "no" / "such" / "dir" / "map.bt";
  const std::string message = error_of([&] { paper_map().save(path); });
  EXPECT_TRUE(contains(message, path.string())) << message;
  EXPECT_TRUE(contains(message, "cannot be opened for writing")) << message;
}

std::string scene_error(const std::function<void(Scene&)>& spoil) {
  Scene scene = paper_scene();
  spoil(scene);
  return error_of([&] { (void)OccupancyMap::from_scene(scene); });
}

TEST(OccupancyMap, RejectsBadCylinders) {
  EXPECT_EQ(scene_error([](Scene& s) { s.cylinders[0].radius = 0.0; }),
            "scene.cylinders[tree].radius: must be positive, got 0");
  EXPECT_EQ(scene_error([](Scene& s) { s.cylinders[0].height = -1.0; }),
            "scene.cylinders[tree].height: must be positive, got -1");
  EXPECT_EQ(scene_error(
                [](Scene& s) { s.cylinders[0].radius = std::numeric_limits<double>::infinity(); }),
            "scene.cylinders[tree].radius: must be finite, got inf");
  EXPECT_EQ(scene_error([](Scene& s) { s.cylinders[0].centre.y() = std::nan(""); }),
            "scene.cylinders[tree].centre: must be finite, got (6, nan)");
  EXPECT_EQ(
      scene_error([](Scene& s) { s.cylinders[0].base = -std::numeric_limits<double>::infinity(); }),
      "scene.cylinders[tree].base: must be finite, got -inf");
  EXPECT_TRUE(contains(scene_error([](Scene& s) {
                         s.cylinders.push_back(paper_tree());
                         s.cylinders[1].name.clear();
                         s.cylinders[1].height = 0.0;
                       }),
                       "scene.cylinders[1].height: must be positive, got 0"));
}

TEST(OccupancyMap, RejectsBadBoxes) {
  EXPECT_EQ(scene_error([](Scene& s) { s.boxes[0].max.y() = 39.0; }),
            "scene.boxes[car].max.y: must be at least min.y (40), got 39");
  EXPECT_EQ(scene_error([](Scene& s) { s.boxes[0].min.z() = std::nan(""); }),
            "scene.boxes[car].min: must be finite, got (15, 40, nan)");
  EXPECT_TRUE(contains(scene_error([](Scene& s) {
                         s.boxes[0].min.x() = 9000.0;
                         s.boxes[0].max.x() = 9001.0;
                       }),
                       "scene.boxes[car]: lies outside the map's range [-8192, 8192) m"));
  EXPECT_TRUE(contains(scene_error([](Scene& s) {
                         s.resolution = 0.01;
                         s.boxes[0].max = Vector3d(100.0, 100.0, 100.0);
                       }),
                       "scene.boxes[car]: the scene's shapes span more than 16777216 voxels"));
}

TEST(OccupancyMap, RejectsBadResolutions) {
  EXPECT_EQ(scene_error([](Scene& s) { s.resolution = 0.0; }),
            "scene.resolution: must be positive, got 0");
  EXPECT_EQ(scene_error([](Scene& s) { s.resolution = -0.25; }),
            "scene.resolution: must be positive, got -0.25");
  EXPECT_EQ(scene_error([](Scene& s) { s.resolution = std::nan(""); }),
            "scene.resolution: must be finite, got nan");
}

TEST(OccupancyMap, RejectsBadQueries) {
  const OccupancyMap& map = paper_map();
  EXPECT_EQ(error_of([&] { (void)map.collides(Vector3d::Zero(), -1.0); }),
            "OccupancyMap::collides: radius must be finite and non-negative, got -1");
  EXPECT_EQ(error_of([&] { (void)map.collides(Vector3d(0, std::nan(""), 0), 1.0); }),
            "OccupancyMap::collides: position is not finite: (0, nan, 0)");
  EXPECT_EQ(error_of([&] {
              (void)map.path_blocked(Vector3d::Zero(), Vector3d::Zero(),
                                     std::numeric_limits<double>::infinity());
            }),
            "OccupancyMap::path_blocked: radius must be finite and non-negative, got inf");
  EXPECT_EQ(error_of([&] {
              (void)map.path_blocked(Vector3d::Zero(), Vector3d(1, 1, std::nan("")), 1.0);
            }),
            "OccupancyMap::path_blocked: to is not finite: (1, 1, nan)");
  EXPECT_EQ(error_of([&] { (void)OccupancyMap().collides(Vector3d::Zero(), -1.0); }),
            "OccupancyMap::collides: radius must be finite and non-negative, got -1");
}

}  // namespace
