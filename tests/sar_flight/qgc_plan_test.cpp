#include "abt/sar/flight/qgc_plan.hpp"

#include <gtest/gtest.h>

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "abt/sar/geodesy.hpp"
#include "sar/sar_test_support.hpp"

#ifndef ABT_SAR_TEST_DATA
#error "ABT_SAR_TEST_DATA must name the tests/sar/data directory"
#endif

namespace {

namespace fs = std::filesystem;
using abt::sar::GeoPoint;
using abt::sar::read_plan_polygon;
using abt::sar::test::error_of;

const fs::path fixture = fs::path(ABT_SAR_TEST_DATA) / "paper_survey.plan";

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// A minimal plan around a given mission item list and geofence polygon list.
std::string plan_with(const std::string& items, const std::string& fence_polygons = "") {
  return R"({"fileType": "Plan", "groundStation": "QGroundControl", "version": 1,
  "geoFence": {"circles": [], "polygons": [)" +
         fence_polygons + R"(], "version": 2},
  "mission": {"firmwareType": 12, "vehicleType": 2, "version": 2,
              "plannedHomePosition": [-27.3897972, 152.87323, 0], "items": [)" +
         items + R"(]},
  "rallyPoints": {"points": [], "version": 2}})";
}

std::string survey_with(const std::string& polygon) {
  return R"({"type": "ComplexItem", "complexItemType": "survey", "version": 5, "angle": 0,
             "polygon": )" +
         polygon + "}";
}

constexpr const char* takeoff =
    R"({"type": "SimpleItem", "command": 22, "frame": 3, "doJumpId": 1, "autoContinue": true,
        "params": [0, 0, 0, null, -27.3897972, 152.87323, 16]})";

TEST(QgcPlan, PaperFixtureReadsBackAsTheFourCorners) {
  const std::vector<GeoPoint> corners = read_plan_polygon(fixture);
  ASSERT_EQ(corners.size(), 4U);
  const std::vector<GeoPoint> expected{{-27.3892765, 152.8727722, 0.0},
                                       {-27.3892746, 152.8730164, 0.0},
                                       {-27.3887138, 152.8730164, 0.0},
                                       {-27.3887138, 152.8727722, 0.0}};
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_DOUBLE_EQ(corners[i].latitude_deg, expected[i].latitude_deg) << "corner " << i;
    EXPECT_DOUBLE_EQ(corners[i].longitude_deg, expected[i].longitude_deg) << "corner " << i;
    EXPECT_EQ(corners[i].altitude_m, 0.0) << "corner " << i;
  }
}

TEST(QgcPlan, PaperFixtureSpansTheSurveyRectangleInTheLocalFrame) {
  const std::vector<GeoPoint> corners = read_plan_polygon(fixture);
  ASSERT_EQ(corners.size(), 4U);
  const abt::sar::LocalFrame frame(corners[0]);
  const Eigen::Vector3d top_right = frame.to_local(corners[2]);
  EXPECT_NEAR(top_right.x(), 24.15, 0.01);
  EXPECT_NEAR(top_right.y(), 62.35, 0.01);
}

/// Each test writes its bad files into a scratch directory of its own.
class QgcPlanErrors : public abt::sar::test::ScratchDirectory {
 protected:
  std::string error_reading(const fs::path& path) const {
    const std::string message = error_of([&] { (void)read_plan_polygon(path); });
    EXPECT_TRUE(contains(message, path.string())) << message;
    return message;
  }

  /// The error for a plan of one survey item over `polygon` (JSON), written as `name`.
  std::string survey_error(const std::string& name, const std::string& polygon) const {
    return error_reading(write(name, plan_with(survey_with(polygon))));
  }
};

TEST_F(QgcPlanErrors, MissingFileIsNamed) {
  const std::string message = error_reading(dir_ / "absent.plan");
  EXPECT_TRUE(contains(message, "no such file")) << message;
}

TEST_F(QgcPlanErrors, DirectoryIsNotAPlanFile) {
  const std::string message = error_reading(dir_);
  EXPECT_TRUE(contains(message, "directory")) << message;
}

TEST_F(QgcPlanErrors, NonJsonIsNamed) {
  const std::string message = error_reading(write("garbage.plan", "fileType: Plan\nnot json"));
  EXPECT_TRUE(contains(message, "not valid JSON")) << message;
}

TEST_F(QgcPlanErrors, EmptyFileIsNotJson) {
  const std::string message = error_reading(write("empty.plan", ""));
  EXPECT_TRUE(contains(message, "not valid JSON")) << message;
}

