// The flight controller's settings and the onboard configuration files
// (abt/sar/flight/onboard_config.hpp): every key, the errors at file, line
// and key, and the shipped configurations.
#include "abt/sar/flight/onboard_config.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "sar/sar_test_support.hpp"

namespace {

using abt::sar::ControllerSettings;
using abt::sar::FlightController;
using abt::sar::FlightMode;
using abt::sar::OnboardConfig;
using abt::sar::Scenario;
using abt::sar::test::error_of;

const Scenario& trial() {
  static const Scenario scenario = abt::sar::default_scenario();
  return scenario;
}

// ---- settings and configuration files ----

TEST(ControllerSettings, BadValuesAreNamed) {
  ControllerSettings s;
  s.step_deadline = std::chrono::milliseconds(0);
  EXPECT_EQ(error_of([&] { s.validate(); }), "onboard.step_deadline_ms: must be positive, got 0");
  s = ControllerSettings{};
  s.min_frame_share = 1.5;
  EXPECT_EQ(error_of([&] { s.validate(); }), "onboard.min_frame_share: must be in [0, 1], got 1.5");
  s = ControllerSettings{};
  s.tick = 5.0;
  EXPECT_EQ(error_of([&] { FlightController(trial(), s); }),
            "onboard.tick: must not exceed the planner's time step (4 s), got 5");
}

TEST(OnboardConfig, ReadsEveryKeyAndKeepsTheDefaultsOfTheRest) {
  const OnboardConfig c = abt::sar::parse_onboard_config(R"(
mode: offboard
detector: thermal
seed: 42
planner: {boot_episodes: 1000, step_episodes: 150, particles: 200, paired_root: false,
          default_margin: 1.5}
hybrid: {max_inspection_steps: 12, end_at_confirmation: true}
onboard: {step_deadline_ms: 800, tick: 0.05, max_pose_age: 0.3, guard_margin: 1.0}
)",
                                                         "test.yaml");
  EXPECT_EQ(c.settings.flight.mode, FlightMode::offboard);
  EXPECT_EQ(c.settings.flight.detector.camera, "thermal");
  EXPECT_EQ(c.scenario.camera.width_px, abt::sar::Camera::thermal().width_px);
  EXPECT_EQ(c.scenario.camera.height_px, abt::sar::Camera::thermal().height_px);
  EXPECT_EQ(c.seed, 42U);
  EXPECT_EQ(c.settings.flight.planner.step_episodes, 150U);
  EXPECT_EQ(c.settings.flight.planner.max_depth, abt::sar::PlannerBudget{}.max_depth);
  EXPECT_FALSE(c.settings.flight.planner.paired_root);
  EXPECT_TRUE(abt::sar::PlannerBudget{}.paired_root);
  EXPECT_DOUBLE_EQ(c.settings.flight.planner.default_margin, 1.5);
  EXPECT_DOUBLE_EQ(abt::sar::PlannerBudget{}.default_margin, 3.0);
  EXPECT_EQ(c.settings.flight.max_inspection_steps, 12U);
  EXPECT_TRUE(c.settings.flight.end_at_confirmation);
  EXPECT_FALSE(abt::sar::FlightSettings{}.end_at_confirmation);
  EXPECT_EQ(c.settings.step_deadline, std::chrono::milliseconds(800));
  EXPECT_DOUBLE_EQ(c.settings.tick, 0.05);
  EXPECT_DOUBLE_EQ(c.settings.guard_margin, 1.0);
  EXPECT_DOUBLE_EQ(c.settings.max_hold, ControllerSettings{}.max_hold);
  EXPECT_EQ(c.scenario.source, "<built-in>");
}

