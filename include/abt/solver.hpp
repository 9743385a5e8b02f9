#pragma once
/// The Adaptive Belief Tree solver (Kurniawati & Yadav, ISRR 2013).
///
/// `Solver<Model>` owns three things: the belief tree (belief nodes, the action
/// nodes under each, observation edges to child beliefs), the histories (every
/// sampled episode stored entry by entry: state, action, reward, and the belief
/// node the entry reached), and the pool of distinct states the entries use.
/// A belief is represented by the entries that reach its node (its particles).
///
/// `improve(budget)` samples episodes from the current belief: each descends by
/// UCB1 (untried actions first, in random order), takes one untried action, and
/// values the new leaf with the model's heuristic or a rollout; the episode's
/// discounted returns are then added to the action nodes it passed (mean
/// backup). `best_action()` is the root action with the highest mean return.
/// `update(action, observation)` re-roots the tree at the matching child, frees
/// every node and entry that is no longer reachable (storage is rebuilt compact,
/// so memory does not grow from one step to the next), and tops the new root's
/// particles up to a minimum by rejection sampling through the model, then by
/// likelihood weighting and by the model's own particle generation where the
/// model offers them.
///
/// Storage is contiguous and addressed by 32-bit indices; the episode loop makes
/// no virtual call, and allocates only when a vector grows. Everything random
/// comes from one `abt::Rng` seeded from the options, so the same seed and the
/// same episode budget give the same tree, actions and statistics.
///
/// This header is the API; the work is done by the parts in abt/detail/: the
/// storage and re-rooting (belief_tree.hpp), the episodes (search.hpp), the
/// particle replenishment of `update` (replenish.hpp), the history repair of
/// `apply_changes` (repair.hpp), the budget's clocks (budget_clock.hpp) and a
/// debug check of the bookkeeping (consistency.hpp).

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <ranges>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "abt/budget.hpp"
#include "abt/change.hpp"
#include "abt/detail/budget_clock.hpp"
#include "abt/detail/consistency.hpp"
#include "abt/detail/format.hpp"
#include "abt/detail/repair.hpp"
#include "abt/detail/replenish.hpp"
#include "abt/detail/search.hpp"
#include "abt/errors.hpp"
#include "abt/model.hpp"

