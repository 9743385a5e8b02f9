#include "abt/sar/flight/lawnmower.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "abt/sar/camera.hpp"
#include "abt/sar/geodesy.hpp"
#include "abt/sar/flight/qgc_plan.hpp"
#include "abt/sar/flight/scenario.hpp"
#include "sar/sar_test_support.hpp"

#ifndef ABT_SAR_TEST_DATA
#error "ABT_SAR_TEST_DATA must name the tests/sar/data directory"
#endif

namespace {

namespace fs = std::filesystem;
using abt::sar::Camera;
using abt::sar::lawnmower;
using abt::sar::LawnmowerSettings;
using abt::sar::path_length;
using Eigen::Vector2d;
using Eigen::Vector3d;

// error_of, kDeg, and Boost.Geometry (bg, BoostPoint, BoostPolygon, boost_polygon).
using namespace abt::sar::test;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// The paper's survey (Tab. survey_params_rgb): the area in the local frame
/// from the bottom-left corner, 16 m, 30 % overlap, the RGB camera.
const abt::sar::Scenario& paper() {
  static const abt::sar::Scenario scenario = abt::sar::default_scenario();
  return scenario;
}

std::vector<Vector3d> paper_lawnmower(const LawnmowerSettings& settings = {}) {
  return lawnmower(paper().area, Camera::rgb(), settings, paper().start.head<2>());
}

/// The paper's spacing: the RGB footprint's width (its x extent, across
/// north-running legs at yaw 0) at 16 m, less 30 %.
double paper_spacing() { return abt::sar::footprint_extent(Camera::rgb(), 16.0).width() * 0.7; }

/// `corners` turned by `angle` about the origin, then moved by `offset`.
std::vector<Vector2d> placed(const std::vector<Vector2d>& corners, double angle,
                             const Vector2d& offset) {
  const Eigen::Rotation2Dd rotation(angle);
  std::vector<Vector2d> result;
  for (const Vector2d& c : corners) result.push_back(rotation * c + offset);
  return result;
}

double distance_to_segment(const Vector2d& p, const Vector2d& a, const Vector2d& b) {
  const Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

/// Points of the polygon on a grid of `step` (Boost.Geometry decides inside).
std::vector<Vector2d> samples_of(const std::vector<Vector2d>& polygon, double step) {
  const BoostPolygon shape = boost_polygon(polygon);
  Vector2d low = polygon.front();
  Vector2d high = polygon.front();
  for (const Vector2d& c : polygon) {
    low = low.cwiseMin(c);
    high = high.cwiseMax(c);
  }
  std::vector<Vector2d> inside;
  for (double x = low.x(); x <= high.x(); x += step) {
    for (double y = low.y(); y <= high.y(); y += step) {
      if (bg::covered_by(BoostPoint(x, y), shape)) inside.emplace_back(x, y);
    }
  }
  return inside;
}

/// What every lawnmower must be: legs of two waypoints at the altitude,
/// inside the polygon (or within 1 um of it: they are on its boundary), parallel to `along`, spaced
/// `spacing` apart, alternating in direction, the outer two equally far
/// inside the polygon's extent and at most half a spacing.
void expect_well_formed(const std::vector<Vector2d>& polygon,
                        const std::vector<Vector3d>& waypoints, const Vector2d& along,
                        double spacing, double altitude) {
  ASSERT_FALSE(waypoints.empty());
  ASSERT_EQ(waypoints.size() % 2, 0U);
  const BoostPolygon shape = boost_polygon(polygon);
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    EXPECT_EQ(waypoints[i].z(), altitude) << "waypoint " << i;
    const Vector2d p = waypoints[i].head<2>();
    double to_boundary = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < polygon.size(); ++k) {
      to_boundary = std::min(to_boundary,
                             distance_to_segment(p, polygon[k], polygon[(k + 1) % polygon.size()]));
    }
    EXPECT_TRUE(bg::covered_by(BoostPoint(p.x(), p.y()), shape) || to_boundary <= 1e-6)
        << "waypoint " << i << " is " << to_boundary << " m outside";
  }
  const Vector2d across(-along.y(), along.x());
  for (std::size_t leg = 0; 2 * leg < waypoints.size(); ++leg) {
    const Vector2d direction = (waypoints[2 * leg + 1] - waypoints[2 * leg]).head<2>().normalized();
    EXPECT_NEAR(std::abs(direction.dot(along)), 1.0, 1e-9) << "leg " << leg;
    if (leg == 0) continue;
    const Vector2d previous =
        (waypoints[2 * leg - 1] - waypoints[2 * leg - 2]).head<2>().normalized();
    EXPECT_LT(direction.dot(previous), 0.0) << "legs " << leg - 1 << " and " << leg;
    const double step = across.dot((waypoints[2 * leg] - waypoints[2 * leg - 2]).head<2>());
    EXPECT_NEAR(std::abs(step), spacing, 1e-9) << "legs " << leg - 1 << " and " << leg;
  }
  double low = std::numeric_limits<double>::infinity();
  double high = -low;
  for (const Vector2d& c : polygon) {
    low = std::min(low, across.dot(c));
    high = std::max(high, across.dot(c));
  }
  const double first = across.dot(waypoints.front().head<2>());
  const double last = across.dot(waypoints.back().head<2>());
  const double margin = std::min(first, last) - low;
  EXPECT_NEAR(high - std::max(first, last), margin, 1e-9);
  EXPECT_GT(margin, 0.0);
  EXPECT_LE(margin, spacing / 2.0 + 1e-9);
}

