// The confidence model: the paper's Eq. zeta in both readings, checked against
// the formula by hand and against the paper's measured data points, and the
// measured confidence of Eq. det-conf.
#include "abt/sar/confidence.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "abt/errors.hpp"
#include "sar/sar_test_support.hpp"

namespace {

using abt::sar::ConfidenceModel;
using abt::sar::ConfidenceReading;
using abt::sar::HeightCurve;

// Fig. rgb_confidence: 19.51 % at 16 m, 90.0 % at 10 m (directly above the
// victim, so the Manhattan distance is the altitude). Fig.
// thermal_confidence: 31.75 % rising to 83.33 %.
constexpr double kRgbAt16 = 0.1951;
constexpr double kRgbAt10 = 0.900;

TEST(Confidence, DecreasingReadingByHand) {
  const ConfidenceModel model;  // the paper's constants, decreasing by default
  EXPECT_EQ(model.reading, ConfidenceReading::decreasing);
  EXPECT_DOUBLE_EQ(model(16.0), 0.10);                       // zeta_min at z_max
  EXPECT_DOUBLE_EQ(model(10.0), 0.10 + 0.90 * 6.0 / 10.75);  // 0.6023
  EXPECT_DOUBLE_EQ(model(5.25), 1.0);                        // 1 at z_min
  EXPECT_DOUBLE_EQ(model(2.0), 1.0);                         // clamped
  EXPECT_DOUBLE_EQ(model(40.0), 0.10);                       // clamped
}

TEST(Confidence, LiteralReadingByHand) {
  ConfidenceModel model;
  model.reading = ConfidenceReading::literal;
  EXPECT_DOUBLE_EQ(model(16.0), 0.9 * (16.0 - 5.25 + 0.10) / 10.75);  // 0.9084
  EXPECT_DOUBLE_EQ(model(10.0), 0.9 * (10.0 - 5.25 + 0.10) / 10.75);  // 0.4060
  EXPECT_DOUBLE_EQ(model(30.0), 1.0);                                 // clamped
  EXPECT_DOUBLE_EQ(model(0.0), 0.0);
}

TEST(Confidence, DecreasingReadingRisesTowardsTheVictimAsThePapersData) {
  const ConfidenceModel model;
  // The data rise by 0.70 from 16 m to 10 m; the decreasing reading rises too,
  // from zeta_min, and stays below the data (0.10 vs 0.195, 0.60 vs 0.90):
  // the paper's constants make it a cautious model of this detector.
  EXPECT_LT(model(16.0), model(10.0));
  EXPECT_NEAR(model(16.0), kRgbAt16, 0.1);
  EXPECT_LE(model(16.0), kRgbAt16);
  EXPECT_LE(model(10.0), kRgbAt10);
  EXPECT_GT(model(10.0) - model(16.0), 0.4);
  // Confirmation (zeta = 0.85) is reached only below the data's 10 m.
  EXPECT_LT(model(10.0), 0.85);
  EXPECT_GE(model(7.0), 0.85);
}

TEST(Confidence, LiteralReadingContradictsThePapersData) {
  ConfidenceModel model;
  model.reading = ConfidenceReading::literal;
  // As printed, confidence falls from 16 m to 10 m where the data rise.
  EXPECT_GT(model(16.0), model(10.0));
  EXPECT_GT(model(16.0), kRgbAt16 + 0.5);
  EXPECT_LT(model(10.0), kRgbAt10 - 0.4);
}

TEST(Confidence, ParsesReadings) {
  EXPECT_EQ(abt::sar::parse_confidence_reading("literal", "x"), ConfidenceReading::literal);
  EXPECT_EQ(abt::sar::parse_confidence_reading("decreasing", "x"), ConfidenceReading::decreasing);
  EXPECT_EQ(abt::sar::to_string(ConfidenceReading::literal), "literal");
  try {
    (void)abt::sar::parse_confidence_reading("growing", "a.yaml: planner.confidence_reading");
    FAIL();
  } catch (const abt::InvalidArgument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("a.yaml: planner.confidence_reading"), std::string::npos) << what;
    EXPECT_NE(what.find("growing"), std::string::npos) << what;
  }
}