namespace abt {

template <class Model>
class Solver;

namespace detail {
/// Read access to a solver's internals for white-box tests; defined by them.
template <class Solver>
struct SolverInspector;

/// Recomputes every node's statistics from the stored episodes and checks the
/// solver's bookkeeping (the history starts, the state index, the links).
/// Throws abt::LogicError naming the first discrepancy beyond `tolerance`
/// (relative, on the sums of returns). It walks the whole tree: for tests and
/// debugging, not for the planning loop (abt/detail/consistency.hpp).
template <class Model>
void check_consistency(const Solver<Model>& solver, double tolerance = 1e-9);
}  // namespace detail

/// How a new leaf of the tree gets its first value.
enum class LeafValuation {
  automatic,  ///< the model's heuristic when it has one, else a rollout
  heuristic,  ///< the model's heuristic (a model without one is an error)
  rollout,    ///< simulate the rollout policy (the model's, or uniform random)
};

/// The enumerator's name, for logs and reports ("invalid" for a value outside
/// the enumeration). Each of the core's enums has its `to_string`: these,
/// `ChangeHandling` (abt/change.hpp) and `EpisodeEnd` (abt/simulate.hpp).
[[nodiscard]] constexpr std::string_view to_string(LeafValuation leaf) {
  switch (leaf) {
    case LeafValuation::automatic: return "automatic";
    case LeafValuation::heuristic: return "heuristic";
    case LeafValuation::rollout: return "rollout";
  }
  return "invalid";
}

struct SolverOptions {
  /// c in UCB1: mean Q + c * sqrt(ln N / n). Scale it to the reward range.
  double exploration = 1.0;
  /// Episodes stop this many steps below the current root (value 0 beyond).
  std::size_t max_depth = 90;
  /// Episodes also stop where discount^depth falls below this (0: never).
  double discount_cutoff = 0.0;
  /// update() tops the new root up to this many particles.
  std::size_t min_particles = 1000;
  /// Particles sampled from the initial belief when the solver starts.
  std::size_t initial_particles = 1000;
  LeafValuation leaf = LeafValuation::automatic;
  /// At most this many rollout steps per leaf (also bounded by max_depth).
  std::size_t rollout_depth = 90;
  /// Rejection-sampling attempts allowed per missing particle in update().
  std::size_t replenish_attempts_per_particle = 100;
  std::uint64_t seed = 0;
  /// Common random numbers at the root: the k-th episode of every root action
  /// starts from the same particle (one random order of the root's
  /// particles) and draws the same random numbers (a stream seeded from k),
  /// so that the actions' means differ by what the actions do more than by
  /// the particles they happened to draw (docs/MODELS.md).
  bool paired_root = false;
  /// With paired_root, for a model with `default_action()`: best_action()
  /// keeps the default unless another root action's mean return over the
  /// paired episodes both had exceeds the default's by more than this many
  /// standard errors of the mean difference (a one-sided test per action,
  /// 0.13 % by luck at 3; must be finite and >= 0; 0 takes any action that
  /// did better on those episodes). Without paired_root or a default,
  /// best_action() is the highest mean.
  double default_margin = 3.0;
};

enum class ImproveStatus {
  budget_spent,  ///< a limit of the budget was reached
  stopped,       ///< the budget's stop token was triggered
  no_particles,  ///< the current belief is empty (after a depletion)
};

[[nodiscard]] constexpr std::string_view to_string(ImproveStatus status) {
  switch (status) {
    case ImproveStatus::budget_spent: return "budget_spent";
    case ImproveStatus::stopped: return "stopped";
    case ImproveStatus::no_particles: return "no_particles";
  }
  return "invalid";
}

struct ImproveResult {
  std::size_t episodes = 0;
  std::size_t model_steps = 0;  ///< calls of the model's step(), rollouts included
  ImproveStatus status = ImproveStatus::budget_spent;
};

enum class UpdateStatus {
  ok,                  ///< the child existed with at least min_particles particles
  replenished,         ///< the child existed; particles were added up to min_particles
  short_of_particles,  ///< the child existed; even with additions it holds fewer than min_particles
  unseen_observation,  ///< no episode had seen this observation; a new belief was sampled
                       ///< (`UpdateResult::particles` says how many)
  depleted,            ///< no state consistent with the observation was found
};

[[nodiscard]] constexpr std::string_view to_string(UpdateStatus status) {
  switch (status) {
    case UpdateStatus::ok: return "ok";
    case UpdateStatus::replenished: return "replenished";
    case UpdateStatus::short_of_particles: return "short_of_particles";
    case UpdateStatus::unseen_observation: return "unseen_observation";
    case UpdateStatus::depleted: return "depleted";
  }
  return "invalid";
}

struct UpdateResult {
  UpdateStatus status = UpdateStatus::ok;
  std::size_t particles = 0;  ///< particles of the new root
  std::size_t added = 0;      ///< of which replenishment added
};

/// Sizes of what the solver holds.
struct TreeStats {
  std::size_t belief_nodes = 0;
  std::size_t action_nodes = 0;
  std::size_t observation_edges = 0;
  std::size_t history_entries = 0;
  std::size_t histories = 0;
  std::size_t states = 0;
  std::size_t root_particles = 0;
  std::size_t bytes = 0;  ///< memory held by the solver's containers (capacity)
};

template <class Model>
class Solver {
  static_assert(check_model<Model>());
  friend struct detail::SolverInspector<Solver>;
  friend void detail::check_consistency<Model>(const Solver&, double);

 public:
  using State = typename Model::State;
  using Action = typename Model::Action;
  using Observation = typename Model::Observation;
  using Key = ObservationKey<Model>;

  /// One root action's statistics.
  struct ActionValue {
    Action action;
    double mean_return = 0.0;
    std::size_t visits = 0;
  };