/// The coverage check. Every point p of the polygon (sampled every 0.25 m)
/// must be
/// - within s/2 of some leg's line, measured across the legs: the strips
///   the legs sweep, one spacing wide, leave no gap and reach the edges;
/// - within s / (2 sin(beta)) of some leg itself, with beta the smallest
///   angle between the legs and a polygon edge that is not parallel to them.
/// The second is what the rule guarantees for a convex polygon: from p
/// across to its nearest leg line is at most s/2; if that line's point is in
/// the polygon, the leg (the line's whole chord) holds it; if not, p is in a
/// corner's tip beyond the leg's end, and the boundary from there to the leg's
/// end rises s/2 at most at a slope of at least tan(beta) to the legs. For
/// a polygon whose edges all run along or across the legs that is s/2: then
/// every point is within half a spacing of a leg.
void expect_covered(const std::vector<Vector2d>& polygon, const std::vector<Vector3d>& waypoints,
                    double spacing) {
  const Vector2d along = (waypoints[1] - waypoints[0]).head<2>().normalized();
  const Vector2d across(-along.y(), along.x());
  double smallest_sine = 1.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Vector2d edge = (polygon[(i + 1) % polygon.size()] - polygon[i]).normalized();
    const double sine = std::abs(along.x() * edge.y() - along.y() * edge.x());
    if (sine > 1e-9) smallest_sine = std::min(smallest_sine, sine);
  }
  const double reach = spacing / (2.0 * smallest_sine);
  const std::vector<Vector2d> samples = samples_of(polygon, 0.25);
  ASSERT_GT(samples.size(), 1000U);
  std::size_t uncovered = 0;
  for (const Vector2d& p : samples) {
    double across_gap = std::numeric_limits<double>::infinity();
    double gap = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i + 1 < waypoints.size(); i += 2) {
      const Vector2d a = waypoints[i].head<2>();
      const Vector2d b = waypoints[i + 1].head<2>();
      across_gap = std::min(across_gap, std::abs(across.dot(p - a)));
      gap = std::min(gap, distance_to_segment(p, a, b));
    }
    if (across_gap > spacing / 2.0 + 1e-9 || gap > reach + 1e-9) {
      if (++uncovered <= 5) {
        ADD_FAILURE() << "(" << p.x() << ", " << p.y() << ") is " << across_gap
                      << " m across from the nearest leg line and " << gap
                      << " m from the nearest leg; the spacing is " << spacing;
      }
    }
  }
  EXPECT_EQ(uncovered, 0U) << "of " << samples.size() << " samples";
}

// ---- the paper's field trial ----

TEST(Lawnmower, PaperSurveyHasFiveNorthRunningLegsSpacedAsTheFootprint) {
  const std::vector<Vector3d> waypoints = paper_lawnmower();
  ASSERT_EQ(waypoints.size(), 10U);  // 5 legs
  EXPECT_NEAR(paper_spacing(), 7.01 * 0.7, 0.01);
  expect_well_formed(paper().area, waypoints, Vector2d::UnitY(), paper_spacing(), 16.0);
  // Centred across the 24.15 m: the outer legs 2.26 m inside the east and
  // west edges, which the footprint (3.51 m to either side) overreaches.
  const double margin = (paper().area[1].x() - 4.0 * paper_spacing()) / 2.0;
  EXPECT_NEAR(margin, 2.26, 0.01);
  EXPECT_NEAR(waypoints.front().x(), margin, 1e-3);
  // From the corner nearest the start (the bottom-left, where the planner
  // starts), up the first leg.
  EXPECT_NEAR(waypoints.front().y(), 0.02, 0.01);
  EXPECT_NEAR(waypoints[1].y(), paper().area[3].y(), 1e-3);
  expect_covered(paper().area, waypoints, paper_spacing());
}