TEST_F(QgcPlanErrors, JsonThatIsNotAPlanIsNamed) {
  const std::string geojson =
      error_reading(write("area.geojson", R"({"type": "FeatureCollection", "features": []})"));
  EXPECT_TRUE(contains(geojson, "not a QGroundControl plan")) << geojson;

  const std::string array = error_reading(write("array.plan", "[1, 2, 3]"));
  EXPECT_TRUE(contains(array, "not a QGroundControl plan")) << array;

  const std::string mission =
      error_reading(write("old.mission", R"({"fileType": "Mission", "items": []})"));
  EXPECT_TRUE(contains(mission, "fileType is \"Mission\"")) << mission;

  const std::string no_mission = error_reading(write("no_mission.plan", R"({"fileType": "Plan"})"));
  EXPECT_TRUE(contains(no_mission, "no mission")) << no_mission;
}

TEST_F(QgcPlanErrors, PlanWithoutPolygonIsNamed) {
  const std::string message = error_reading(write("waypoints.plan", plan_with(takeoff)));
  EXPECT_TRUE(contains(message, "has no polygon")) << message;
}

TEST_F(QgcPlanErrors, SurveyWithoutPolygonIsNamed) {
  const std::string message = error_reading(
      write("survey.plan", plan_with(std::string(takeoff) +
                                     R"(, {"type": "ComplexItem", "complexItemType": "survey"})")));
  EXPECT_TRUE(contains(message, "mission.items[1] is a survey without a polygon")) << message;
}

TEST_F(QgcPlanErrors, TwoCornerPolygonIsNamed) {
  const std::string message =
      survey_error("two.plan", "[[-27.3892765, 152.8727722], [-27.3887138, 152.8730164]]");
  EXPECT_TRUE(contains(message, "mission.items[0].polygon has 2 corners")) << message;
}

TEST_F(QgcPlanErrors, NonNumericCoordinateIsNamedWithItsJsonPath) {
  const std::string message = survey_error("text.plan", R"([[-27.3892765, 152.8727722],
                                                   ["-27.3892746", 152.8730164],
                                                   [-27.3887138, 152.8730164]])");
  EXPECT_TRUE(contains(message, "mission.items[0].polygon[1][0]")) << message;
  EXPECT_TRUE(contains(message, "\"-27.3892746\"")) << message;
  EXPECT_TRUE(contains(message, "expected a number")) << message;
}

TEST_F(QgcPlanErrors, OutOfRangeCoordinateIsNamedWithItsJsonPath) {
  const std::string message =
      survey_error("range.plan", "[[-27.38, 152.87], [-27.38, 192.87], [-27.37, 152.87]]");
  EXPECT_TRUE(contains(message, "mission.items[0].polygon[1][1] (longitude) is 192.87")) << message;
}

TEST_F(QgcPlanErrors, CornerWithAltitudeIsRejectedAsQGroundControlDoes) {
  const std::string message =
      survey_error("three.plan", "[[-27.38, 152.87, 10], [-27.38, 152.88], [-27.37, 152.87]]");
  EXPECT_TRUE(contains(message, "mission.items[0].polygon[0]")) << message;
  EXPECT_TRUE(contains(message, "expected [latitude, longitude]")) << message;
}

TEST_F(QgcPlanErrors, WithoutASurveyTheFirstInclusionFenceIsUsed) {
  const std::string fences =
      R"({"inclusion": false, "version": 1, "polygon": [[1, 1], [1, 2], [2, 2]]},
         {"inclusion": true, "version": 1,
          "polygon": [[-27.39, 152.87], [-27.39, 152.88], [-27.38, 152.88], [-27.38, 152.87]]})";
  const std::vector<GeoPoint> corners =
      read_plan_polygon(write("fence.plan", plan_with(takeoff, fences)));
  ASSERT_EQ(corners.size(), 4U);
  EXPECT_EQ(corners[0], (GeoPoint{-27.39, 152.87, 0.0}));
  EXPECT_EQ(corners[2], (GeoPoint{-27.38, 152.88, 0.0}));
}

TEST_F(QgcPlanErrors, SurveyWinsOverTheFence) {
  const std::string fences =
      R"({"inclusion": true, "version": 1, "polygon": [[1, 1], [1, 2], [2, 2]]})";
  const std::vector<GeoPoint> corners = read_plan_polygon(write(
      "both.plan",
      plan_with(survey_with("[[-27.38, 152.87], [-27.38, 152.88], [-27.37, 152.87]]"), fences)));
  ASSERT_EQ(corners.size(), 3U);
  EXPECT_EQ(corners[1], (GeoPoint{-27.38, 152.88, 0.0}));
}

TEST_F(QgcPlanErrors, FenceWithoutInclusionFlagIsNamed) {
  const std::string message = error_reading(
      write("flag.plan", plan_with(takeoff, R"({"polygon": [[1, 1], [1, 2], [2, 2]]})")));
  EXPECT_TRUE(contains(message, "geoFence.polygons[0] has no inclusion")) << message;
}

}  // namespace
