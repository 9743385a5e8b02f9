// Algorithm 1 (reward_fx) of Sandino et al. 2022, one test per branch, with
// values worked out by hand from Tab. reward_vars.
#include "abt/sar/reward.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "abt/errors.hpp"

namespace {

using abt::sar::reward;
using abt::sar::RewardConstants;
using abt::sar::RewardInputs;

/// The paper's altitude limits and threshold, the survey span of the field
/// trial (24.1 + 62.6 m), at the top altitude with nothing detected.
RewardInputs paper_inputs() {
  RewardInputs in;
  in.z_min = 5.25;
  in.z_max = 16.0;
  in.altitude = 16.0;
  in.threshold = 0.85;
  in.survey_span = 86.7;
  return in;
}

TEST(Reward, DefaultsAreThePapersTable) {
  const RewardConstants k;
  EXPECT_EQ(k.crash, -50.0);
  EXPECT_EQ(k.out_of_region, -25.0);
  EXPECT_EQ(k.detection, 25.0);
  EXPECT_EQ(k.confirmation, 50.0);
  EXPECT_EQ(k.action, -2.5);
  EXPECT_EQ(k.overlap, -5.0);
}

TEST(Reward, CrashOverridesEverything) {
  RewardInputs in = paper_inputs();
  in.crashed = true;
  in.out_of_region = true;
  in.detected = true;
  in.confidence = 1.0;
  in.action_is_down = true;
  EXPECT_DOUBLE_EQ(reward({}, in), -50.0);
}

TEST(Reward, OutOfRegionOverridesDetection) {
  RewardInputs in = paper_inputs();
  in.out_of_region = true;
  in.detected = true;
  EXPECT_DOUBLE_EQ(reward({}, in), -25.0);
}

TEST(Reward, DetectionAtTopAltitudeEarnsTheBaseReward) {
  RewardInputs in = paper_inputs();
  in.detected = true;
  in.confidence = 0.5;
  EXPECT_DOUBLE_EQ(reward({}, in), 25.0);  // 25 + 25 * (1 - 1)
}

TEST(Reward, DetectionGrowsLinearlyAsTheUavDescends) {
  RewardInputs in = paper_inputs();
  in.detected = true;
  in.altitude = 10.625;  // half way: 25 + 25 * 0.5
  EXPECT_DOUBLE_EQ(reward({}, in), 37.5);
  in.altitude = 5.25;  // 25 + 25 * 1
  EXPECT_DOUBLE_EQ(reward({}, in), 50.0);
}

TEST(Reward, ConfirmationNeedsThresholdAndDown) {
  RewardInputs in = paper_inputs();
  in.detected = true;
  in.altitude = 5.25;
  in.confidence = 0.85;  // at the threshold counts (>=)
  in.action_is_down = true;
  EXPECT_DOUBLE_EQ(reward({}, in), 100.0);  // 25 + 25 + 50
  in.action_is_down = false;
  EXPECT_DOUBLE_EQ(reward({}, in), 50.0);
  in.action_is_down = true;
  in.confidence = 0.8499;
  EXPECT_DOUBLE_EQ(reward({}, in), 50.0);
}

TEST(Reward, ExplorationAtTopAltitudeOverTheVictimCostsTheActionOnly) {
  RewardInputs in = paper_inputs();
  EXPECT_DOUBLE_EQ(reward({}, in), -2.5);  // d_v = 0: 1 - 0.5^0 = 0; eps = 0
}

TEST(Reward, ExplorationChargesLownessDistanceAndOverlap) {
  RewardInputs in = paper_inputs();
  in.altitude = 5.25;                       // - 25 * 1
  in.victim_distance = in.survey_span / 4;  // - 25 * (1 - 0.5^1) = -12.5
  in.overlap = 0.4;                         // + (-5) * 0.4 = -2
  EXPECT_DOUBLE_EQ(reward({}, in), -2.5 - 25.0 - 12.5 - 2.0);
  in.altitude = 10.625;                     // - 25 * 0.5
  in.victim_distance = in.survey_span / 2;  // - 25 * (1 - 0.25)
  in.overlap = 1.0;
  EXPECT_DOUBLE_EQ(reward({}, in), -2.5 - 12.5 - 18.75 - 5.0);
}

TEST(Reward, UsesTheGivenConstants) {
  RewardConstants k;
  k.action = -1.0;
  k.overlap = -10.0;
  RewardInputs in = paper_inputs();
  in.overlap = 0.5;
  EXPECT_DOUBLE_EQ(reward(k, in), -6.0);
  in.crashed = true;
  k.crash = -1000.0;
  EXPECT_DOUBLE_EQ(reward(k, in), -1000.0);
}

TEST(Reward, ValidateNamesTheBadField) {
  RewardConstants k;
  k.confirmation = std::numeric_limits<double>::quiet_NaN();
  try {
    k.validate("scenario.yaml: reward");
    FAIL() << "a NaN constant was accepted";
  } catch (const abt::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("scenario.yaml: reward.confirmation"), std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(RewardConstants{}.validate());
}

}  // namespace
