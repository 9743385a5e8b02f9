// The simulator's scenario (abt/sar/sim/scenario.hpp): the shipped file's
// world section, and its errors at file, line and key; the flight layer's
// reader, which leaves the section to this one, is tested in
// tests/sar_flight/scenario_test.cpp.
#include "abt/sar/sim/scenario.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "abt/errors.hpp"
#include "sar/sar_test_support.hpp"

namespace {

/// The shipped scenario's text (compiled in; the flight layer's tests check
/// that it is the file's).
std::string shipped_yaml() { return std::string(abt::sar::default_scenario_yaml()); }

/// The shipped file with one line replaced (the line must be unique).
std::string with_line(const std::string& old_line, const std::string& new_line) {
  return abt::sar::test::with_line(shipped_yaml(), old_line, new_line);
}

/// The message of the InvalidArgument that reading `yaml` throws.
std::string error_of(const std::string& yaml) {
  try {
    (void)abt::sar::parse_sim_scenario(yaml, "trial.yaml");
  } catch (const abt::InvalidArgument& e) {
    return e.what();
  }
  ADD_FAILURE() << "the scenario was accepted";
  return {};
}

TEST(SimScenario, ReadsTheShippedWorld) {
  const abt::sar::SimScenario s = abt::sar::default_sim_scenario();
  // The simulated world: the victim sites, the car as a look-alike, the wind
  // of the trials (6 to 24 km/h).
  EXPECT_EQ(s.world.site("L1").position, Eigen::Vector2d(20.0, 8.0));
  EXPECT_EQ(s.world.site("L2").position, Eigen::Vector2d(9.0, 45.0));
  ASSERT_EQ(s.world.look_alikes.size(), 1U);
  EXPECT_EQ(s.world.look_alikes[0].name, "car");
  EXPECT_NEAR(s.world.wind.min_speed * 3.6, 6.0, 0.02);
  EXPECT_NEAR(s.world.wind.max_speed * 3.6, 24.0, 0.02);
  EXPECT_EQ(s.world.match_radius, 3.0);
  // The flight layer's part is the flight layer's reading.
  EXPECT_EQ(s.area, abt::sar::default_scenario().area);
}

TEST(SimScenario, WithWorldKeepsTheGivenScenario) {
  abt::sar::Scenario flight = abt::sar::default_scenario();
  flight.camera = abt::sar::Camera::thermal();
  const abt::sar::SimScenario s = abt::sar::with_world(flight);
  EXPECT_EQ(s.camera.name, abt::sar::Camera::thermal().name);
  EXPECT_EQ(s.world.site("L2").position, Eigen::Vector2d(9.0, 45.0));
}

TEST(SimScenario, RejectsBadWorldValuesByKey) {
  struct Case {
    const char* old_line;
    const char* new_line;
    const char* expect;
  };
  const Case cases[] = {
      {"{name: L2, position: [9.0, 45.0]}", "{name: L2, position: [9.0, 90.0]}",
       "world.sites[1].position: the site 'L2' at (9, 90) is outside the survey area"},
      {"{name: L2, position: [9.0, 45.0]}", "{name: L1, position: [9.0, 45.0]}",
       "world.sites[1].name: the site 'L1' is listed twice"},
      {"{name: L2, position: [9.0, 45.0]}", "{name: L2, where: [9.0, 45.0]}",
       "world.sites[1].where: unknown key"},
      {"radius: 2.4}", "radius: -2.4}", "world.look_alikes[0].radius: must be positive"},
      {"  match_radius: 3.0 ", "  match_radius: 0   ", "world.match_radius: must be positive"},
      {"wind: {min_speed: 1.67, max_speed: 6.67,", "wind: {min_speed: 9, max_speed: 6.67,",
       "world.wind.max_speed: must be >= min_speed (9)"},
      {"gnss: {horizontal_sd: 0.6,", "gnss: {horizontal_sd: -1,",
       "world.gnss.horizontal_sd: must be >= 0"},
  };
  for (const Case& c : cases) {
    const std::string what = error_of(with_line(c.old_line, c.new_line));
    EXPECT_NE(what.find(c.expect), std::string::npos) << c.new_line << " -> " << what;
    EXPECT_EQ(what.rfind("trial.yaml", 0), 0U) << what;
  }
}

/// The line (from 1) of `needle` in the shipped file.
std::size_t line_of(const std::string& needle) {
  const std::string yaml = shipped_yaml();
  const std::size_t at = yaml.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  return 1 + static_cast<std::size_t>(std::count(yaml.begin(), yaml.begin() + at, '\n'));
}

constexpr const char* kL2 = "{name: L2, position: [9.0, 45.0]}";

TEST(SimScenario, RefusesASiteOutsideTheAreaOrInsideAnObstacleAtItsPosition) {
  // "    - {name: L2, position: [9.0, 45.0]}": the position at column 28.
  const std::string at =
      "trial.yaml:" + std::to_string(line_of(kL2)) + ":28: world.sites[1].position: ";
  EXPECT_EQ(error_of(with_line(kL2, "{name: L2, position: [9.0, 90.0]}")),
            at + "the site 'L2' at (9, 90) is outside the survey area");
  // Under the tree's canopy (a 2.5 m cylinder about (12, 44)) and in the car.
  EXPECT_EQ(error_of(with_line(kL2, "{name: L2, position: [12.0, 44.0]}")),
            at + "the site 'L2' at (12, 44) is inside the obstacle 'tree'");
  EXPECT_EQ(error_of(with_line(kL2, "{name: L2, position: [13.9, 45.2]}")),
            at + "the site 'L2' at (13.9, 45.2) is inside the obstacle 'tree'");
  EXPECT_EQ(error_of(with_line(kL2, "{name: L2, position: [16.0, 19.0]}")),
            at + "the site 'L2' at (16, 19) is inside the obstacle 'car'");
  // Beside the tree, with the victim's body under its edge: fine.
  const abt::sar::SimScenario beside =
      abt::sar::parse_sim_scenario(with_line(kL2, "{name: L2, position: [14.7, 44.0]}"), "t.yaml");
  EXPECT_EQ(beside.world.site("L2").position, Eigen::Vector2d(14.7, 44.0));
}

TEST(SimScenario, VictimSiteFaultIsTheRuleOfTheSites) {
  const abt::sar::SimScenario s = abt::sar::default_sim_scenario();
  EXPECT_EQ(abt::sar::victim_site_fault(s, {20.0, 8.0}), std::nullopt);
  EXPECT_EQ(abt::sar::victim_site_fault(s, {-1.0, 8.0}), "is outside the survey area");
  EXPECT_EQ(abt::sar::victim_site_fault(s, {12.0, 44.0}), "is inside the obstacle 'tree'");
  EXPECT_EQ(abt::sar::victim_site_fault(s, {std::nan(""), 1.0}), "is not finite");
  // A raised canopy (base 3 m) leaves the ground under it free.
  abt::sar::Scenario raised = s;
  raised.scene.cylinders[0].base = 3.0;
  raised.occupancy = abt::sar::OccupancyMap::from_scene(raised.scene);
  EXPECT_EQ(abt::sar::victim_site_fault(raised, {12.0, 44.0}), std::nullopt);
}

TEST(SimScenario, RefusesALookAlikeBeyondTheCamerasReach) {
  const char* car = "{name: car, centre: [15.9, 19.25], radius: 2.4}";
  const std::string what =
      error_of(with_line(car, "{name: car, centre: [15.9, 192.5], radius: 2.4}"));
  const std::string at =
      "trial.yaml:" + std::to_string(line_of(car)) + ":7: world.look_alikes[0]: ";
  EXPECT_EQ(what.rfind(at + "'car' lies 127.", 0), 0U) << what;
  EXPECT_NE(what.find("beyond the 4.4 m the camera sees past its edge at planner.z_max (16 m)"),
            std::string::npos)
      << what;
  // Partly outside the area: fine (the camera sees past the edge).
  EXPECT_NO_THROW((void)abt::sar::parse_sim_scenario(
      with_line(car, "{name: car, centre: [-2.0, 19.25], radius: 2.4}"), "t.yaml"));
}

TEST(SimScenario, TheFlightReaderLeavesTheWorldAlone) {
  // A broken world section is the simulator's to refuse, not the flight layer's.
  const std::string yaml = with_line("  match_radius: 3.0 ", "  match_radius: 0   ");
  EXPECT_NO_THROW((void)abt::sar::parse_scenario(yaml, "trial.yaml"));
  EXPECT_NE(error_of(yaml).find("world.match_radius: must be positive"), std::string::npos);
}

}  // namespace