TEST(Lawnmower, PaperSurveyPathIsAboutTheReference333Metres) {
  // 5 legs of 62.2-62.3 m and 4 turns of 4.91 m: 330.9 m.
  const double length = path_length(paper_lawnmower());
  EXPECT_NEAR(length, 333.0, 3.0);
  EXPECT_NEAR(length, 330.87, 0.01);
}

TEST(Lawnmower, PaperSurveyCameraSeesTheWholeArea) {
  // With the UAV at yaw 0 the footprint is an axis-aligned 7.01 x 5.17 m
  // rectangle centred below it; along a north-running leg it sweeps the
  // leg's x +- 3.51 m from the leg's south end - 2.59 m to its north end +
  // 2.59 m.
  const abt::sar::FootprintExtent footprint = abt::sar::footprint_extent(Camera::rgb(), 16.0);
  const std::vector<Vector3d> waypoints = paper_lawnmower();
  for (const Vector2d& p : samples_of(paper().area, 0.2)) {
    bool seen = false;
    for (std::size_t i = 0; i + 1 < waypoints.size() && !seen; i += 2) {
      const double south = std::min(waypoints[i].y(), waypoints[i + 1].y()) + footprint.back;
      const double north = std::max(waypoints[i].y(), waypoints[i + 1].y()) + footprint.front;
      seen = p.x() >= waypoints[i].x() + footprint.left &&
             p.x() <= waypoints[i].x() + footprint.right && p.y() >= south && p.y() <= north;
    }
    ASSERT_TRUE(seen) << "(" << p.x() << ", " << p.y() << ") is never under the camera";
  }
}

// ---- the rule on other polygons ----

TEST(Lawnmower, RotatedRectangleIsCoveredWithinHalfASpacingOfALeg) {
  const double angle = 30.0 * kDeg;
  const std::vector<Vector2d> rectangle =
      placed({{0.0, 0.0}, {40.0, 0.0}, {40.0, 15.0}, {0.0, 15.0}}, angle, {100.0, -50.0});
  const std::vector<Vector3d> waypoints =
      lawnmower(rectangle, Camera::rgb(), LawnmowerSettings{}, {0.0, 0.0});
  // Legs along the 40 m edges; across them, the yaw-0 footprint reaches
  // |sin| of its width plus |cos| of its length.
  const Vector2d along(std::cos(angle), std::sin(angle));
  const abt::sar::FootprintExtent extent = abt::sar::footprint_extent(Camera::rgb(), 16.0);
  const double spacing =
      (std::abs(along.y()) * extent.width() + std::abs(along.x()) * extent.length()) * 0.7;
  EXPECT_EQ(waypoints.size(), 2U * static_cast<std::size_t>(std::ceil(15.0 / spacing)));
  expect_well_formed(rectangle, waypoints, along, spacing, 16.0);
  expect_covered(rectangle, waypoints, spacing);
}

TEST(Lawnmower, TriangleKeepsItsWaypointsInsideAndIsCovered) {
  // Longest edge (0, 0)-(30, 0); the other two meet it at 45 and 63.4 deg.
  const std::vector<Vector2d> triangle =
      placed({{0.0, 0.0}, {30.0, 0.0}, {10.0, 20.0}}, -40.0 * kDeg, {-20.0, 35.0});
  LawnmowerSettings settings;
  settings.altitude = 10.0;
  settings.overlap = 0.2;
  const Camera camera = Camera::rgb();
  const std::vector<Vector3d> waypoints = lawnmower(triangle, camera, settings, {50.0, 50.0});
  const Vector2d along(std::cos(-40.0 * kDeg), std::sin(-40.0 * kDeg));
  const abt::sar::FootprintExtent extent = abt::sar::footprint_extent(camera, 10.0);
  const double spacing =
      (std::abs(along.y()) * extent.width() + std::abs(along.x()) * extent.length()) * 0.8;
  expect_well_formed(triangle, waypoints, along, spacing, 10.0);
  expect_covered(triangle, waypoints, spacing);
}

