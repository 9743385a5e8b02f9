// Scenario files: the shipped default is the paper's trial, and every bad
// value is rejected with the file, line and key.
#include "abt/sar/flight/scenario.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <utility>

#include "abt/errors.hpp"
#include "sar/sar_test_support.hpp"

namespace {

using abt::sar::parse_scenario;

std::string shipped_yaml() {
  std::ifstream in(std::filesystem::path(ABT_SAR_FLIGHT_DIR) / "scenarios" / "paper_field_trial.yaml");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// The shipped file with one line replaced (the line must be unique).
std::string with_line(const std::string& old_line, const std::string& new_line) {
  return abt::sar::test::with_line(shipped_yaml(), old_line, new_line);
}

/// The message of the InvalidArgument that parsing `yaml` throws.
std::string error_of(const std::string& yaml) {
  try {
    (void)parse_scenario(yaml, "trial.yaml");
  } catch (const abt::InvalidArgument& e) {
    return e.what();
  }
  ADD_FAILURE() << "the scenario was accepted";
  return {};
}

TEST(Scenario, DefaultIsThePapersFieldTrial) {
  const abt::sar::Scenario s = abt::sar::default_scenario();
  EXPECT_EQ(s.source, "<built-in>");
  ASSERT_EQ(s.corners.size(), 4U);
  EXPECT_DOUBLE_EQ(s.corners[0].latitude_deg, -27.3892765);
  EXPECT_DOUBLE_EQ(s.corners[2].longitude_deg, 152.8730164);
  EXPECT_NEAR(s.area[2].x(), 24.15, 0.01);
  EXPECT_NEAR(s.area[2].y(), 62.35, 0.01);
  EXPECT_DOUBLE_EQ(s.home.altitude_m, 20.0);
  EXPECT_EQ(s.camera.sensor_width_mm, 2.06);
  EXPECT_EQ(s.settings.z_min, 5.25);
  EXPECT_EQ(s.settings.z_max, 16.0);
  EXPECT_EQ(s.settings.climb_step, 2.0);
  EXPECT_EQ(s.settings.overlap, 0.4);
  EXPECT_EQ(s.settings.threshold, 0.85);
  EXPECT_EQ(s.settings.zeta_min, 0.10);
  EXPECT_EQ(s.settings.discount, 0.95);
  EXPECT_EQ(s.settings.time_step, 4.0);
  EXPECT_EQ(s.settings.max_time, 600.0);
  EXPECT_EQ(s.settings.confidence_reading, abt::sar::ConfidenceReading::decreasing);
  EXPECT_EQ(s.settings.reward.crash, -50.0);
  EXPECT_EQ(s.settings.reward.overlap, -5.0);
  EXPECT_EQ(s.survey.altitude, 16.0);
  EXPECT_EQ(s.survey.speed, 2.0);
  EXPECT_EQ(s.survey.overlap, 0.3);
  EXPECT_EQ(s.start, Eigen::Vector3d(0, 0, 16));
  EXPECT_EQ(s.prior.kind, abt::sar::VictimPrior::Kind::area);
  ASSERT_EQ(s.scene.cylinders.size(), 1U);
  EXPECT_EQ(s.scene.cylinders[0].name, "tree");
  ASSERT_EQ(s.scene.boxes.size(), 1U);
  EXPECT_TRUE(s.occupancy.collides({12.0, 44.0, 2.0}, 0.1));
  EXPECT_FALSE(s.occupancy.collides({5.0, 5.0, 10.0}, 0.35));
}

TEST(Scenario, BuiltInTextIsTheShippedFile) {
  EXPECT_EQ(abt::sar::default_scenario_yaml(), shipped_yaml());
  const abt::sar::Scenario file =
      abt::sar::load_scenario(std::filesystem::path(ABT_SAR_FLIGHT_DIR) / "scenarios" / "paper_field_trial.yaml");
  EXPECT_EQ(file.area, abt::sar::default_scenario().area);
}

TEST(Scenario, ReadsTheSurveyFromAQGroundControlPlan) {
  const std::string yaml = R"(
survey:
  plan: paper_survey.plan
)";
  const abt::sar::Scenario s = parse_scenario(yaml, "plan.yaml", ABT_SAR_TEST_DATA);
  ASSERT_EQ(s.corners.size(), 4U);
  EXPECT_NEAR(s.area[2].y(), 62.35, 0.01);
  EXPECT_TRUE(s.occupancy.empty());
  EXPECT_EQ(s.settings.z_max, 16.0);  // defaults where the file is silent
}

TEST(Scenario, ThermalPresetAndAdjustedCamera) {
  abt::sar::Scenario s = parse_scenario(with_line("camera: rgb", "camera: thermal"), "t.yaml");
  EXPECT_EQ(s.camera.focal_length_mm, abt::sar::Camera::thermal().focal_length_mm);
  s = parse_scenario(with_line("camera: rgb", "camera: {preset: rgb, pitch_deg: 10}"), "t.yaml");
  EXPECT_EQ(s.camera.pitch_deg, 10.0);
  EXPECT_EQ(s.camera.sensor_width_mm, 2.06);
}

TEST(Scenario, RejectsNegativeAltitude) {
  const std::string what =
      error_of(with_line("start: {x: 0, y: 0, z: 16}", "start: {x: 0, y: 0, z: -1}"));
  EXPECT_NE(what.find("trial.yaml:"), std::string::npos) << what;
  EXPECT_NE(what.find("start"), std::string::npos) << what;
  EXPECT_NE(what.find("-1"), std::string::npos) << what;
  const std::string home = error_of(with_line("alt: 20}", "alt: -3}"));
  EXPECT_NE(home.find("home.alt"), std::string::npos) << home;
}

TEST(Scenario, RejectsZMinNotBelowZMax) {
  const std::string what = error_of(with_line("  z_min: 5.25 ", "  z_min: 18   "));
  EXPECT_NE(what.find("trial.yaml:"), std::string::npos) << what;
  EXPECT_NE(what.find("planner.z_min"), std::string::npos) << what;
}

TEST(Scenario, RejectsOverlapOutsideTheUnitInterval) {
  for (const char* bad : {"1.0", "-0.1", "1.5"}) {
    const std::string what =
        error_of(with_line("  overlap: 0.4 ", std::string("  overlap: ") + bad + " "));
    EXPECT_NE(what.find("planner.overlap: must be in [0, 1)"), std::string::npos) << what;
  }
  const std::string survey = error_of(with_line("  overlap: 0.3", "  overlap: 1"));
  EXPECT_NE(survey.find("survey.overlap"), std::string::npos) << survey;
}

TEST(Scenario, RejectsAnUnknownKeyWithItsLine) {
  const std::string what = error_of(with_line("  climb_step: 2 ", "  climb_stp: 2  "));
  EXPECT_NE(what.find("planner.climb_stp: unknown key"), std::string::npos) << what;
  // The line of the key in the shipped file.
  const std::string yaml = shipped_yaml();
  const std::size_t line = 1 + static_cast<std::size_t>(std::count(
                                   yaml.begin(), yaml.begin() + yaml.find("  climb_step"), '\n'));
  EXPECT_NE(what.find("trial.yaml:" + std::to_string(line) + ":"), std::string::npos) << what;
  const std::string top = error_of(shipped_yaml() + "\nvictims: []\n");
  EXPECT_NE(top.find("victims: unknown key"), std::string::npos) << top;
}

TEST(Scenario, RejectsMalformedYaml) {
  const std::string what = error_of("survey: {corners: [\n");
  EXPECT_NE(what.find("trial.yaml:"), std::string::npos) << what;
  EXPECT_NE(what.find("not valid YAML"), std::string::npos) << what;
  EXPECT_NE(error_of("- just\n- a list\n").find("mapping"), std::string::npos);
  EXPECT_NE(error_of("name: x\n").find("survey"), std::string::npos);
}

TEST(Scenario, RejectsBadValuesByKey) {
  struct Case {
    const char* old_line;
    const char* new_line;
    const char* expect;
  };
  const Case cases[] = {
      {"camera: rgb", "camera: sonar", "unknown camera preset 'sonar'"},
      {"camera: rgb", "camera: {preset: rgb, focal_length_mm: 0}", "camera.focal_length_mm"},
      {"  discount: 0.95 ", "  discount: 1.5  ", "planner.discount"},
      {"  time_step: 4  ", "  time_step: abc", "planner.time_step: must be a number"},
      {"  clearance: 0 ", "  clearance: -1", "planner.clearance: must be >= 0"},
      {"  confidence_reading: decreasing", "  confidence_reading: upward", "upward"},
      {"  crash: -50", "  crash: .nan", "reward.crash: must be finite"},
      {"radius: 2.5,", "radius: 0,", "obstacles.cylinders[0].radius: must be positive"},
      {"max: [16.8, 21.5, 1.5]", "max: [14.0, 21.5, 1.5]", "obstacles.boxes[0].max"},
      {"  kind: area ", "  kind: footprint ", "footprint_at"},
      {"  absent_probability: 0", "  absent_probability: 1", "victim_prior.absent_probability"},
      {"start: {x: 0, y: 0, z: 16}", "start: {x: -10, y: 0, z: 16}", "outside the survey area"},
      {"{lat: -27.3887138, lon: 152.8727722}", "{lat: -97.0, lon: 152.8727722}",
       "survey.corners[3].lat"},
  };
  for (const Case& c : cases) {
    const std::string what = error_of(with_line(c.old_line, c.new_line));
    EXPECT_NE(what.find(c.expect), std::string::npos) << c.new_line << " -> " << what;
    EXPECT_EQ(what.rfind("trial.yaml", 0), 0U) << what;
  }
}

/// The line (from 1) of the first line of `text` that holds `needle`.
std::size_t line_of(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  return 1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + at, '\n'));
}