  explicit Solver(Model model, SolverOptions options = {})
      : options_(options), search_(std::move(model), options.seed) {
    validate(options_);
    search_.discount = static_cast<double>(search_.model.discount());
    if (!(search_.discount > 0.0 && search_.discount <= 1.0)) {
      detail::raise<ModelError>("abt::Solver: the model's discount() is " +
                                detail::format_number(search_.discount) + ", outside (0, 1]");
    }
    if constexpr (!HasHeuristic<Model>) {
      if (options_.leaf == LeafValuation::heuristic) {
        detail::raise<InvalidArgument>(
            "abt::SolverOptions::leaf is heuristic, but the model has no heuristic_value()");
      }
    }
    search_.settings = settings();
    reset();
  }

  /// Forgets everything and starts again from the initial belief.
  void reset() { search_.reset(); }

  /// Samples episodes from the current belief until the budget is spent.
  ImproveResult improve(const Budget& budget) {
    if (!budget.bounded()) {
      detail::raise<InvalidArgument>(
          "abt::Solver::improve: the budget sets no limit (episodes, wall time, a deadline, CPU "
          "time or a stop token)");
    }
    ImproveResult result;
    if (!search_.at_initial_belief && tree().histories.empty()) {
      result.status = ImproveStatus::no_particles;
      return result;
    }
    const std::size_t steps_before = search_.model_steps;
    detail::BudgetClock clock(budget);
    for (;;) {
      if (budget.max_episodes > 0 && result.episodes >= budget.max_episodes) break;
      if (budget.stop.stop_requested()) {
        result.status = ImproveStatus::stopped;
        break;
      }
      if (clock.expired()) break;
      search_.run_episode();
      ++result.episodes;
    }
    result.model_steps = search_.model_steps - steps_before;
    return result;
  }

  /// The root action with the highest mean return, or nothing when no episode
  /// has tried any action yet (an empty or terminal belief, or no budget).
  /// With paired_root and a model's default action at the root: the default,
  /// unless the paired comparison shows another better (default_margin).
  /// Throws abt::ModelError if the default is not among the root's actions.
  [[nodiscard]] std::optional<Action> best_action() const {
    std::uint32_t best = kNone;
    if constexpr (HasDefaultAction<Model>) best = default_choice();
    if (best == kNone) best = tree().best_root_action_node();
    if (best == kNone) return std::nullopt;
    return tree().actions[best];
  }

  /// The best root action's mean return (NaN when no action was tried).
  [[nodiscard]] double root_value() const {
    const std::uint32_t best = tree().best_root_action_node();
    if (best == kNone) return std::numeric_limits<double>::quiet_NaN();
    return tree().action_nodes[best].total / tree().action_nodes[best].visits;
  }

  /// Statistics of every action at the root, in the model's action order.
  [[nodiscard]] std::vector<ActionValue> root_actions() const {
    std::vector<ActionValue> out;
    const auto& root = tree().beliefs[Tree::kRoot];
    for (std::uint32_t i = root.first_action; i < root.first_action + root.n_actions; ++i) {
      const auto& an = tree().action_nodes[i];
      out.push_back({tree().actions[i], an.visits ? an.total / an.visits : 0.0, an.visits});
    }
    return out;
  }

  /// Moves the root to the belief reached by taking `action` and receiving
  /// `observation`, prunes the rest, and replenishes the particles. If the
  /// model throws while particles are replenished, the exception propagates
  /// and the solver stays re-rooted with the particles added so far: its state
  /// is consistent, and improve() or another update() may follow.
  UpdateResult update(const Action& action, const Observation& observation) {
    const Key key = search_.key_of(observation);
    const std::uint32_t child = tree().find_child(action, key);
    // The old root's states, taken before it goes: the prior for replenishment.
    const std::vector<State> previous =
        detail::replenishment_prior(search_, options_.min_particles);

    UpdateResult result;
    if (child == kNone) {
      tree().clear();
      result.status = UpdateStatus::unseen_observation;
    } else {
      tree().reroot(child);
    }
    search_.at_initial_belief = false;
    search_.root_changed();

    const std::size_t before = tree().histories.size();
    if (before < options_.min_particles) {
      detail::replenish(search_, previous, action, observation, key,
                        options_.min_particles - before,
                        options_.replenish_attempts_per_particle);
    }
    result.particles = tree().histories.size();
    result.added = result.particles - before;
    if (result.particles == 0) {
      result.status = UpdateStatus::depleted;
    } else if (child != kNone && result.particles < options_.min_particles) {
      result.status = UpdateStatus::short_of_particles;
    } else if (child != kNone && result.added > 0) {
      result.status = UpdateStatus::replenished;
    }
    return result;
  }