TEST(Lawnmower, NonConvexPolygonLegsSpanItsNotchAndCoverIt) {
  // A U whose longest edge is its 30 m base: the legs run across the arms,
  // each from its first to its last crossing of the boundary, over the notch.
  const std::vector<Vector2d> u_shape = placed({{0.0, 0.0},
                                                {30.0, 0.0},
                                                {30.0, 20.0},
                                                {20.0, 20.0},
                                                {20.0, 8.0},
                                                {10.0, 8.0},
                                                {10.0, 20.0},
                                                {0.0, 20.0}},
                                               25.0 * kDeg, {5.0, 5.0});
  const std::vector<Vector3d> waypoints =
      lawnmower(u_shape, Camera::rgb(), LawnmowerSettings{}, u_shape[6]);
  const Vector2d along(std::cos(25.0 * kDeg), std::sin(25.0 * kDeg));
  const abt::sar::FootprintExtent extent = abt::sar::footprint_extent(Camera::rgb(), 16.0);
  const double spacing =
      (std::abs(along.y()) * extent.width() + std::abs(along.x()) * extent.length()) * 0.7;
  expect_well_formed(u_shape, waypoints, along, spacing, 16.0);
  for (std::size_t i = 0; i < waypoints.size(); i += 2) {
    EXPECT_NEAR((waypoints[i + 1] - waypoints[i]).norm(), 30.0, 1e-9) << "leg " << i / 2;
  }
  expect_covered(u_shape, waypoints, spacing);
}

TEST(Lawnmower, EntersAtTheOuterLegEndNearestTheCornerNearestTheStart) {
  const std::vector<Vector2d>& area = paper().area;
  const std::vector<Vector3d> reference = paper_lawnmower();
  const std::vector<Vector2d> ends{reference[0].head<2>(), reference[1].head<2>(),
                                   reference[8].head<2>(), reference[9].head<2>()};
  // The corners themselves, and points off them (the take-off point p_u0 is
  // 58 m south and 21 m east of the bottom-left corner: nearest the
  // bottom-right one).
  const Vector2d home = paper().frame.to_local(paper().home).head<2>();
  const std::vector<std::pair<Vector2d, Vector2d>> starts{
      {area[0], area[0]},      {area[1], area[1]},     {area[2], area[2]},
      {area[3], area[3]},      {home, area[1]},        {{-5.0, 80.0}, area[3]},
      {{30.0, 70.0}, area[2]}, {{12.0, -3.0}, area[0]}};
  for (const auto& [start, corner] : starts) {
    const std::vector<Vector3d> waypoints =
        lawnmower(area, Camera::rgb(), LawnmowerSettings{}, start);
    ASSERT_EQ(waypoints.size(), reference.size());
    for (const Vector2d& end : ends) {
      EXPECT_LE((waypoints.front().head<2>() - corner).norm(), (end - corner).norm() + 1e-9)
          << "from (" << start.x() << ", " << start.y() << ")";
    }
    // The same legs, flown in some order and direction.
    EXPECT_NEAR(path_length(waypoints), path_length(reference), 1e-6);
  }
}

TEST(Lawnmower, LegAngleOverridesTheLongestEdge) {
  LawnmowerSettings settings;
  settings.leg_angle = 0.0;  // east-west legs across the 62 m
  const std::vector<Vector3d> waypoints = paper_lawnmower(settings);
  // Across east-running legs the yaw-0 footprint spans its length: 5.17 m.
  const double spacing = abt::sar::footprint_extent(Camera::rgb(), 16.0).length() * 0.7;
  EXPECT_EQ(waypoints.size(), 2U * 18U);  // ceil(62.35 / 3.62)
  expect_well_formed(paper().area, waypoints, Vector2d::UnitX(), spacing, 16.0);
  expect_covered(paper().area, waypoints, spacing);
}

TEST(Lawnmower, YawTurnsTheFootprintAndSoTheSpacing) {
  LawnmowerSettings settings;
  settings.yaw = std::numbers::pi / 2.0;  // facing west: the footprint's length lies east-west
  const std::vector<Vector3d> waypoints = paper_lawnmower(settings);
  const double spacing = abt::sar::footprint_extent(Camera::rgb(), 16.0).length() * 0.7;
  EXPECT_EQ(waypoints.size(), 2U * 7U);  // ceil(24.15 / 3.62)
  expect_well_formed(paper().area, waypoints, Vector2d::UnitY(), spacing, 16.0);
}