/// "trial.yaml:<line of needle in the shipped file>:<column>: "
std::string at_shipped(const std::string& needle, int column) {
  return "trial.yaml:" + std::to_string(line_of(shipped_yaml(), needle)) + ":" +
         std::to_string(column) + ": ";
}

// The shipped survey's four corners, as the lines of the file hold them.
constexpr const char* kTopRight = "{lat: -27.3887138, lon: 152.8730164}  # top right";
constexpr const char* kTopLeft = "{lat: -27.3887138, lon: 152.8727722}  # top left";

TEST(Scenario, RefusesCrossingSurveyEdgesAtTheCorner) {
  // The two top corners swapped: a bow-tie.
  const std::string bowtie = abt::sar::test::with_line(
      with_line(kTopRight, "{lat: -27.3887138, lon: 152.8727722}  # top right"), kTopLeft,
      "{lat: -27.3887138, lon: 152.8730164}  # top left");
  const std::string what = error_of(bowtie);
  EXPECT_EQ(
      what.rfind(at_shipped(kTopLeft, 7) + "survey.corners[3]: edges 1-2 and 3-0 cross at (", 0),
      0U)
      << what;
  // Half way up the 62.35 m side, a little off the middle (the bottom edge
  // is not quite parallel to the top).
  EXPECT_NE(what.find("cross at (12.097, 31.229); points are metres east and north of corner 0"),
            std::string::npos)
      << what;
}

