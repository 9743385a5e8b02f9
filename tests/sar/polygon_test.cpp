// The survey polygon's check (abt/sar/polygon.hpp): what it refuses and how
// it says so, at any unit; Boost.Geometry's is_valid as the oracle on random
// polygons; and the model refusing such an area.
#include "abt/sar/polygon.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

// As in sar_test_support.hpp: Boost 1.74's geometry includes a header it
// deprecated itself.
#ifndef BOOST_ALLOW_DEPRECATED_HEADERS
#define BOOST_ALLOW_DEPRECATED_HEADERS
#endif
#include <boost/geometry/algorithms/is_valid.hpp>

#include "abt/errors.hpp"
#include "abt/sar/flight/scenario.hpp"
#include "abt/sar/victim_search.hpp"
#include "sar/sar_test_support.hpp"

namespace {

using abt::sar::PolygonFault;
using abt::sar::simple_polygon_fault;
using Corners = std::vector<Eigen::Vector2d>;

/// The fault's message, or "" for a simple polygon.
std::string fault_of(const Corners& corners) {
  const std::optional<PolygonFault> fault = simple_polygon_fault(corners);
  return fault ? fault->what : "";
}

/// The corner the fault points at.
std::size_t corner_of(const Corners& corners) {
  const std::optional<PolygonFault> fault = simple_polygon_fault(corners);
  EXPECT_TRUE(fault.has_value());
  return fault ? fault->corner : PolygonFault::kNoCorner;
}

Corners scaled(Corners corners, double factor) {
  for (Eigen::Vector2d& c : corners) c *= factor;
  return corners;
}

TEST(Polygon, AcceptsSimplePolygonsEitherWayRound) {
  const Corners square{{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  const Corners l_shape{{0, 0}, {6, 0}, {6, 2}, {2, 2}, {2, 6}, {0, 6}};
  // A comb: long thin teeth, corners near (but not on) other edges.
  const Corners comb{{0, 0}, {5, 0}, {5, 4},     {4, 4},     {4, 0.001}, {3, 0.001},
                     {3, 4}, {2, 4}, {2, 0.001}, {1, 0.001}, {1, 4},     {0, 4}};
  for (const Corners& corners : {square, l_shape, comb, Corners{{0, 0}, {1, 0}, {0, 1}}}) {
    EXPECT_EQ(fault_of(corners), "");
    EXPECT_EQ(fault_of(Corners(corners.rbegin(), corners.rend())), "");
    for (double factor : {1e-6, 1e6}) EXPECT_EQ(fault_of(scaled(corners, factor)), "");
  }
  EXPECT_EQ(fault_of(abt::sar::default_scenario().area), "");
}

TEST(Polygon, RefusesTooFewOrNonFiniteCorners) {
  EXPECT_EQ(fault_of({{0, 0}, {1, 1}}), "a polygon needs at least 3 corners, got 2");
  const Corners nan{{0, 0}, {1, 0}, {0, std::nan("")}};
  EXPECT_EQ(fault_of(nan), "corner 2 is not finite");
  EXPECT_EQ(corner_of(nan), 2U);
}

TEST(Polygon, RefusesRepeatedCornersAnywhere) {
  EXPECT_EQ(fault_of({{0, 0}, {10, 0}, {10, 0}, {0, 10}}),
            "corners 1 and 2 are the same point (10, 0)");
  // Two triangles meeting at one corner, (5, 5), listed twice.
  const Corners bow{{0, 0}, {10, 0}, {5, 5}, {10, 10}, {0, 10}, {5, 5}};
  EXPECT_EQ(fault_of(bow), "corners 2 and 5 are the same point (5, 5)");
  EXPECT_EQ(corner_of(bow), 5U);
  const Corners closed{{0, 0}, {10, 0}, {10, 10}, {0, 10}, {0, 0}};
  EXPECT_EQ(fault_of(closed),
            "corners 0 and 4 are the same point (0, 0) (the polygon closes by itself: leave out "
            "the repeat of the first corner)");
  EXPECT_EQ(corner_of(closed), 4U);
  // Closer than 1e-9 of the size counts as the same; 1e-6 of it does not.
  EXPECT_NE(fault_of({{0, 0}, {10, 0}, {10, 1e-9}, {0, 10}}), "");
  EXPECT_EQ(fault_of({{0, 0}, {10, 0}, {10, 1e-5}, {0, 10}}), "");
}

TEST(Polygon, RefusesCollinearCorners) {
  for (const Corners& line : {Corners{{0, 0}, {1, 0}, {3, 0}}, Corners{{0, 0}, {2, 2}, {1, 1}},
                              Corners{{1, 1}, {4, 4}, {2, 2}, {3, 3}}}) {
    EXPECT_EQ(fault_of(line), "the corners are collinear (zero area)");
    EXPECT_EQ(fault_of(scaled(line, 1e5)), "the corners are collinear (zero area)");
    EXPECT_EQ(corner_of(line), PolygonFault::kNoCorner);
  }
}

TEST(Polygon, RefusesCrossingEdgesNamingThePoint) {
  const Corners bowtie{{0, 0}, {2, 0}, {0, 2}, {2, 2}};
  EXPECT_EQ(fault_of(bowtie), "edges 1-2 and 3-0 cross at (1, 1)");
  EXPECT_EQ(corner_of(bowtie), 3U);
  // A star drawn in one stroke: its first crossing, on the first edge.
  const Corners star{{0, 10}, {6, -8}, {-9.5, 3}, {9.5, 3}, {-6, -8}};
  EXPECT_EQ(fault_of(star), "edges 0-1 and 2-3 cross at (2.333, 3)");
  // The points are in the corners' unit, as precise as the polygon is large.
  EXPECT_EQ(fault_of(scaled(bowtie, 1000)), "edges 1-2 and 3-0 cross at (1000, 1000)");
  EXPECT_EQ(fault_of(scaled(bowtie, 0.001)), "edges 1-2 and 3-0 cross at (0.001, 0.001)");
}

TEST(Polygon, RefusesACornerOnAnotherEdge) {
  // The boundary touches itself at (5, 0).
  const Corners touch{{0, 0}, {10, 0}, {10, 10}, {5, 0}, {0, 10}};
  EXPECT_EQ(fault_of(touch), "corner 3 (5, 0) lies on edge 0-1");
  EXPECT_EQ(corner_of(touch), 3U);
  // A spike that doubles back over its own edge.
  const Corners spike{{0, 0}, {4, 0}, {4, 4}, {2, 4}, {2, 6}, {2, 5}};
  EXPECT_EQ(fault_of(spike), "corner 5 (2, 5) lies on edge 3-4");
  // The same at corner 0, across the closing edge: corner 1 back over edge 6-0.
  const Corners back{{2, 6}, {2, 5}, {0, 4}, {0, 0}, {4, 0}, {4, 4}, {2, 4}};
  EXPECT_EQ(fault_of(back), "corner 1 (2, 5) lies on edge 6-0");
  // A straight corner is no fold: corner 0 between collinear edges.
  EXPECT_EQ(fault_of({{0, 0}, {0, -2}, {4, 0}, {4, 4}, {0, 4}}), "");
}

TEST(Polygon, AgreesWithBoostGeometryOnRandomPolygons) {
  // Random corners in general position: the only possible fault is a
  // crossing, which is what Boost.Geometry's is_valid reports as a self
  // intersection; about half of these polygons have one.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coordinate(-50.0, 50.0);
  std::uniform_int_distribution<int> count(3, 8);
  int refused = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    Corners corners(static_cast<std::size_t>(count(rng)));
    for (Eigen::Vector2d& c : corners) c = {coordinate(rng), coordinate(rng)};
    const bool valid = boost::geometry::is_valid(abt::sar::test::boost_polygon(corners));
    const std::string fault = fault_of(corners);
    EXPECT_EQ(valid, fault.empty()) << trial << ": " << fault;
    if (!fault.empty()) {
      ++refused;
      EXPECT_NE(fault.find(" cross at "), std::string::npos) << fault;
    }
  }
  EXPECT_GT(refused, 500);
  EXPECT_LT(refused, 1900);
}

TEST(Polygon, RequireNamesWhere) {
  const Corners bowtie{{0, 0}, {2, 0}, {0, 2}, {2, 2}};
  EXPECT_EQ(abt::sar::test::error_of([&] { abt::sar::require_simple_polygon(bowtie, "survey"); }),
            "survey: edges 1-2 and 3-0 cross at (1, 1)");
  EXPECT_NO_THROW(abt::sar::require_simple_polygon(Corners{{0, 0}, {1, 0}, {0, 1}}));
}

TEST(Polygon, TheModelRefusesAnAreaThatIsNotASimplePolygon) {
  abt::sar::SearchProblem problem = abt::sar::make_problem(abt::sar::default_scenario());
  problem.area = {{0, 0}, {30, 0}, {0, 60}, {30, 60}};
  problem.start = {1, 1, 16};
  EXPECT_EQ(abt::sar::test::error_of([&] { (void)abt::sar::VictimSearchModel(problem); }),
            "area: edges 1-2 and 3-0 cross at (15, 30)");
  problem.area = {{0, 0}, {30, 0}, {30, 60}, {0, 60}, {0, 0}};
  EXPECT_NE(abt::sar::test::error_of([&] {
              (void)abt::sar::VictimSearchModel(problem);
            }).find("area: corners 0 and 4 are the same point (0, 0)"),
            std::string::npos);
}

}  // namespace