  /// Changes the model and brings the tree up to date (ABT's model changes;
  /// the model must satisfy `abt::ChangeableModel`, see `abt/change.hpp`).
  ///
  /// All of `changes` are applied, in order, to a copy of the model first: a
  /// change the model rejects throws from here and leaves the solver as it
  /// was. The changed model then flags the distinct states the solver holds
  /// (`affected`), the index from states to history entries gives the episodes
  /// that hold them, and each is repaired from its first affected entry:
  /// - only rewards (or the leaf's heuristic) changed: recomputed in place;
  /// - a transition changed, or the next state was deleted: the step is
  ///   simulated again with the episode's action (split dynamics), and so is
  ///   every later step while the observations keep to the old branch;
  /// - the observation differs from the branch the episode took: the episode
  ///   is re-routed to the branch of the new observation (created when new)
  ///   and ends there, its new last belief valued as a new leaf is;
  /// - a state that is now terminal ends the episode there;
  /// - the first state itself was deleted: the episode is dropped, and the root
  ///   gets a replacement particle: a fresh draw from the initial belief before
  ///   the first `update`, else the model's `relocate` of the deleted state, or
  ///   without it a copy of a surviving root particle.
  /// Every action node the old and new episodes pass is corrected by taking the
  /// old returns away and adding the new ones, so the statistics are what a
  /// recomputation from the stored episodes gives.
  ///
  /// The tree is always the subtree of the current belief (`update` prunes the
  /// rest), so a change before the first `update` repairs the whole tree,
  /// initial belief included, and a change during execution repairs the
  /// subtree that is still reachable. If the model throws during the repair
  /// the exception propagates; the solver then keeps the changed model and
  /// only the root's surviving particles (its tree is discarded).
  template <std::ranges::forward_range Changes>
  ChangeResult apply_changes(const Changes& changes, ChangeHandling how = ChangeHandling::repair) {
    static_assert(check_changeable_model<Model>());
    static_assert(std::convertible_to<std::ranges::range_reference_t<const Changes&>,
                                      const typename Model::Change&>,
                  "abt::Solver::apply_changes: the range must hold the model's Change values");
    Model changed = search_.model;
    std::size_t count = 0;
    for (const typename Model::Change& c : changes) {
      changed.apply_change(c);
      ++count;
    }
    ChangeResult result;
    if (count == 0) {
      result.root_particles = tree().histories.size();
      return result;
    }
    if (static_cast<double>(changed.discount()) != search_.discount) {
      detail::raise<InvalidArgument>(
          "abt::Solver::apply_changes: a change altered the model's discount() from " +
          detail::format_number(search_.discount) + " to " +
          detail::format_number(static_cast<double>(changed.discount())) +
          "; it must stay the same");
    }
    const Model previous = std::exchange(search_.model, std::move(changed));
    const std::size_t steps_before = search_.model_steps;
    auto flags_of = [&](const State& s) {
      Affected f = Affected::none;
      for (const typename Model::Change& c : changes) f |= search_.model.affected(c, s);
      return f;
    };
    detail::Repair repair(search_, previous, flags_of, result);
    search_.root_changed();
    try {
      repair.run(how);
    } catch (...) {
      repair.keep_surviving_particles();
      throw;
    }
    result.model_steps = search_.model_steps - steps_before;
    result.root_particles = tree().histories.size();
    return result;
  }