TEST(Scenario, RefusesARepeatedSurveyCornerAtTheSecond) {
  const std::string what =
      error_of(with_line(kTopRight, "{lat: -27.3892765, lon: 152.8727722}  # top right"));
  EXPECT_EQ(what, at_shipped(kTopRight, 7) +
                      "survey.corners[2]: corners 0 and 2 are the same point (0, 0); points are "
                      "metres east and north of corner 0");
  // The first corner again at the end: the polygon closes by itself.
  const std::string closed = error_of(
      with_line(kTopLeft, std::string(kTopLeft) + "\n    - {lat: -27.3892765, lon: 152.8727722}"));
  const std::string fifth = "trial.yaml:" + std::to_string(line_of(shipped_yaml(), kTopLeft) + 1) +
                            ":7: survey.corners[4]: corners 0 and 4 are the same point (0, 0)";
  EXPECT_EQ(closed.rfind(fifth, 0), 0U) << closed;
  EXPECT_NE(closed.find("leave out the repeat of the first corner"), std::string::npos) << closed;
}

TEST(Scenario, RefusesCollinearSurveyCorners) {
  // Three corners on one meridian.
  const std::string what = error_of(
      "survey:\n"
      "  corners: [{lat: -27.3892765, lon: 152.8727722}, {lat: -27.389, lon: 152.8727722},\n"
      "            {lat: -27.3887138, lon: 152.8727722}]\n");
  EXPECT_EQ(what, "trial.yaml:2:12: survey.corners: the corners are collinear (zero area)");
}

class ScenarioPlans : public abt::sar::test::ScratchDirectory {};

TEST_F(ScenarioPlans, ABadPolygonFromAPlanNamesThePlan) {
  // A geofence bow-tie in an otherwise minimal plan.
  write("bowtie.plan", R"({"fileType": "Plan", "version": 1, "mission": {"items": []},
    "geoFence": {"polygons": [{"inclusion": true, "polygon":
      [[-27.3892765, 152.8727722], [-27.3892746, 152.8730164],
       [-27.3887138, 152.8727722], [-27.3887138, 152.8730164]]}]}})");
  const std::string what = abt::sar::test::error_of(
      [&] { (void)parse_scenario("survey:\n  plan: bowtie.plan\n", "plan.yaml", dir_); });
  const std::string expect = "plan.yaml:2:9: survey.plan: " + (dir_ / "bowtie.plan").string() +
                             ": the survey polygon: edges 1-2 and 3-0 cross at (";
  EXPECT_EQ(what.rfind(expect, 0), 0U) << what;
}

