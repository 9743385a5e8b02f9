#pragma once
/// The classic-models half of the package checks: the Tiger problem from
/// abt::classic, planned with abt::Solver. From the uniform belief, opening a
/// door is worth -45 and listening is optimal, so listening is what a working
/// planner with these headers must choose.

#include <cstdio>
#include <optional>

#include "abt/abt.hpp"
#include "abt/models/tiger.hpp"

namespace classic_check {

inline int run_tiger_check() {
  using abt::models::Tiger;
  using abt::models::TigerAction;
  const Tiger model;
  abt::SolverOptions options;
  options.seed = 1;
  // In reward units: the span of Tiger's rewards.
  const abt::RewardRange range = model.reward_range();
  options.exploration = range.max - range.min;
  abt::Solver<Tiger> solver(model, options);
  solver.improve(abt::Budget::episodes(500));
  const std::optional<TigerAction> action = solver.best_action();
  if (!action) {
    std::puts("tiger: no best action after 500 episodes");
    return 1;
  }
  std::printf("tiger: first action %d\n", static_cast<int>(*action));
  if (*action != TigerAction::kListen) {
    std::puts("tiger: expected listen from the uniform belief");
    return 1;
  }
  return 0;
}

}  // namespace classic_check
