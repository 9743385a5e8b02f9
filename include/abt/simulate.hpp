#pragma once
/// A simulation loop: the model plays the world, the solver plans in it.
///
/// `run_episode` draws a true state from the initial belief, and at every step
/// plans with the given budget, executes the best action in the simulated
/// world, and updates the solver with the observation the world returned. The
/// world and the solver draw from separate streams derived from one seed, so a
/// run is reproducible and the world does not depend on how much the solver
/// planned. Times are measured here for reporting only; planning itself stops
/// on the budget.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <ctime>
#include <vector>

#include "abt/budget.hpp"
#include "abt/model.hpp"
#include "abt/random.hpp"
#include "abt/solver.hpp"

namespace abt {

struct RunOptions {
  std::size_t max_steps = 90;  ///< the episode ends after this many steps
  Budget budget = Budget::episodes(1000);  ///< planning allowed before each step
  /// When true, the depth limit is a horizon counted from the initial belief:
  /// at step t the solver plans max_depth - t steps ahead (TAPIR's Tag setting).
  bool horizon_from_start = false;
};

/// How an episode ended.
enum class EpisodeEnd {
  terminal,   ///< the world reached a terminal state
  max_steps,  ///< the step limit was reached
  depleted,   ///< the solver lost every particle consistent with the history
  no_action,  ///< the solver had no action to offer (no episode fitted the budget)
};

/// What happened at one step of an episode.
struct StepRecord {
  double reward = 0.0;
  std::size_t episodes = 0;       ///< planning episodes before the action
  std::size_t model_steps = 0;    ///< model steps those episodes simulated
  double plan_wall_seconds = 0.0;  ///< improve() alone, wall clock
  double plan_cpu_seconds = 0.0;   ///< improve() alone, process CPU time
  double wall_seconds = 0.0;       ///< improve() and update(), wall clock
  double cpu_seconds = 0.0;        ///< improve() and update(), process CPU time
  TreeStats tree;                 ///< the tree after planning, before the update
  UpdateStatus update = UpdateStatus::ok;
};

struct EpisodeResult {
  double discounted_return = 0.0;
  double undiscounted_return = 0.0;
  std::size_t steps = 0;
  EpisodeEnd end = EpisodeEnd::max_steps;
  std::vector<StepRecord> records;
};

namespace detail {
inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}
inline double cpu_seconds_since(std::clock_t start) {
  return static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
}
}  // namespace detail

/// Runs one episode of `model` planned by a fresh `Solver<Model>`. The world
/// uses `derive_seed(seed, 0)`, the solver `derive_seed(seed, 1)` (overriding
/// `options.seed`).
template <class Model>
EpisodeResult run_episode(const Model& model, SolverOptions options, const RunOptions& run,
                          std::uint64_t seed) {
  Rng world(derive_seed(seed, 0));
  options.seed = derive_seed(seed, 1);
  Solver<Model> solver(model, options);
  const std::size_t full_depth = options.max_depth;

  EpisodeResult result;
  typename Model::State state = model.sample_initial_state(world);
  double weight = 1.0;
  const double discount = model.discount();
  while (result.steps < run.max_steps) {
    if (model.is_terminal(state)) {
      result.end = EpisodeEnd::terminal;
      return result;
    }
    if (run.horizon_from_start) {
      solver.set_max_depth(full_depth > result.steps ? full_depth - result.steps : 1);
    }
    StepRecord record;
    const auto wall_start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start = std::clock();
    const ImproveResult planned = solver.improve(run.budget);
    record.episodes = planned.episodes;
    record.model_steps = planned.model_steps;
    record.plan_wall_seconds = detail::seconds_since(wall_start);
    record.plan_cpu_seconds = detail::cpu_seconds_since(cpu_start);
    record.tree = solver.stats();
    const auto action = solver.best_action();
    if (!action) {
      result.end = EpisodeEnd::no_action;
      return result;
    }
    auto st = model.step(state, *action, world);
    record.update = solver.update(*action, st.observation).status;
    record.wall_seconds = detail::seconds_since(wall_start);
    record.cpu_seconds = detail::cpu_seconds_since(cpu_start);
    record.reward = st.reward;

    result.discounted_return += weight * st.reward;
    result.undiscounted_return += st.reward;
    weight *= discount;
    ++result.steps;
    result.records.push_back(record);
    state = std::move(st.next_state);
    if (st.terminal) {
      result.end = EpisodeEnd::terminal;
      return result;
    }
    if (record.update == UpdateStatus::depleted) {
      result.end = EpisodeEnd::depleted;
      return result;
    }
  }
  result.end = EpisodeEnd::max_steps;
  return result;
}

}  // namespace abt