TEST(Lawnmower, PolygonNarrowerThanOneSpacingGetsOneLegDownTheMiddle) {
  const std::vector<Vector2d> strip{{0.0, 0.0}, {3.0, 0.0}, {3.0, 50.0}, {0.0, 50.0}};
  const std::vector<Vector3d> waypoints =
      lawnmower(strip, Camera::rgb(), LawnmowerSettings{}, {3.0, 50.0});
  ASSERT_EQ(waypoints.size(), 2U);
  EXPECT_NEAR(waypoints[0].x(), 1.5, 1e-12);
  EXPECT_NEAR(waypoints[1].x(), 1.5, 1e-12);
  EXPECT_NEAR(waypoints[0].y(), 50.0, 1e-12);  // from the end near the start
  EXPECT_NEAR(waypoints[1].y(), 0.0, 1e-12);
}

TEST(Lawnmower, PathLengthSumsTheSegments) {
  EXPECT_EQ(path_length({}), 0.0);
  const std::vector<Vector3d> one{{1.0, 2.0, 3.0}};
  EXPECT_EQ(path_length(one), 0.0);
  const std::vector<Vector3d> path{{0.0, 0.0, 0.0}, {3.0, 4.0, 0.0}, {3.0, 4.0, 12.0}};
  EXPECT_DOUBLE_EQ(path_length(path), 17.0);
}

TEST(Lawnmower, BadInputIsRejectedByName) {
  const std::vector<Vector2d>& area = paper().area;
  const Camera rgb = Camera::rgb();
  const auto error = [&](const std::vector<Vector2d>& polygon, const LawnmowerSettings& settings,
                         const Camera& camera = Camera::rgb(),
                         const Vector2d& start = Vector2d::Zero()) {
    return error_of([&] { (void)lawnmower(polygon, camera, settings, start); });
  };
  const auto with = [](auto field, double value) {
    LawnmowerSettings settings;
    settings.*field = value;
    return settings;
  };

  const std::string two = error({{0.0, 0.0}, {1.0, 1.0}}, {});
  EXPECT_TRUE(contains(two, "abt::sar::lawnmower: the polygon has 2 corners")) << two;
  const std::string line = error({{0.0, 0.0}, {1.0, 1.0}, {2.0, 2.0}}, {});
  EXPECT_TRUE(contains(line, "no area")) << line;
  const std::string corner = error({{0.0, 0.0}, {1.0, kNan}, {2.0, 0.0}}, {});
  EXPECT_TRUE(contains(corner, "polygon corner 1 must be finite, got (1, nan)")) << corner;

  const std::string altitude = error(area, with(&LawnmowerSettings::altitude, 0.0));
  EXPECT_TRUE(contains(altitude, "settings.altitude must be positive and finite, got 0"))
      << altitude;
  EXPECT_TRUE(contains(error(area, with(&LawnmowerSettings::altitude, kNan)), "got nan"));
  const std::string overlap = error(area, with(&LawnmowerSettings::overlap, 1.0));
  EXPECT_TRUE(contains(overlap, "settings.overlap must be in [0, 1), got 1")) << overlap;
  EXPECT_TRUE(contains(error(area, with(&LawnmowerSettings::overlap, -0.1)), "got -0.1"));
  const std::string angle =
      error(area, with(&LawnmowerSettings::leg_angle, std::numeric_limits<double>::infinity()));
  EXPECT_TRUE(contains(angle, "settings.leg_angle must be finite")) << angle;
  EXPECT_TRUE(contains(error(area, with(&LawnmowerSettings::yaw, kNan)), "settings.yaw"));

  Camera blind = rgb;
  blind.focal_length_mm = 0.0;
  const std::string camera = error(area, {}, blind);
  EXPECT_TRUE(contains(camera, "abt::sar::lawnmower: camera.focal_length_mm: must be positive"))
      << camera;
  const std::string start = error(area, {}, rgb, {kNan, 0.0});
  EXPECT_TRUE(contains(start, "start must be finite")) << start;

  // A polygon in the wrong unit (here a 1000 km square) is not a survey.
  const std::vector<Vector2d> huge{{0.0, 0.0}, {1e6, 0.0}, {1e6, 1e6}, {0.0, 1e6}};
  const std::string legs = error(huge, {});
  EXPECT_TRUE(contains(legs, "legs")) << legs;
}

