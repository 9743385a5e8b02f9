#include "abt/simulate.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "toy_models.hpp"

namespace {

TEST(RunEpisode, AccumulatesDiscountedAndUndiscountedReturns) {
  abt::testing::Corridor model;  // reward 1 for action 0, never terminal
  abt::RunOptions run;
  run.max_steps = 5;
  run.budget = abt::Budget::episodes(300);
  const auto result = abt::run_episode(model, abt::SolverOptions{}, run, 1);
  EXPECT_EQ(result.steps, 5u);
  EXPECT_EQ(result.end, abt::EpisodeEnd::max_steps);
  EXPECT_DOUBLE_EQ(result.undiscounted_return, 5.0);
  EXPECT_NEAR(result.discounted_return, (1 - std::pow(0.9, 5)) / (1 - 0.9), 1e-12);
  ASSERT_EQ(result.records.size(), 5u);
  for (const auto& r : result.records) {
    EXPECT_EQ(r.episodes, 300u);
    EXPECT_GT(r.tree.belief_nodes, 0u);
  }
}

TEST(RunEpisode, StopsAtATerminalState) {
  abt::testing::Coin model;
  abt::RunOptions run;
  run.max_steps = 50;
  run.budget = abt::Budget::episodes(2000);
  const auto result = abt::run_episode(model, abt::SolverOptions{}, run, 3);
  EXPECT_EQ(result.end, abt::EpisodeEnd::terminal);
  EXPECT_LT(result.steps, 50u);
}

TEST(RunEpisode, IsReproducibleFromItsSeed) {
  abt::testing::Coin model;
  abt::RunOptions run;
  run.budget = abt::Budget::episodes(500);
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const auto a = abt::run_episode(model, abt::SolverOptions{}, run, seed);
    const auto b = abt::run_episode(model, abt::SolverOptions{}, run, seed);
    EXPECT_EQ(a.discounted_return, b.discounted_return);
    EXPECT_EQ(a.steps, b.steps);
  }
}

TEST(RunEpisode, HorizonFromStartShrinksTheDepthLimit) {
  abt::testing::SingleActionCorridor model;
  abt::SolverOptions options;
  options.max_depth = 4;
  abt::RunOptions run;
  run.max_steps = 3;
  run.horizon_from_start = true;
  run.budget = abt::Budget::episodes(50);
  const auto result = abt::run_episode(model, options, run, 4);
  ASSERT_EQ(result.records.size(), 3u);
  // With one action the tree is a path as deep as the depth limit allows:
  // 4, then 3, then 2 steps below the root (plus the root itself).
  EXPECT_EQ(result.records[0].tree.belief_nodes, 5u);
  EXPECT_EQ(result.records[1].tree.belief_nodes, 4u);
  EXPECT_EQ(result.records[2].tree.belief_nodes, 3u);
}

}  // namespace
