#include "abt_bench/stats.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

using abt::bench::mean;
using abt::bench::standard_error;
using abt::bench::summarize;

TEST(BenchStats, MeanAndStandardErrorOfASample) {
  const std::vector<double> v{1.0, 2.0, 3.0, 4.0};
  EXPECT_DOUBLE_EQ(mean(v), 2.5);
  // Sample variance (n - 1): (2.25 + 0.25 + 0.25 + 2.25) / 3 = 5/3.
  EXPECT_NEAR(standard_error(v), std::sqrt(5.0 / 3.0) / 2.0, 1e-12);
  const auto s = summarize(v);
  EXPECT_EQ(s.count, 4u);
  EXPECT_NEAR(s.stddev, std::sqrt(5.0 / 3.0), 1e-12);
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
}

TEST(BenchStats, EmptySampleIsNaN) {
  const auto s = summarize({});
  EXPECT_EQ(s.count, 0u);
  EXPECT_TRUE(std::isnan(s.mean));
  EXPECT_TRUE(std::isnan(s.standard_error));
  EXPECT_TRUE(std::isnan(s.min));
}

TEST(BenchStats, OneValueHasAMeanButNoStandardError) {
  const std::vector<double> v{-6.5};
  const auto s = summarize(v);
  EXPECT_DOUBLE_EQ(s.mean, -6.5);
  EXPECT_TRUE(std::isnan(s.stddev));
  EXPECT_TRUE(std::isnan(s.standard_error));
}

TEST(BenchStats, ConstantSampleHasZeroStandardError) {
  const std::vector<double> v(10, 3.25);
  EXPECT_DOUBLE_EQ(standard_error(v), 0.0);
}

TEST(BenchStats, StaysAccurateFarFromZero) {
  // A one-pass sum of squares would lose these digits.
  const std::vector<double> v{1e9 + 1.0, 1e9 + 2.0, 1e9 + 3.0};
  const auto s = summarize(v);
  EXPECT_DOUBLE_EQ(s.mean, 1e9 + 2.0);
  EXPECT_NEAR(s.stddev, 1.0, 1e-9);
}

}  // namespace