// ---- QGroundControl plans ----

class MissionPlan : public ScratchDirectory {
 protected:
  /// A plan of the given items, as QGroundControl lays one out.
  static std::string plan_with(const std::string& items) {
    return R"({"fileType": "Plan", "groundStation": "QGroundControl", "version": 1,
  "geoFence": {"circles": [], "polygons": [], "version": 2},
  "mission": {"firmwareType": 12, "vehicleType": 2, "version": 2,
              "plannedHomePosition": [-27.3897972, 152.87323, 0], "items": [)" +
           items + R"(]},
  "rallyPoints": {"points": [], "version": 2}})";
  }

  /// The message of reading `text` as a plan, which must name the file.
  std::string read_error(const std::string& text) const {
    const fs::path path = write("bad.plan", text);
    const std::string message =
        error_of([&] { (void)abt::sar::read_mission_waypoints(path, paper().frame); });
    EXPECT_TRUE(contains(message, "abt::sar::read_mission_waypoints: " + path.string())) << message;
    return message;
  }
};

constexpr const char* kWaypoint =
    R"({"type": "SimpleItem", "command": 16, "frame": 3, "doJumpId": 1, "autoContinue": true,
        "params": [0, 0, 0, null, -27.389, 152.873, 16]})";

TEST_F(MissionPlan, LawnmowerRoundTripsThroughAPlanFile) {
  const std::vector<Vector3d> waypoints = paper_lawnmower();
  const fs::path path = dir_ / "survey.plan";
  abt::sar::write_mission_plan(path, waypoints, paper().frame, paper().area, paper().home, 2.0);
  const std::vector<Vector3d> back = abt::sar::read_mission_waypoints(path, paper().frame);
  ASSERT_EQ(back.size(), waypoints.size());
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    EXPECT_LT((back[i] - waypoints[i]).norm(), 1e-6) << "waypoint " << i;
  }
}

TEST_F(MissionPlan, WrittenGeofenceReadsBackAsTheSurveyPolygon) {
  const fs::path path = dir_ / "survey.plan";
  abt::sar::write_mission_plan(path, paper_lawnmower(), paper().frame, paper().area, paper().home,
                               2.0);
  const std::vector<abt::sar::GeoPoint> corners = abt::sar::read_plan_polygon(path);
  ASSERT_EQ(corners.size(), paper().area.size());
  for (std::size_t i = 0; i < corners.size(); ++i) {
    EXPECT_LT((paper().frame.to_local(corners[i]).head<2>() - paper().area[i]).norm(), 1e-6)
        << "corner " << i;
    // The scenario's corners are the paper's, so the fence is the paper's.
    EXPECT_NEAR(corners[i].latitude_deg, paper().corners[i].latitude_deg, 1e-9);
    EXPECT_NEAR(corners[i].longitude_deg, paper().corners[i].longitude_deg, 1e-9);
  }
}