TEST(Scenario, RefusesAKeyGivenTwiceAtTheSecond) {
  const std::string twice = with_line("  z_max: 16              # maximum altitude",
                                      "  z_max: 16              # maximum altitude\n  z_min: 6");
  EXPECT_EQ(error_of(twice),
            "trial.yaml:" + std::to_string(line_of(shipped_yaml(), "  z_max: 16") + 1) +
                ":3: planner.z_min: the key is given twice in one mapping (first on line " +
                std::to_string(line_of(shipped_yaml(), "  z_min: 5.25")) + ")");
  // At the top level, in a flow mapping, and in the world section (which this
  // reader otherwise leaves to the simulator's).
  const std::size_t last = line_of(shipped_yaml() + "\nEND", "END");
  EXPECT_EQ(error_of(shipped_yaml() + "\nname: again\n"),
            "trial.yaml:" + std::to_string(last) +
                ":1: name: the key is given twice in one mapping (first on line " +
                std::to_string(line_of(shipped_yaml(), "name: SERF")) + ")");
  EXPECT_EQ(error_of(with_line("start: {x: 0, y: 0, z: 16}", "start: {x: 0, y: 0, x: 3, z: 16}")),
            at_shipped("start: {x: 0", 21) +
                "start.x: the key is given twice in one mapping (first on line " +
                std::to_string(line_of(shipped_yaml(), "start: {x: 0")) + ")");
  EXPECT_EQ(error_of(with_line("{name: L1, position: [20.0, 8.0]}",
                               "{name: L1, position: [20.0, 8.0], name: L3}")),
            at_shipped("{name: L1, position", 41) +
                "world.sites[0].name: the key is given twice in one mapping (first on line " +
                std::to_string(line_of(shipped_yaml(), "{name: L1, position")) + ")");
  // The same key in two mappings is no repeat.
  EXPECT_NO_THROW((void)parse_scenario(shipped_yaml(), "trial.yaml"));
}

TEST(Scenario, CameraReachIsTheFootprintsFarthestCornerAtZMax) {
  const abt::sar::Scenario s = abt::sar::default_scenario();
  // The RGB camera at 16 m: a 7.01 x 5.17 m footprint about the UAV.
  EXPECT_NEAR(abt::sar::camera_reach(s), 0.5 * 16.0 / 4.7 * std::hypot(2.06, 1.52), 1e-12);
}

TEST(Scenario, RefusesAnObstacleBeyondTheCamerasReach) {
  const char* tree = "{name: tree, centre: [12.0, 44.0], radius: 2.5, base: 0, height: 5.0}";
  const char* car = "{name: car, min: [15.0, 17.0, 0.0], max: [16.8, 21.5, 1.5]}";
  // 440 m north instead of 44: the top edge is at y = 62.35.
  const std::string far_tree = error_of(
      with_line(tree, "{name: tree, centre: [12.0, 440.0], radius: 2.5, base: 0, height: 5.0}"));
  EXPECT_EQ(far_tree.rfind(at_shipped(tree, 7) + "obstacles.cylinders[0]: 'tree' lies 375.", 0), 0U)
      << far_tree;
  EXPECT_NE(far_tree.find("m outside the survey area's bounding box, beyond the 4.4 m the camera "
                          "sees past its edge at planner.z_max (16 m): is a coordinate wrong?"),
            std::string::npos)
      << far_tree;
  const std::string far_car =
      error_of(with_line(car, "{name: car, min: [150.0, 17.0, 0.0], max: [151.8, 21.5, 1.5]}"));
  EXPECT_EQ(far_car.rfind(at_shipped(car, 7) + "obstacles.boxes[0]: 'car' lies 125.", 0), 0U)
      << far_car;
  // Beside the area, partly outside it, or just within reach: all accepted.
  for (const std::pair<const char*, const char*>& near : {
           std::pair{tree, "{name: tree, centre: [12.0, 66.0], radius: 1.0, base: 0, height: 5.0}"},
           std::pair{tree, "{name: tree, centre: [-6.0, 30.0], radius: 2.5, base: 0, height: 5.0}"},
           std::pair{car, "{name: car, min: [-3.0, 17.0, 0.0], max: [1.0, 21.5, 1.5]}"},
           std::pair{car, "{name: car, min: [27.0, -3.0, 0.0], max: [29.0, -2.0, 1.5]}"},
       }) {
    EXPECT_NO_THROW((void)parse_scenario(with_line(near.first, near.second), "trial.yaml"))
        << near.second;
  }
}

TEST(Scenario, MissingFilesAreNamed) {
  try {
    (void)abt::sar::load_scenario("/nonexistent/scenario.yaml");
    FAIL();
  } catch (const abt::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scenario.yaml"), std::string::npos);
  }
  const std::string plan = error_of("survey: {plan: missing.plan}\n");
  EXPECT_NE(plan.find("missing.plan"), std::string::npos) << plan;
  const std::string octomap = error_of(
      "survey: {corners: [{lat: 0, lon: 0}, {lat: 0, lon: 0.001}, {lat: 0.001, lon: 0}]}\n"
      "obstacles: {octomap: nowhere.bt}\n");
  EXPECT_NE(octomap.find("nowhere.bt"), std::string::npos) << octomap;
}

}  // namespace
