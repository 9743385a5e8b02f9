#include "abt/models/tiger.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <vector>

namespace {

using abt::models::Tiger;
using abt::models::TigerAction;
using abt::models::TigerSide;
using abt::models::TigerState;

constexpr TigerState kLeft{TigerSide::kLeft};
constexpr TigerState kRight{TigerSide::kRight};

TEST(Tiger, RewardsFollowTheFile) {
  const Tiger tiger;
  abt::Rng rng(1);
  EXPECT_EQ(tiger.step(kLeft, TigerAction::kListen, rng).reward, -1.0);
  EXPECT_EQ(tiger.step(kRight, TigerAction::kListen, rng).reward, -1.0);
  EXPECT_EQ(tiger.step(kLeft, TigerAction::kOpenLeft, rng).reward, -100.0);
  EXPECT_EQ(tiger.step(kLeft, TigerAction::kOpenRight, rng).reward, 10.0);
  EXPECT_EQ(tiger.step(kRight, TigerAction::kOpenLeft, rng).reward, 10.0);
  EXPECT_EQ(tiger.step(kRight, TigerAction::kOpenRight, rng).reward, -100.0);
  EXPECT_EQ(tiger.discount(), 0.95);
  EXPECT_EQ(tiger.reward_range().min, -100.0);
  EXPECT_EQ(tiger.reward_range().max, 10.0);
}

TEST(Tiger, NeverEnds) {
  const Tiger tiger;
  abt::Rng rng(2);
  for (const TigerState s : {kLeft, kRight}) {
    EXPECT_FALSE(tiger.is_terminal(s));
    for (const TigerAction a : tiger.actions(s)) EXPECT_FALSE(tiger.step(s, a, rng).terminal);
  }
}

TEST(Tiger, OffersTheThreeActionsInFileOrder) {
  const Tiger tiger;
  const auto actions = tiger.actions(kLeft);
  ASSERT_EQ(actions.size(), 3U);
  EXPECT_EQ(to_string(actions[0]), "listen");
  EXPECT_EQ(to_string(actions[1]), "open-left");
  EXPECT_EQ(to_string(actions[2]), "open-right");
}

TEST(Tiger, ListenKeepsTheStateAndIsRightWithProbability085) {
  const Tiger tiger;
  abt::Rng rng(3);
  constexpr int kDraws = 200000;
  // Binomial standard error sqrt(0.85 * 0.15 / 2e5) = 0.0008; 0.005 is six of them.
  constexpr double kTolerance = 0.005;
  for (const TigerState s : {kLeft, kRight}) {
    int correct = 0;
    for (int i = 0; i < kDraws; ++i) {
      const auto result = tiger.step(s, TigerAction::kListen, rng);
      ASSERT_TRUE(result.next_state == s);
      correct += result.observation.heard == s.tiger ? 1 : 0;
    }
    EXPECT_NEAR(static_cast<double>(correct) / kDraws, 0.85, kTolerance);
  }
}

TEST(Tiger, OpeningResetsTheTigerAndObservesNoise) {
  const Tiger tiger;
  abt::Rng rng(4);
  constexpr int kDraws = 200000;
  constexpr double kTolerance = 0.005;  // six standard errors of a fair coin
  for (const TigerAction a : {TigerAction::kOpenLeft, TigerAction::kOpenRight}) {
    int next_left = 0;
    int heard_left = 0;
    int heard_left_given_next_left = 0;
    for (int i = 0; i < kDraws; ++i) {
      const auto result = tiger.step(kLeft, a, rng);
      const bool is_left = result.next_state.tiger == TigerSide::kLeft;
      const bool heard = result.observation.heard == TigerSide::kLeft;
      next_left += is_left ? 1 : 0;
      heard_left += heard ? 1 : 0;
      heard_left_given_next_left += (is_left && heard) ? 1 : 0;
    }
    EXPECT_NEAR(static_cast<double>(next_left) / kDraws, 0.5, kTolerance);
    EXPECT_NEAR(static_cast<double>(heard_left) / kDraws, 0.5, kTolerance);
    // Independent of the new state: P(left and heard left) = 1/4.
    EXPECT_NEAR(static_cast<double>(heard_left_given_next_left) / kDraws, 0.25, kTolerance);
  }
}

TEST(Tiger, InitialStateIsUniform) {
  const Tiger tiger;
  abt::Rng rng(5);
  constexpr int kDraws = 100000;
  int left = 0;
  for (int i = 0; i < kDraws; ++i) left += tiger.sample_initial_state(rng) == kLeft ? 1 : 0;
  EXPECT_NEAR(static_cast<double>(left) / kDraws, 0.5, 0.01);
}

/// V*(b0) by value iteration on a uniform grid over P(tiger left), with linear
/// interpolation: an independent method (it knows nothing of the log-odds
/// lattice the model uses), accurate to the grid's interpolation error.
double grid_value_of_uniform_belief() {
  constexpr int kPoints = 4001;
  constexpr double kGamma = 0.95;
  std::vector<double> value(kPoints, 0.0);
  std::vector<double> next(kPoints, 0.0);
  const auto at = [&](double p) {
    const double x = p * (kPoints - 1);
    const int i = std::min(static_cast<int>(x), kPoints - 2);
    const double w = x - i;
    return (1.0 - w) * value[static_cast<std::size_t>(i)] +
           w * value[static_cast<std::size_t>(i + 1)];
  };
  for (int sweep = 0; sweep < 800; ++sweep) {
    const double reset = kGamma * at(0.5);
    for (int i = 0; i < kPoints; ++i) {
      const double p = static_cast<double>(i) / (kPoints - 1);
      const double hear_left = 0.85 * p + 0.15 * (1.0 - p);
      const double p_after_left = 0.85 * p / hear_left;
      const double p_after_right = 0.15 * p / (1.0 - hear_left);
      const double listen =
          -1.0 + kGamma * (hear_left * at(p_after_left) + (1.0 - hear_left) * at(p_after_right));
      const double open_left = -100.0 * p + 10.0 * (1.0 - p) + reset;
      const double open_right = 10.0 * p - 100.0 * (1.0 - p) + reset;
      next[static_cast<std::size_t>(i)] = std::max({listen, open_left, open_right});
    }
    value.swap(next);
  }
  return at(0.5);
}

TEST(Tiger, OptimalInitialValueMatchesAnIndependentSolution) {
  const Tiger tiger;
  // 19.37 is the optimum usually reported for tiger.95.
  EXPECT_NEAR(tiger.optimal_initial_value(), 19.3714, 1e-4);
  EXPECT_NEAR(tiger.optimal_initial_value(), grid_value_of_uniform_belief(), 1e-2);
}

TEST(Tiger, HeuristicIsTheValueWithTheTigerRevealed) {
  const Tiger tiger;
  // Told the tiger's side at every step, the agent opens the safe door every
  // time: 10 + 0.95 * 10 + ... = 10 / 0.05.
  const double expected = 200.0;  // up to rounding: 10 / (1 - 0.95) in doubles
  EXPECT_NEAR(tiger.heuristic_value(kLeft), expected, 1e-9);
  EXPECT_NEAR(tiger.heuristic_value(kRight), expected, 1e-9);
  // An upper bound on V*(b0): knowing the state can only help.
  EXPECT_GT(expected, tiger.optimal_initial_value());
}

}  // namespace
