#include "abt/random.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

namespace {

TEST(Random, Uniform01StaysInUnitInterval) {
  abt::Rng rng(7);
  for (int i = 0; i < 100000; ++i) {
    const double u = abt::uniform01(rng);
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
}

TEST(Random, UniformIndexIsUniformAndInRange) {
  abt::Rng rng(11);
  constexpr int kBins = 7;
  constexpr int kDraws = 700000;
  std::array<int, kBins> counts{};
  for (int i = 0; i < kDraws; ++i) {
    const auto k = abt::uniform_index(rng, kBins);
    ASSERT_LT(k, static_cast<std::uint64_t>(kBins));
    ++counts[k];
  }
  // Chi-square with 6 degrees of freedom: 22.46 is the 0.999 quantile.
  double chi2 = 0.0;
  const double expected = static_cast<double>(kDraws) / kBins;
  for (int c : counts) chi2 += (c - expected) * (c - expected) / expected;
  EXPECT_LT(chi2, 22.46);
}

TEST(Random, SequencesAreBitExactAcrossPlatforms) {
  // mt19937_64's 10000th output is fixed by the C++ standard; our
  // distributions are built only from engine outputs, so they are fixed too.
  abt::Rng rng;
  rng.discard(9999);
  EXPECT_EQ(rng(), 9981545732273789042ULL);
  abt::Rng a(5), b(5);
  for (int i = 0; i < 1000; ++i) {
    ASSERT_EQ(abt::uniform_index(a, 1000003), abt::uniform_index(b, 1000003));
  }
}

TEST(Random, BernoulliMatchesItsProbability) {
  abt::Rng rng(3);
  int hits = 0;
  constexpr int kDraws = 200000;
  for (int i = 0; i < kDraws; ++i) hits += abt::bernoulli(rng, 0.85);
  // Standard error sqrt(0.85 * 0.15 / n) = 0.0008; allow 5 of them.
  EXPECT_NEAR(static_cast<double>(hits) / kDraws, 0.85, 0.004);
  EXPECT_FALSE(abt::bernoulli(rng, 0.0));
  EXPECT_TRUE(abt::bernoulli(rng, 1.0));
}

TEST(Random, StandardNormalHasUnitMoments) {
  abt::Rng rng(13);
  double sum = 0.0, sum2 = 0.0;
  constexpr int kDraws = 200000;
  for (int i = 0; i < kDraws; ++i) {
    const double x = abt::standard_normal(rng);
    sum += x;
    sum2 += x * x;
  }
  EXPECT_NEAR(sum / kDraws, 0.0, 0.012);
  EXPECT_NEAR(sum2 / kDraws, 1.0, 0.015);
}

TEST(Random, DerivedSeedsDifferPerIndexAndAreStable) {
  EXPECT_NE(abt::derive_seed(1, 0), abt::derive_seed(1, 1));
  EXPECT_NE(abt::derive_seed(1, 0), abt::derive_seed(2, 0));
  static_assert(abt::derive_seed(1, 0) == abt::derive_seed(1, 0));
}

}  // namespace