TEST_F(MissionPlan, WrittenPlanHasQGroundControlsLayout) {
  const fs::path path = dir_ / "survey.plan";
  const std::vector<Vector3d> waypoints = paper_lawnmower();
  abt::sar::write_mission_plan(path, waypoints, paper().frame, paper().area, paper().home, 2.0);
  const std::string text = read(path);
  for (const char* field : {R"("fileType": "Plan")", R"("version": 1)", R"("groundStation": "abt")",
                            R"("firmwareType": 12)", R"("vehicleType": 2)", R"("cruiseSpeed": 2.0)",
                            R"("hoverSpeed": 2.0)", R"("plannedHomePosition": [)",
                            R"("inclusion": true)", R"("circles": [])", R"("points": [])",
                            R"("type": "SimpleItem")", R"("autoContinue": true)"}) {
    EXPECT_TRUE(contains(text, field)) << field;
  }
  // As QGroundControl plans a multirotor survey: NAV_TAKEOFF (22) at home to
  // the survey altitude, DO_CHANGE_SPEED (178), one NAV_WAYPOINT (16) per
  // waypoint, all altitudes relative to home (frame 3), and
  // NAV_RETURN_TO_LAUNCH (20) last.
  const nlohmann::json items = nlohmann::json::parse(text).at("mission").at("items");
  ASSERT_EQ(items.size(), waypoints.size() + 3);
  const nlohmann::json& takeoff = items.front();
  EXPECT_EQ(takeoff.at("command"), 22);
  EXPECT_EQ(takeoff.at("frame"), 3);
  const nlohmann::json& up = takeoff.at("params");
  ASSERT_EQ(up.size(), 7U);
  EXPECT_EQ(up[3], nullptr);  // yaw: unchanged
  EXPECT_DOUBLE_EQ(up[4].get<double>(), paper().home.latitude_deg);
  EXPECT_DOUBLE_EQ(up[5].get<double>(), paper().home.longitude_deg);
  EXPECT_DOUBLE_EQ(up[6].get<double>(), waypoints.front().z());
  EXPECT_EQ(items[1].at("command"), 178);
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    EXPECT_EQ(items[i + 2].at("command"), 16) << i;
    EXPECT_EQ(items[i + 2].at("frame"), 3) << i;
  }
  const nlohmann::json& home = items.back();
  EXPECT_EQ(home.at("command"), 20);
  EXPECT_EQ(home.at("frame"), 2);
  EXPECT_EQ(home.at("params"), nlohmann::json::array({0, 0, 0, 0, 0, 0, 0}));
  for (std::size_t i = 0; i < items.size(); ++i) {
    EXPECT_EQ(items[i].at("type"), "SimpleItem");
    EXPECT_EQ(items[i].at("doJumpId"), i + 1);
  }
}

TEST_F(MissionPlan, ReadsTheWaypointsOfAQGroundControlSurvey) {
  const fs::path fixture = fs::path(ABT_SAR_TEST_DATA) / "qgc_survey_export.plan";
  const std::vector<Vector3d> waypoints = abt::sar::read_mission_waypoints(fixture, paper().frame);
  // The survey's four transect ends, in order, then the lone waypoint; the
  // takeoff, the camera triggers and the return are not waypoints.
  const std::vector<Vector3d> expected{
      {2.5, 1.0, 16.0}, {2.5, 61.0, 16.0}, {7.5, 61.0, 16.0}, {7.5, 1.0, 16.0}, {12.0, 30.0, 10.0}};
  ASSERT_EQ(waypoints.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_LT((waypoints[i] - expected[i]).norm(), 0.002) << "waypoint " << i;
  }
}

