// Planner presets (abt/sar/flight/preset.hpp): the paper's configuration
// kept as it is, and the revision's changes.
#include "abt/sar/flight/preset.hpp"

#include <gtest/gtest.h>

#include <string>

#include "abt/sar/flight/onboard_config.hpp"
#include "abt/sar/flight/scenario.hpp"
#include "sar/sar_test_support.hpp"

namespace {

using abt::sar::DetectorProfile;
using abt::sar::PlannerPreset;
using abt::sar::preset_settings;
using abt::sar::SearchSettings;
using abt::sar::test::error_of;

TEST(PlannerPreset, PaperKeepsTheScenariosSettings) {
  const abt::sar::Scenario trial = abt::sar::default_scenario();
  const SearchSettings out =
      preset_settings(trial, DetectorProfile::builtin("thermal"), PlannerPreset::paper);
  EXPECT_EQ(out.threshold, 0.85);
  EXPECT_EQ(out.reward.confirmation, 50.0);
  EXPECT_EQ(out.position_noise, trial.settings.position_noise);
  EXPECT_EQ(out.sweep_step, 0.0);  // the paper's seven moves
  EXPECT_FALSE(out.confidence_in_view);
  EXPECT_EQ(out.miss_probability, 0.0);
  EXPECT_TRUE(out.confidence_by_height.points.empty());  // Eq. zeta
  EXPECT_FALSE(out.inspect_from_above);
  EXPECT_EQ(out.inspection_spread, 0.0);  // the footprint prior
  EXPECT_EQ(out.clearance, 0.0);
}

TEST(PlannerPreset, RevisedTakesTheDetectorsThresholdAndOutbidsHovering) {
  const abt::sar::Scenario trial = abt::sar::default_scenario();
  const SearchSettings& paper = trial.settings;
  const SearchSettings rgb =
      preset_settings(trial, DetectorProfile::builtin("rgb"), PlannerPreset::revised);
  const SearchSettings thermal =
      preset_settings(trial, DetectorProfile::builtin("thermal"), PlannerPreset::revised);
  EXPECT_EQ(rgb.threshold, 0.6);
  EXPECT_EQ(thermal.threshold, 0.5);
  // Hovering low over a detected victim earns at most 2 r_dtc = 50 a step,
  // 50 / (1 - 0.95) = 1000 for ever: r_conf is raised to that.
  EXPECT_NEAR(rgb.reward.confirmation, 1000.0, 1e-9);
  // The sweep flies the survey's 2 m/s for a 4 s step.
  EXPECT_DOUBLE_EQ(rgb.sweep_step, 8.0);
  // The share of the frames that looked at the victim; the detector's miss.
  EXPECT_TRUE(rgb.confidence_in_view);
  EXPECT_EQ(rgb.miss_probability, DetectorProfile::builtin("rgb").miss_probability);
  EXPECT_EQ(thermal.miss_probability, DetectorProfile::builtin("thermal").miss_probability);
  EXPECT_GT(rgb.miss_probability, 0.0);
  // The planner predicts the confidence its payload gives, by height.
  EXPECT_EQ(rgb.confidence_by_height.points,
            DetectorProfile::builtin("rgb").planner_confidence.points);
  EXPECT_EQ(thermal.confidence_by_height.points,
            DetectorProfile::builtin("thermal").planner_confidence.points);
  EXPECT_FALSE(rgb.confidence_by_height.points.empty());
  // An inspection starts above its detection, with a prior about it.
  EXPECT_TRUE(rgb.inspect_from_above);
  EXPECT_EQ(rgb.inspection_spread, 1.0);
  // A metre's clearance from obstacles, or the scenario's if larger.
  EXPECT_EQ(rgb.clearance, 1.0);
  abt::sar::Scenario wary = abt::sar::default_scenario();
  wary.settings.clearance = 2.5;
  EXPECT_EQ(preset_settings(wary, DetectorProfile::builtin("rgb"), PlannerPreset::revised).clearance,
            2.5);
  // Nothing else moves.
  SearchSettings same = rgb;
  same.threshold = paper.threshold;
  same.reward.confirmation = paper.reward.confirmation;
  same.sweep_step = paper.sweep_step;
  EXPECT_EQ(same.z_min, paper.z_min);
  EXPECT_EQ(same.discount, paper.discount);
  EXPECT_EQ(same.reward.detection, paper.reward.detection);
  EXPECT_EQ(same.position_noise, paper.position_noise);
}

TEST(PlannerPreset, RevisedBoundIsTheHorizonsWithoutDiscountAndKeepsALargerBonus) {
  abt::sar::Scenario undiscounted = abt::sar::default_scenario();
  undiscounted.settings.discount = 1.0;  // 600 s in 4 s steps: 150 steps of at most 50
  EXPECT_NEAR(preset_settings(undiscounted, DetectorProfile::builtin("rgb"), PlannerPreset::revised)
                  .reward.confirmation,
              7500.0, 1e-9);
  abt::sar::Scenario generous = abt::sar::default_scenario();
  generous.settings.reward.confirmation = 5000.0;
  EXPECT_EQ(preset_settings(generous, DetectorProfile::builtin("rgb"), PlannerPreset::revised)
                .reward.confirmation,
            5000.0);
}

TEST(PlannerPreset, RevisedRefusesAThresholdAtOrBelowZetaMin) {
  DetectorProfile weak = DetectorProfile::builtin("rgb");
  weak.confirmation_threshold = 0.1;
  EXPECT_EQ(error_of([&] {
              (void)preset_settings(abt::sar::default_scenario(), weak, PlannerPreset::revised);
            }),
            "detector rgb-mobilenet-ssd: confirmation_threshold (0.1) must be above the "
            "planner's zeta_min (0.1), the least share of frames that is a detection at all");
  // The paper's preset does not read it.
  EXPECT_EQ(preset_settings(abt::sar::default_scenario(), weak, PlannerPreset::paper)
                .threshold,
            0.85);
}

TEST(PlannerPreset, NamesReadAndUnknownOnesAreRefused) {
  EXPECT_EQ(abt::sar::parse_planner_preset("paper", "x"), PlannerPreset::paper);
  EXPECT_EQ(abt::sar::parse_planner_preset("revised", "x"), PlannerPreset::revised);
  EXPECT_EQ(abt::sar::to_string(PlannerPreset::paper), "paper");
  EXPECT_EQ(abt::sar::to_string(PlannerPreset::revised), "revised");
  EXPECT_EQ(error_of([] { (void)abt::sar::parse_planner_preset("Paper", "--preset"); }),
            "--preset: unknown planner preset 'Paper' (known: revised, paper)");
}

TEST(PlannerPreset, OnboardConfigurationsChooseIt) {
  // Omitted: revised, for the configuration's detector.
  const abt::sar::OnboardConfig plain = abt::sar::parse_onboard_config("detector: thermal\n", "a");
  EXPECT_EQ(plain.preset, PlannerPreset::revised);
  EXPECT_EQ(plain.scenario.settings.threshold, 0.5);
  EXPECT_EQ(abt::sar::default_onboard_config().scenario.settings.threshold, 0.6);
  const abt::sar::OnboardConfig paper =
      abt::sar::parse_onboard_config("detector: thermal\npreset: paper\n", "a");
  EXPECT_EQ(paper.preset, PlannerPreset::paper);
  EXPECT_EQ(paper.scenario.settings.threshold, 0.85);
  EXPECT_EQ(paper.scenario.settings.reward.confirmation, 50.0);
  EXPECT_EQ(error_of([] { (void)abt::sar::parse_onboard_config("preset: best\n", "node.yaml"); }),
            "node.yaml:1:9: preset: unknown planner preset 'best' (known: "
            "revised, paper)");
}

TEST(PlannerPreset, ShippedPaperConfigurationIsThePapers) {
  const abt::sar::OnboardConfig config =
      abt::sar::load_onboard_config(std::string(ABT_SAR_FLIGHT_DIR) + "/onboard/paper_hybrid.yaml");
  EXPECT_EQ(config.preset, PlannerPreset::paper);
  EXPECT_EQ(config.scenario.settings.threshold, 0.85);
}

}  // namespace
