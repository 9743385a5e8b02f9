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
///
/// With a schedule of model changes (a changeable model, `abt/change.hpp`),
/// the changes of step t happen at the start of step t, before planning: the
/// world's model changes (a true state the change deletes goes where the
/// model's `relocate` sends it), and the solver's tree is repaired or rebuilt.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <ctime>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "abt/budget.hpp"
#include "abt/change.hpp"
#include "abt/errors.hpp"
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

/// The enumerator's name ("invalid" for other values), as for the solver's
/// status enums.
[[nodiscard]] constexpr std::string_view to_string(EpisodeEnd end) {
  switch (end) {
    case EpisodeEnd::terminal: return "terminal";
    case EpisodeEnd::max_steps: return "max_steps";
    case EpisodeEnd::depleted: return "depleted";
    case EpisodeEnd::no_action: return "no_action";
  }
  return "invalid";
}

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

/// Model changes that happen at the start of step `step` (counted from 0).
template <class Change>
struct ScheduledChange {
  std::size_t step = 0;
  std::vector<Change> changes;
};

/// What the changes of one step cost the solver.
struct ChangeRecord {
  std::size_t step = 0;
  double wall_seconds = 0.0;  ///< apply_changes, wall clock
  double cpu_seconds = 0.0;   ///< apply_changes, process CPU time
  ChangeResult result;
  bool true_state_moved = false;  ///< the change deleted the world's state, which was relocated
};

struct EpisodeResult {
  double discounted_return = 0.0;
  double undiscounted_return = 0.0;
  std::size_t steps = 0;
  EpisodeEnd end = EpisodeEnd::max_steps;
  std::vector<StepRecord> records;
  std::vector<ChangeRecord> changes;  ///< one per step that had changes, in order
};

namespace detail {
inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}
inline double cpu_seconds_since(std::clock_t start) {
  return static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
}

/// The loop of run_episode; `before_step(step, solver, model, state, world,
/// result)` runs at the start of each step, before the terminal test.
template <class Model, class BeforeStep>
EpisodeResult run_episode_loop(Model& model, SolverOptions options, const RunOptions& run,
                               std::uint64_t seed, BeforeStep&& before_step) {
  using Plain = std::remove_const_t<Model>;
  Rng world(derive_seed(seed, 0));
  options.seed = derive_seed(seed, 1);
  Solver<Plain> solver(model, options);
  const std::size_t full_depth = options.max_depth;

  EpisodeResult result;
  typename Plain::State state = model.sample_initial_state(world);
  double weight = 1.0;
  const double discount = model.discount();
  while (result.steps < run.max_steps) {
    before_step(result.steps, solver, model, state, world, result);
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
}  // namespace detail

/// Runs one episode of `model` planned by a fresh `Solver<Model>`. The world
/// uses `derive_seed(seed, 0)`, the solver `derive_seed(seed, 1)` (overriding
/// `options.seed`).
template <class Model>
EpisodeResult run_episode(const Model& model, SolverOptions options, const RunOptions& run,
                          std::uint64_t seed) {
  return detail::run_episode_loop(model, options, run, seed, [](auto&&...) {});
}

/// The same with model changes: at the start of each step that `schedule`
/// names, its changes (all the entries for that step, in order) are applied to
/// the world's copy of the model and, by `apply_changes(changes, how)`, to the
/// solver's. A world state that the changes delete is moved by the model's
/// `relocate`; a model without one then gets abt::LogicError. Throws
/// abt::InvalidArgument for a change the model rejects.
template <class Model>
EpisodeResult run_episode(const Model& model, SolverOptions options, const RunOptions& run,
                          std::uint64_t seed,
                          std::span<const ScheduledChange<typename Model::Change>> schedule,
                          ChangeHandling how = ChangeHandling::repair) {
  static_assert(check_changeable_model<Model>());
  using Change = typename Model::Change;
  Model world_model = model;
  auto before_step = [&](std::size_t step, Solver<Model>& solver, Model& world_model_now,
                         typename Model::State& state, Rng& world, EpisodeResult& result) {
    std::vector<Change> batch;
    for (const ScheduledChange<Change>& entry : schedule) {
      if (entry.step == step) batch.insert(batch.end(), entry.changes.begin(), entry.changes.end());
    }
    if (batch.empty()) return;
    Model changed = world_model_now;
    for (const Change& c : batch) changed.apply_change(c);
    ChangeRecord record;
    record.step = step;
    bool deleted = false;
    for (const Change& c : batch) deleted = deleted || has(changed.affected(c, state), Affected::deleted);
    if (deleted) {
      if constexpr (HasRelocation<Model>) {
        state = changed.relocate(state, world);
        record.true_state_moved = true;
      } else {
        detail::raise<LogicError>(
            "abt::run_episode: a change at step " + std::to_string(step) +
            " deletes the world's state, and the model has no relocate() to move it");
      }
    }
    world_model_now = std::move(changed);
    const auto wall_start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start = std::clock();
    record.result = solver.apply_changes(batch, how);
    record.wall_seconds = detail::seconds_since(wall_start);
    record.cpu_seconds = detail::cpu_seconds_since(cpu_start);
    result.changes.push_back(record);
  };
  return detail::run_episode_loop(world_model, options, run, seed, before_step);
}

}  // namespace abt