  [[nodiscard]] TreeStats stats() const {
    TreeStats s;
    s.belief_nodes = tree().beliefs.size();
    s.action_nodes = tree().action_nodes.size();
    s.observation_edges = tree().edges.size();
    s.history_entries = tree().entries.size();
    s.histories = tree().histories.size();
    s.states = tree().pool.size();
    s.root_particles = tree().histories.size();
    s.bytes = tree().bytes();
    return s;
  }

  /// The states of the current root's particles (with multiplicity).
  [[nodiscard]] std::vector<State> root_particles() const { return tree().root_particles(); }

  /// Changes the depth limit (counted from the current root), for example to
  /// plan to a horizon fixed from the initial belief.
  void set_max_depth(std::size_t depth) {
    if (depth == 0) {
      detail::raise<InvalidArgument>("abt::Solver::set_max_depth: depth 0; it must be at least 1");
    }
    options_.max_depth = depth;
    search_.settings = settings();
  }

  [[nodiscard]] const Model& model() const { return search_.model; }
  [[nodiscard]] const SolverOptions& options() const { return options_; }

 private:
  using Tree = typename detail::Search<Model>::Tree;
  static constexpr std::uint32_t kNone = Tree::kNone;

  Tree& tree() { return search_.tree; }
  const Tree& tree() const { return search_.tree; }

  /// The root action node of default_margin's rule, or kNone where it does
  /// not apply (no paired_root, no default, too few paired episodes).
  std::uint32_t default_choice() const
    requires HasDefaultAction<Model>
  {
    const auto& root = tree().beliefs[Tree::kRoot];
    if (!options_.paired_root || root.first_action == kNone || tree().histories.empty()) {
      return kNone;
    }
    const std::optional<Action> preferred = search_.model.default_action(tree().root_state(0));
    if (!preferred) return kNone;
    for (std::uint32_t i = root.first_action; i < root.first_action + root.n_actions; ++i) {
      if (tree().actions[i] == *preferred) return search_.paired_choice(i, options_.default_margin);
    }
    detail::raise<ModelError>(
        "abt::Solver: the model's default_action() is not among the root's actions()");
  }

  static void validate(const SolverOptions& o) {
    auto bad = [](const std::string& what) {
      detail::raise<InvalidArgument>("abt::SolverOptions: " + what);
    };
    if (!(o.exploration >= 0.0) || !std::isfinite(o.exploration)) {
      bad("exploration is " + detail::format_number(o.exploration) +
          "; it must be finite and >= 0");
    }
    if (o.max_depth == 0) bad("max_depth is 0; it must be at least 1");
    if (!(o.discount_cutoff >= 0.0 && o.discount_cutoff < 1.0)) {
      bad("discount_cutoff is " + detail::format_number(o.discount_cutoff) +
          "; it must be in [0, 1)");
    }
    if (!(o.default_margin >= 0.0) || !std::isfinite(o.default_margin)) {
      bad("default_margin is " + detail::format_number(o.default_margin) +
          "; it must be finite and >= 0");
    }
    if (o.initial_particles == 0) bad("initial_particles is 0; it must be at least 1");
    if (o.replenish_attempts_per_particle == 0) {
      bad("replenish_attempts_per_particle is 0; it must be at least 1");
    }
  }

  /// What the episodes take from the options (the model's discount known).
  detail::EpisodeSettings settings() const {
    std::size_t limit = options_.max_depth;
    if (options_.discount_cutoff > 0.0 && search_.discount < 1.0) {
      const double d = std::ceil(std::log(options_.discount_cutoff) / std::log(search_.discount));
      if (d < static_cast<double>(limit)) {
        limit = std::max<std::size_t>(1, static_cast<std::size_t>(d));
      }
    }
    bool heuristic_leaves = false;
    if constexpr (HasHeuristic<Model>) heuristic_leaves = options_.leaf != LeafValuation::rollout;
    return {options_.exploration, limit, options_.rollout_depth, options_.initial_particles,
            heuristic_leaves, options_.paired_root};
  }

  SolverOptions options_;
  detail::Search<Model> search_;
};

template <class Model>
void detail::check_consistency(const Solver<Model>& solver, double tolerance) {
  check_tree_consistency(solver.search_.tree, solver.search_.discount, tolerance);
}

}  // namespace abt