TEST_F(MissionPlan, ReadErrorsNameTheFileAndTheJsonPath) {
  const std::string missing = error_of(
      [&] { (void)abt::sar::read_mission_waypoints(dir_ / "absent.plan", paper().frame); });
  EXPECT_TRUE(contains(missing, (dir_ / "absent.plan").string())) << missing;
  EXPECT_TRUE(contains(missing, "no such file")) << missing;

  // A survey saved without its generated items has no waypoint to read.
  const fs::path empty_survey = fs::path(ABT_SAR_TEST_DATA) / "paper_survey.plan";
  const std::string none =
      error_of([&] { (void)abt::sar::read_mission_waypoints(empty_survey, paper().frame); });
  EXPECT_TRUE(contains(none, "has no waypoint")) << none;

  const std::string fixture = read(fs::path(ABT_SAR_TEST_DATA) / "qgc_survey_export.plan");
  std::string bad_latitude = fixture;
  bad_latitude.replace(bad_latitude.find("-27.38872601"), 12, "\"north\"");
  const std::string nested = read_error(bad_latitude);
  EXPECT_TRUE(contains(nested,
                       "mission.items[1].TransectStyleComplexItem.Items[2].params[4] (latitude) "
                       "is \"north\" (string), expected a number"))
      << nested;

  std::string far_longitude = fixture;
  far_longitude.replace(far_longitude.find("152.87289352"), 12, "252.87289352");
  const std::string range = read_error(far_longitude);
  EXPECT_TRUE(contains(range,
                       "mission.items[2].params[5] (longitude) is 252.87289352, outside "
                       "[-180.0, 180.0]"))
      << range;

  std::string amsl = kWaypoint;
  amsl.replace(amsl.find(R"("frame": 3)"), 10, R"("frame": 0)");
  const std::string frame = read_error(plan_with(std::string(kWaypoint) + ", " + amsl));
  EXPECT_TRUE(contains(frame, "mission.items[1].frame is 0, expected 3")) << frame;

  std::string short_params = kWaypoint;
  short_params.replace(short_params.find(", 16]"), 5, "]");
  const std::string params = read_error(plan_with(short_params));
  EXPECT_TRUE(contains(params,
                       "mission.items[0].params is [0,0,0,null,-27.389,152.873] (array), "
                       "expected an array of 7 values"))
      << params;

  std::string no_altitude = kWaypoint;
  no_altitude.replace(no_altitude.find(", 16]"), 5, ", null]");
  const std::string altitude = read_error(plan_with(no_altitude));
  EXPECT_TRUE(contains(altitude, "mission.items[0].params[6] (altitude) is null")) << altitude;

  const std::string command =
      read_error(plan_with(R"({"type": "SimpleItem", "frame": 3, "params": []})"));
  EXPECT_TRUE(contains(command, "mission.items[0] has no command")) << command;
  const std::string text_command =
      read_error(plan_with(R"({"type": "SimpleItem", "command": "16", "frame": 3})"));
  EXPECT_TRUE(contains(text_command,
                       "mission.items[0].command is \"16\" (string), expected an "
                       "integer"))
      << text_command;

  const std::string type = read_error(plan_with(R"({"type": "Waypoint"})"));
  EXPECT_TRUE(contains(type,
                       "mission.items[0].type is \"Waypoint\" (string), expected "
                       "\"SimpleItem\" or \"ComplexItem\""))
      << type;
  const std::string no_type = read_error(plan_with(R"({"command": 16})"));
  EXPECT_TRUE(contains(no_type, "mission.items[0] has no type")) << no_type;

  const std::string structure =
      read_error(plan_with(R"({"type": "ComplexItem", "complexItemType": "StructureScan"})"));
  EXPECT_TRUE(contains(structure, "mission.items[0] has no TransectStyleComplexItem")) << structure;
  const std::string items = read_error(
      plan_with(R"({"type": "ComplexItem", "TransectStyleComplexItem": {"Items": {}}})"));
  EXPECT_TRUE(contains(items,
                       "mission.items[0].TransectStyleComplexItem.Items is {} (object), "
                       "expected an array"))
      << items;

  const std::string not_plan = read_error(R"({"fileType": "Mission"})");
  EXPECT_TRUE(contains(not_plan, "not a QGroundControl plan")) << not_plan;
}

TEST_F(MissionPlan, WriteErrorsNameThePath) {
  const std::vector<Vector3d> waypoints = paper_lawnmower();
  const auto write_error = [&](const fs::path& path, const std::vector<Vector3d>& points,
                               const std::vector<Vector2d>& polygon, const abt::sar::GeoPoint& home,
                               double speed) {
    const std::string message = error_of(
        [&] { abt::sar::write_mission_plan(path, points, paper().frame, polygon, home, speed); });
    EXPECT_TRUE(contains(message, "abt::sar::write_mission_plan: " + path.string())) << message;
    return message;
  };
  const fs::path path = dir_ / "out.plan";
  const std::vector<Vector2d>& area = paper().area;
  const abt::sar::GeoPoint& home = paper().home;

  const std::string folder =
      write_error(dir_ / "no_such_folder" / "out.plan", waypoints, area, home, 2.0);
  EXPECT_TRUE(contains(folder, "cannot be opened for writing")) << folder;
  EXPECT_TRUE(contains(write_error(dir_, waypoints, area, home, 2.0), "cannot be opened"));

  EXPECT_TRUE(contains(write_error(path, {}, area, home, 2.0), "no waypoints to write"));
  const std::string waypoint =
      write_error(path, {{0.0, 0.0, 16.0}, {kNan, 1.0, 16.0}}, area, home, 2.0);
  EXPECT_TRUE(contains(waypoint, "waypoint 1 must be finite, got (nan, 1, 16)")) << waypoint;
  const std::string polygon = write_error(path, waypoints, {area[0], area[1]}, home, 2.0);
  EXPECT_TRUE(contains(polygon, "the polygon has 2 corners")) << polygon;
  const std::string speed = write_error(path, waypoints, area, home, 0.0);
  EXPECT_TRUE(contains(speed, "speed must be positive and finite, got 0")) << speed;
  abt::sar::GeoPoint pole = home;
  pole.latitude_deg = 91.0;
  const std::string far = write_error(path, waypoints, area, pole, 2.0);
  EXPECT_TRUE(contains(far, "home (91 deg")) << far;
  EXPECT_FALSE(fs::exists(path));
}

}  // namespace