TEST(OnboardConfig, ThePaperPresetDrawsEveryEpisodesParticleAfresh) {
  // The root's pairing of episodes (PlannerBudget::paired_root) is part of
  // the revised preset; under the paper's it is off unless the file says.
  const auto paired = [](const char* yaml) {
    return abt::sar::parse_onboard_config(yaml, "test.yaml").settings.flight.planner.paired_root;
  };
  EXPECT_TRUE(paired("mode: offboard\n"));
  EXPECT_TRUE(paired("preset: revised\n"));
  EXPECT_FALSE(paired("preset: paper\n"));
  EXPECT_TRUE(paired("preset: paper\nplanner: {paired_root: true}\n"));
  EXPECT_EQ(error_of([] {
              (void)abt::sar::parse_onboard_config("planner: {paired_root: 2}\n", "node.yaml");
            }),
            "node.yaml:1:24: planner.paired_root: must be true or false, got '2'");
}

TEST(OnboardConfig, ErrorsNameTheFileLineAndKey) {
  const auto error = [](const char* yaml) {
    return error_of([&] { (void)abt::sar::parse_onboard_config(yaml, "node.yaml"); });
  };
  EXPECT_EQ(error("onboard:\n  step_deadline_ms: -5\n"),
            "node.yaml:2:21: onboard.step_deadline_ms: must be at least 1, got -5");
  EXPECT_EQ(error("planner:\n  default_margin: -1\n"),
            "node.yaml:2:19: planner.default_margin: must be >= 0, got -1");
  EXPECT_EQ(error("mode: survey\n"),
            "node.yaml:1:7: mode: unknown flight mode \"survey\"; expected mission, offboard or "
            "hybrid");
  EXPECT_NE(error("onboard:\n  deadline: 3\n").find("node.yaml:2:3: onboard.deadline: unknown key"),
            std::string::npos);
  EXPECT_EQ(error("hybrid:\n  end_at_confirmation: maybe\n"),
            "node.yaml:2:24: hybrid.end_at_confirmation: must be true or false, got 'maybe'");
  EXPECT_EQ(error("onboard:\n  tick: 6\n"),
            "node.yaml:2:9: onboard.tick: must not exceed the planner's time step (4 s)");
  EXPECT_NE(error("scenario: missing.yaml\n").find("missing.yaml: cannot open the scenario file"),
            std::string::npos);
  EXPECT_EQ(error("seed: -1\n"), "node.yaml:1:7: seed: must be a whole number >= 0, got -1");
  EXPECT_EQ(error("seed: 1\nonboard:\n  tick: 0.1\nseed: 2\n"),
            "node.yaml:4:1: seed: the key is given twice in one mapping (first on line 1)");
  EXPECT_EQ(
      error("onboard: {tick: 0.1, tick: 0.2}\n"),
      "node.yaml:1:22: onboard.tick: the key is given twice in one mapping (first on line 1)");
}

TEST(OnboardConfig, TheShippedConfigurationsRead) {
  const OnboardConfig test = abt::sar::load_onboard_config(ABT_SAR_FLIGHT_DIR "/onboard/test_hybrid.yaml");
  EXPECT_EQ(test.settings.flight.mode, FlightMode::hybrid);
  EXPECT_EQ(test.settings.flight.planner.step_episodes, 300U);
  const OnboardConfig paper =
      abt::sar::load_onboard_config(ABT_SAR_FLIGHT_DIR "/onboard/paper_hybrid.yaml");
  EXPECT_EQ(paper.settings.flight.planner.step_wall, std::chrono::milliseconds(500));
  EXPECT_EQ(paper.settings.step_deadline, std::chrono::milliseconds(600));
  EXPECT_EQ(paper.settings.flight.planner.boot_wall, std::chrono::milliseconds(4000));
}

TEST(OnboardConfig, AnEmptyFileIsTheBuiltInScenarioWithTheDefaults) {
  const OnboardConfig c = abt::sar::parse_onboard_config("", "empty.yaml");
  EXPECT_EQ(c.scenario.name, trial().name);
  EXPECT_EQ(c.settings.step_deadline, ControllerSettings{}.step_deadline);
}

}  // namespace
