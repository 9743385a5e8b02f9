// The solver against the exact optimal Tiger policy.
//
// The oracle here is computed independently of the model's own value
// iteration: plain value iteration over a grid of 2001 beliefs with linear
// interpolation. Its policy is the textbook one (listen until the counts of
// "heard left" and "heard right" differ by two, then open the other door), and
// the solver, planning from the belief each history leads to, must choose the
// same action.

#include <gtest/gtest.h>

#include <abt/abt.hpp>
#include <abt/models/tiger.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace {

using abt::models::Tiger;
using abt::models::TigerAction;
using abt::models::TigerObservation;
using abt::models::TigerSide;

/// Optimal actions by value iteration on a belief grid: p = P(tiger left).
class GridOracle {
 public:
  GridOracle() : value_(kPoints, 0.0) {
    std::vector<double> next(kPoints);
    for (int sweep = 0; sweep < 1500; ++sweep) {
      for (int i = 0; i < kPoints; ++i) next[i] = best(p_of(i)).second;
      value_.swap(next);
    }
  }

  TigerAction action(double p) const { return best(p).first; }

 private:
  static constexpr int kPoints = 2001;
  static constexpr double kGamma = 0.95;
  static constexpr double kAccuracy = 0.85;

  static double p_of(int i) { return static_cast<double>(i) / (kPoints - 1); }

  double interpolate(double p) const {
    const double x = p * (kPoints - 1);
    const int i = std::min(static_cast<int>(x), kPoints - 2);
    const double t = x - i;
    return (1 - t) * value_[i] + t * value_[i + 1];
  }

  std::pair<TigerAction, double> best(double p) const {
    const double reset = kGamma * interpolate(0.5);
    const double open_left = p * -100 + (1 - p) * 10 + reset;
    const double open_right = p * 10 + (1 - p) * -100 + reset;
    const double hear_left = kAccuracy * p + (1 - kAccuracy) * (1 - p);
    const double p_after_left = kAccuracy * p / hear_left;
    const double p_after_right = (1 - kAccuracy) * p / (1 - hear_left);
    const double listen = -1 + kGamma * (hear_left * interpolate(p_after_left) +
                                         (1 - hear_left) * interpolate(p_after_right));
    if (listen >= open_left && listen >= open_right) return {TigerAction::kListen, listen};
    if (open_left > open_right) return {TigerAction::kOpenLeft, open_left};
    return {TigerAction::kOpenRight, open_right};
  }

  std::vector<double> value_;
};

double belief_after(const std::string& heard) {
  double p = 0.5;
  for (char c : heard) {
    const double like_left = c == 'L' ? 0.85 : 0.15;
    p = like_left * p / (like_left * p + (1 - like_left) * (1 - p));
  }
  return p;
}

TEST(TigerOracle, GridOracleIsTheTextbookPolicy) {
  // Guards the oracle itself: the known optimal policy of tiger.95.
  const GridOracle oracle;
  EXPECT_EQ(oracle.action(belief_after("")), TigerAction::kListen);
  EXPECT_EQ(oracle.action(belief_after("L")), TigerAction::kListen);
  EXPECT_EQ(oracle.action(belief_after("LL")), TigerAction::kOpenRight);
  EXPECT_EQ(oracle.action(belief_after("RR")), TigerAction::kOpenLeft);
  EXPECT_EQ(oracle.action(belief_after("LR")), TigerAction::kListen);
}

TEST(TigerOracle, SolverActsOptimallyAlongListeningHistories) {
  // Enough for the tree to correct the loose heuristic (200, the value with the
  // tiger revealed for good) at the depth where opening pays.
  constexpr std::size_t kEpisodes = 50000;
  const GridOracle oracle;
  const Tiger model;
  for (const std::string history : {"", "L", "R", "LL", "RR", "LR", "RL", "LLR", "RRL", "LRL"}) {
    abt::SolverOptions options;
    options.exploration = 100.0;
    options.seed = 17;
    abt::Solver<Tiger> solver(model, options);
    solver.improve(abt::Budget::episodes(kEpisodes));
    for (char c : history) {
      const TigerObservation heard{c == 'L' ? TigerSide::kLeft : TigerSide::kRight};
      ASSERT_NE(solver.update(TigerAction::kListen, heard).status, abt::UpdateStatus::depleted);
      solver.improve(abt::Budget::episodes(kEpisodes));
    }
    const auto expected = oracle.action(belief_after(history));
    ASSERT_TRUE(solver.best_action().has_value());
    EXPECT_EQ(*solver.best_action(), expected)
        << "after hearing \"" << history << "\" the solver chose "
        << abt::models::to_string(*solver.best_action()) << ", the optimal action is "
        << abt::models::to_string(expected);
  }
}

}  // namespace
