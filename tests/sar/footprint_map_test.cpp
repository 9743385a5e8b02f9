#include "abt/sar/footprint_map.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <functional>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "abt/sar/camera.hpp"
#include "sar/sar_test_support.hpp"

namespace {

using abt::sar::Camera;
using abt::sar::Footprint;
using abt::sar::FootprintMap;
using Eigen::Vector2d;
using Eigen::Vector3d;

// error_of, kDeg, and Boost.Geometry (bg, BoostPoint, BoostPolygon, boost_polygon).
using namespace abt::sar::test;

/// The paper's survey rectangle (Tab. survey_params_rgb, local ENU).
std::vector<Vector2d> survey_area() { return {{0.0, 0.0}, {24.1, 0.2}, {24.1, 62.6}, {0.0, 62.6}}; }

Vector2d cell_centre(const FootprintMap& map, std::size_t c, std::size_t r) {
  return map.origin() +
         map.cell_size() * Vector2d(static_cast<double>(c) + 0.5, static_cast<double>(r) + 0.5);
}

/// A slow, independent oracle: walks every cell and asks Boost.Geometry
/// whether its centre is in the region and in each footprint.
struct CellCount {
  std::size_t in_footprint = 0;  ///< area cells whose centres are in `footprint`
  std::size_t also_marked = 0;   ///< ... and in any of `marked`
};
CellCount count_cells(const FootprintMap& map, const Footprint& footprint,
                      const std::vector<Footprint>& marked) {
  const BoostPolygon region = boost_polygon(map.region());
  const BoostPolygon target = boost_polygon(footprint);
  std::vector<BoostPolygon> seen;
  for (const Footprint& f : marked) seen.push_back(boost_polygon(f));
  CellCount count;
  for (std::size_t r = 0; r < map.rows(); ++r) {
    for (std::size_t c = 0; c < map.columns(); ++c) {
      const Vector2d p = cell_centre(map, c, r);
      const BoostPoint q(p.x(), p.y());
      if (!bg::covered_by(q, region) || !bg::covered_by(q, target)) continue;
      ++count.in_footprint;
      for (const BoostPolygon& s : seen) {
        if (bg::covered_by(q, s)) {
          ++count.also_marked;
          break;
        }
      }
    }
  }
  return count;
}

Footprint rgb_at(double x, double y, double z, double yaw_rad = 0.0) {
  return abt::sar::project_footprint(Camera::rgb(), Vector3d(x, y, z), yaw_rad);
}

TEST(FootprintMap, GridCoversTheSurveyRectangle) {
  const FootprintMap map(survey_area(), 0.5);
  EXPECT_EQ(map.columns(), 49u);  // ceil(24.1 / 0.5)
  EXPECT_EQ(map.rows(), 126u);    // ceil(62.6 / 0.5)
  EXPECT_EQ(map.origin(), Vector2d(0.0, 0.0));
  // Column 48 (centre x 24.25) and row 125 (centre y 62.75) fall outside.
  EXPECT_EQ(map.area_cells(), 48u * 125u);
  EXPECT_FALSE(map.in_area(48, 10));
  EXPECT_FALSE(map.in_area(10, 125));
  EXPECT_TRUE(map.in_area(47, 0));  // the bottom edge rises only to y 0.2
  EXPECT_TRUE(map.in_area(0, 0));
}

TEST(FootprintMap, AreaMaskOfANonConvexRegionAgreesWithBoost) {
  const std::vector<Vector2d> region = {{0, 0}, {20, 0}, {20, 6}, {7, 6}, {7, 15}, {0, 15}};
  const FootprintMap map(region, 0.7);
  const BoostPolygon polygon = boost_polygon(region);
  std::size_t count = 0;
  for (std::size_t r = 0; r < map.rows(); ++r) {
    for (std::size_t c = 0; c < map.columns(); ++c) {
      const Vector2d p = cell_centre(map, c, r);
      const bool want = bg::covered_by(BoostPoint(p.x(), p.y()), polygon);
      ASSERT_EQ(map.in_area(c, r), want) << c << ", " << r;
      count += want ? 1 : 0;
    }
  }
  EXPECT_EQ(map.area_cells(), count);
}

TEST(FootprintMap, FreshMapHasNothingSeen) {
  const FootprintMap map(survey_area(), 0.5);
  EXPECT_EQ(map.coverage(), 0.0);
  EXPECT_EQ(map.seen_cells(), 0u);
  EXPECT_EQ(map.overlap(rgb_at(12.0, 30.0, 16.0)), 0.0);
  EXPECT_EQ(map.overlap(rgb_at(3.0, 2.0, 5.25, 30.0 * kDeg)), 0.0);
}

TEST(FootprintMap, MarkedFootprintHasOverlapOne) {
  FootprintMap map(survey_area(), 0.5);
  const Footprint f = rgb_at(12.0, 30.0, 16.0, 30.0 * kDeg);
  map.mark_seen(f);
  EXPECT_EQ(map.overlap(f), 1.0);
  EXPECT_EQ(map.seen_cells(), count_cells(map, f, {}).in_footprint);
  // Marking again changes nothing.
  map.mark_seen(f);
  EXPECT_EQ(map.seen_cells(), count_cells(map, f, {}).in_footprint);
}

TEST(FootprintMap, SeenAtTellsAPointsCell) {
  FootprintMap map(survey_area(), 0.5);
  // At heading 0 the RGB footprint at 16 m is 7.01 m wide (x) and 5.17 m long.
  map.mark_seen(rgb_at(12.0, 30.0, 16.0));
  EXPECT_TRUE(map.seen_at({12.0, 30.0}));
  EXPECT_TRUE(map.seen_at({14.5, 31.5}));
  EXPECT_FALSE(map.seen_at({12.0, 36.0}));
  EXPECT_FALSE(map.seen_at({-50.0, 30.0}));  // off the grid
  EXPECT_FALSE(map.seen_at({std::nan(""), 30.0}));
}

TEST(FootprintMap, HalfOverlappingFootprintsGiveAboutHalf) {
  FootprintMap map(survey_area(), 0.5);
  const Footprint first = rgb_at(10.0, 30.0, 16.0);
  const Footprint second = rgb_at(10.0 + 7.01 / 2.0, 30.0, 16.0);  // half a width along x
  map.mark_seen(first);
  const CellCount want = count_cells(map, second, {first});
  const double expected =
      static_cast<double>(want.also_marked) / static_cast<double>(want.in_footprint);
  EXPECT_DOUBLE_EQ(map.overlap(second), expected);
  EXPECT_NEAR(map.overlap(second), 0.5, 0.08);

  // The same along y, turned by 90 deg.
  map.clear();
  const Footprint up = rgb_at(12.0, 20.0, 16.0, 90.0 * kDeg);
  const Footprint on = rgb_at(12.0, 20.0 + 7.01 / 2.0, 16.0, 90.0 * kDeg);
  map.mark_seen(up);
  const CellCount want_y = count_cells(map, on, {up});
  EXPECT_DOUBLE_EQ(map.overlap(on), static_cast<double>(want_y.also_marked) /
                                        static_cast<double>(want_y.in_footprint));
  EXPECT_NEAR(map.overlap(on), 0.5, 0.08);
}

TEST(FootprintMap, OverlapMatchesCellCountingForRandomFootprints) {
  // Rotated, tilted and partly outside footprints, against the oracle.
  const std::vector<Vector2d> region = {{0, 0}, {20, 0}, {20, 6}, {7, 6}, {7, 15}, {0, 15}};
  FootprintMap map(region, 0.4);
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto random_footprint = [&] {
    Camera cam = Camera::rgb();
    cam.pitch_deg = -20.0 + 40.0 * unit(rng);
    cam.roll_deg = -20.0 + 40.0 * unit(rng);
    return abt::sar::project_footprint(
        cam, Vector3d(-3.0 + 26.0 * unit(rng), -3.0 + 21.0 * unit(rng), 3.0 + 13.0 * unit(rng)),
        2.0 * std::numbers::pi * unit(rng));
  };
  std::vector<Footprint> marked;
  for (int round = 0; round < 6; ++round) {
    for (int i = 0; i < 20; ++i) {
      const Footprint f = random_footprint();
      const CellCount want = count_cells(map, f, marked);
      if (want.in_footprint == 0) continue;  // the fallback has its own tests
      ASSERT_DOUBLE_EQ(map.overlap(f), static_cast<double>(want.also_marked) /
                                           static_cast<double>(want.in_footprint))
          << "round " << round << " footprint " << i;
    }
    const Footprint m = random_footprint();
    map.mark_seen(m);
    marked.push_back(m);
  }
  EXPECT_GT(map.coverage(), 0.0);
}

TEST(FootprintMap, ConvexQuadsOfAnyShapeAndOrientationMatchCellCounting) {
  // Not only rectangles: a kite, a trapezoid with a horizontal base, a
  // general quad, one with three edges on a side; each also reversed.
  FootprintMap map(survey_area(), 0.5);
  map.mark_seen(rgb_at(10.0, 20.0, 16.0, 20.0 * kDeg));
  const std::vector<Footprint> marked = {rgb_at(10.0, 20.0, 16.0, 20.0 * kDeg)};
  const std::vector<std::array<Vector2d, 4>> quads = {
      {{{10.0, 14.0}, {14.0, 20.0}, {10.0, 27.0}, {6.0, 20.0}}},
      {{{4.1, 15.3}, {16.2, 15.3}, {13.0, 22.2}, {7.7, 22.2}}},
      {{{8.0, 15.0}, {15.0, 16.0}, {14.0, 25.0}, {7.5, 19.0}}},
      {{{10.0, 14.0}, {14.0, 26.0}, {9.0, 24.0}, {7.0, 18.0}}},  // three edges fall
  };
  for (std::size_t k = 0; k < quads.size(); ++k) {
    Footprint f;
    f.corners = quads[k];
    Footprint reversed;
    for (std::size_t i = 0; i < 4; ++i) reversed.corners[i] = f.corners[3 - i];
    const CellCount want = count_cells(map, f, marked);
    ASSERT_GT(want.in_footprint, 0u);
    ASSERT_GT(want.also_marked, 0u);
    ASSERT_LT(want.also_marked, want.in_footprint);
    const double expected =
        static_cast<double>(want.also_marked) / static_cast<double>(want.in_footprint);
    EXPECT_DOUBLE_EQ(map.overlap(f), expected) << "quad " << k;
    EXPECT_DOUBLE_EQ(map.overlap(reversed), expected) << "quad " << k << " reversed";
  }
}

TEST(FootprintMap, CentresOnTheFootprintsEdgeCountAsInside) {
  FootprintMap map(survey_area(), 0.5);
  // A 2 m square with cell centres on its corners and edges: 5 x 5 centres.
  Footprint square;
  square.corners = {Vector2d(10.25, 20.25), Vector2d(12.25, 20.25), Vector2d(12.25, 22.25),
                    Vector2d(10.25, 22.25)};
  map.mark_seen(square);
  EXPECT_EQ(map.seen_cells(), 25u);
  // A diamond through centres, |dx| + |dy| <= 1 m: 1 + 3 + 5 + 3 + 1 centres.
  map.clear();
  Footprint diamond;
  diamond.corners = {Vector2d(5.25, 9.25), Vector2d(6.25, 10.25), Vector2d(5.25, 11.25),
                     Vector2d(4.25, 10.25)};
  map.mark_seen(diamond);
  EXPECT_EQ(map.seen_cells(), 13u);
  EXPECT_TRUE(map.seen(10, 18));   // the bottom corner, (5.25, 9.25)
  EXPECT_TRUE(map.seen(11, 19));   // on the lower-right edge
  EXPECT_FALSE(map.seen(12, 19));  // just outside it
}

TEST(FootprintMap, CoverageOfOneFootprintIsItsAreaOverTheRegions) {
  FootprintMap map(survey_area(), 0.5);
  const double s = map.cell_size();
  const auto e = abt::sar::footprint_extent(Camera::rgb(), 16.0);
  map.mark_seen(rgb_at(12.0, 30.0, 16.0));
  const double footprint_area = e.width() * e.length();       // 36.2 m^2
  const double region_area = 24.1 * 62.6 - 0.5 * 24.1 * 0.2;  // 1506.25 m^2
  // Counting cell centres misses at most a strip of half a cell around each
  // shape: |count s^2 - area| <= (perimeter / 2) s + s^2.
  const double seen_area = static_cast<double>(map.seen_cells()) * s * s;
  const double area_area = static_cast<double>(map.area_cells()) * s * s;
  EXPECT_NEAR(seen_area, footprint_area, (e.width() + e.length()) * s + s * s);
  EXPECT_NEAR(area_area, region_area, (24.1 + 62.6) * s + s * s);
  const double relative_slack = ((e.width() + e.length()) * s + s * s) / footprint_area +
                                ((24.1 + 62.6) * s + s * s) / region_area;
  EXPECT_NEAR(map.coverage(), footprint_area / region_area,
              footprint_area / region_area * 1.1 * relative_slack);
  EXPECT_NEAR(map.coverage(), footprint_area / region_area, 0.005);
}

TEST(FootprintMap, LawnmowerAtSixteenMetresCoversTheSurvey) {
  // The paper's mission mode: 16 m, 30 % overlap, so legs 0.7 * 7.01 = 4.9 m
  // apart along x and frames every 0.7 * 5.17 = 3.6 m along y. The first leg
  // sits half a footprint width in from the west edge, five legs in all.
  FootprintMap map(survey_area(), 0.5);
  const auto e = abt::sar::footprint_extent(Camera::rgb(), 16.0);
  int frames = 0;
  for (int leg = 0; leg < 5; ++leg) {
    const double x = e.right + 4.9 * leg;
    // Frames up the leg until one reaches the north edge.
    for (double y = e.front;; y += 3.6) {
      map.mark_seen(rgb_at(x, y, 16.0));
      ++frames;
      if (y + e.front >= 62.6) break;
    }
  }
  EXPECT_EQ(frames, 5 * 17);
  // Every centre is reached: the legs overlap by 2.1 m and the frames by
  // 1.6 m, both more than the cell, and the outer footprints reach past the
  // area's outermost cell centres.
  EXPECT_EQ(map.coverage(), 1.0);
  EXPECT_EQ(map.seen_cells(), map.area_cells());
}

TEST(FootprintMap, TinyFootprintFallsBackToTheCellUnderItsCentre) {
  FootprintMap map(survey_area(), 0.5);
  const Footprint tiny = rgb_at(10.1, 20.1, 0.2);  // 0.09 x 0.06 m, no centre inside
  EXPECT_EQ(count_cells(map, tiny, {}).in_footprint, 0u);
  EXPECT_EQ(map.overlap(tiny), 0.0);
  map.mark_seen(tiny);
  EXPECT_EQ(map.seen_cells(), 1u);
  EXPECT_TRUE(map.seen(20, 40));
  EXPECT_EQ(map.overlap(tiny), 1.0);
  // A big footprint around it sees that one cell among its others.
  const Footprint big = rgb_at(10.25, 20.25, 10.0);
  const CellCount want = count_cells(map, big, {tiny});
  EXPECT_EQ(want.also_marked, 0u);  // the oracle does not know the fallback ...
  EXPECT_DOUBLE_EQ(map.overlap(big),
                   1.0 / static_cast<double>(want.in_footprint));  // ... the map does
  // A point footprint (altitude 0) behaves the same.
  map.clear();
  const Footprint point = rgb_at(3.3, 4.4, 0.0);
  EXPECT_EQ(map.overlap(point), 0.0);
  map.mark_seen(point);
  EXPECT_TRUE(map.seen(6, 8));
  EXPECT_EQ(map.seen_cells(), 1u);
}

TEST(FootprintMap, FootprintOffTheAreaHasNothingNewToSee) {
  FootprintMap map(survey_area(), 0.5);
  // Outside the grid altogether, and inside the grid but over non-area cells.
  const Footprint far = rgb_at(100.0, -50.0, 16.0);
  const Footprint tiny_outside_area = rgb_at(24.3, 30.0, 0.2);  // column 48 is not area
  EXPECT_EQ(map.overlap(far), 1.0);
  EXPECT_EQ(map.overlap(tiny_outside_area), 1.0);
  EXPECT_EQ(map.overlap(rgb_at(1e12, 1e12, 16.0)), 1.0);
  map.mark_seen(far);
  map.mark_seen(tiny_outside_area);
  EXPECT_EQ(map.seen_cells(), 0u);
  // Half over the edge: only the area part counts.
  const Footprint edge = rgb_at(0.0, 30.0, 16.0);
  map.mark_seen(edge);
  EXPECT_EQ(map.overlap(edge), 1.0);
  EXPECT_EQ(map.seen_cells(), count_cells(map, edge, {}).in_footprint);
}

TEST(FootprintMap, ClearForgetsEverything) {
  FootprintMap map(survey_area(), 0.5);
  const Footprint f = rgb_at(12.0, 30.0, 16.0, 30.0 * kDeg);
  map.mark_seen(f);
  ASSERT_GT(map.coverage(), 0.0);
  map.clear();
  EXPECT_EQ(map.coverage(), 0.0);
  EXPECT_EQ(map.seen_cells(), 0u);
  EXPECT_EQ(map.overlap(f), 0.0);
}

void expect_invalid(const std::function<void()>& make, const std::string& fragment) {
  const std::string message = error_of(make);
  EXPECT_NE(message.find(fragment), std::string::npos)
      << "wanted an error mentioning '" << fragment << "', got: " << message;
}

TEST(FootprintMap, BadConstructionArgumentsThrow) {
  expect_invalid([] { FootprintMap({{0, 0}, {1, 0}}, 0.5); }, "at least 3 corners, got 2");
  expect_invalid([] { FootprintMap({}, 0.5); }, "got 0");
  expect_invalid([] { FootprintMap({{0, 0}, {1, std::nan("")}, {0, 1}}, 0.5); }, "region corner 1");
  expect_invalid([] { FootprintMap({{0, 0}, {INFINITY, 0}, {0, 1}}, 0.5); }, "region corner 1");
  expect_invalid([] { FootprintMap(survey_area(), 0.0); },
                 "cell_size must be positive and finite, got 0");
  expect_invalid([] { FootprintMap(survey_area(), -0.5); }, "got -0.5");
  expect_invalid([] { FootprintMap(survey_area(), std::nan("")); }, "cell_size");
  expect_invalid([] { FootprintMap(survey_area(), INFINITY); }, "cell_size");
  expect_invalid([] { FootprintMap(survey_area(), 1e-4); }, "more than 2^26");
  expect_invalid([] { FootprintMap({{0, 0}, {1e300, 0}, {0, 1e300}}, 1.0); }, "more than 2^26");
  // A sliver 1 cm high has no centre of a 1 m cell inside.
  expect_invalid([] { FootprintMap({{0, 0}, {10, 0}, {10, 0.01}}, 1.0); }, "no cell centre");
}

TEST(FootprintMap, BadQueriesThrow) {
  FootprintMap map(survey_area(), 0.5);
  expect_invalid([&] { (void)map.in_area(49, 0); }, "cell (49, 0) is outside the grid of 49 x 126");
  expect_invalid([&] { (void)map.seen(0, 126); }, "FootprintMap::seen");
  Footprint bad = rgb_at(12.0, 30.0, 16.0);
  bad.corners[2].x() = std::nan("");
  expect_invalid([&] { (void)map.overlap(bad); }, "footprint corner 2 is not finite");
  expect_invalid([&] { map.mark_seen(bad); }, "FootprintMap::mark_seen");
  EXPECT_EQ(map.seen_cells(), 0u);
}

}  // namespace