TEST(Confidence, ValidateRejectsBadConstants) {
  ConfidenceModel model;
  model.zeta_min = 1.0;
  EXPECT_THROW(model.validate(), abt::InvalidArgument);
  model = {};
  model.z_min = 16.0;
  EXPECT_THROW(model.validate(), abt::InvalidArgument);
  EXPECT_NO_THROW(ConfidenceModel{}.validate());
}

TEST(HeightCurve, InterpolatesAndClamps) {
  const HeightCurve curve{{{5.0, 1.0}, {10.0, 0.5}, {20.0, 0.0}}};
  EXPECT_EQ(curve(0.0), 1.0);
  EXPECT_EQ(curve(5.0), 1.0);
  EXPECT_DOUBLE_EQ(curve(7.5), 0.75);
  EXPECT_EQ(curve(10.0), 0.5);
  EXPECT_DOUBLE_EQ(curve(12.5), 0.375);
  EXPECT_EQ(curve(20.0), 0.0);
  EXPECT_EQ(curve(100.0), 0.0);
  const HeightCurve single{{{3.0, 0.2}}};
  EXPECT_EQ(single(50.0), 0.2);
  EXPECT_EQ(single(1.0), 0.2);
  EXPECT_EQ(HeightCurve()(10.0), 0.0);
}

TEST(Confidence, ACurveByHeightReplacesEqZeta) {
  ConfidenceModel model;
  EXPECT_DOUBLE_EQ(model.predict(1.5, 10.0), model(11.5));  // Eq. zeta: the Manhattan sum
  model.by_height = HeightCurve{{{10.0, 0.7}, {16.0, 0.3}}};
  EXPECT_DOUBLE_EQ(model.predict(0.0, 13.0), 0.5);
  EXPECT_DOUBLE_EQ(model.predict(2.5, 13.0), 0.5);  // the offset does not count
  EXPECT_DOUBLE_EQ(model.predict(0.0, 6.0), 0.7);   // clamped at the curve's ends
  model.reading = ConfidenceReading::literal;       // unused with a curve
  EXPECT_DOUBLE_EQ(model.predict(0.0, 16.0), 0.3);
  EXPECT_NO_THROW(model.validate());
}

TEST(Confidence, ValidateRejectsABadCurve) {
  ConfidenceModel model;
  model.by_height = HeightCurve{{{10.0, 0.7}, {8.0, 0.3}}};
  EXPECT_EQ(abt::sar::test::error_of([&] { model.validate("planner"); }),
            "planner.by_height[1]: heights must be finite, non-negative and increasing, got 8");
  model.by_height = HeightCurve{{{10.0, 1.2}}};
  EXPECT_EQ(abt::sar::test::error_of([&] { model.validate("planner"); }),
            "planner.by_height[0]: the confidence must be in [0, 1], got 1.2");
  model.by_height = HeightCurve{{{std::nan(""), 0.5}}};
  EXPECT_THROW(model.validate(), abt::InvalidArgument);
}

TEST(MeasuredConfidence, IsTheShareOfPositiveFrames) {
  EXPECT_DOUBLE_EQ(abt::sar::measured_confidence(0, 10), 0.0);
  EXPECT_DOUBLE_EQ(abt::sar::measured_confidence(9, 10), 0.9);
  EXPECT_DOUBLE_EQ(abt::sar::measured_confidence(3, 3), 1.0);
  EXPECT_THROW((void)abt::sar::measured_confidence(0, 0), abt::InvalidArgument);
  EXPECT_THROW((void)abt::sar::measured_confidence(4, 3), abt::InvalidArgument);
}

}  // namespace
