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

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <ctime>
#include <limits>
#include <optional>
#include <ranges>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "abt/budget.hpp"
#include "abt/change.hpp"
#include "abt/detail/chunked_vector.hpp"
#include "abt/detail/format.hpp"
#include "abt/detail/state_pool.hpp"
#include "abt/errors.hpp"
#include "abt/model.hpp"
#include "abt/random.hpp"

namespace abt {

namespace detail {
/// Read access to a solver's internals for white-box tests; defined by them.
template <class Solver>
struct SolverInspector;
}  // namespace detail

/// How a new leaf of the tree gets its first value.
enum class LeafValuation {
  automatic,  ///< the model's heuristic when it has one, else a rollout
  heuristic,  ///< the model's heuristic (a model without one is an error)
  rollout,    ///< simulate the rollout policy (the model's, or uniform random)
};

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
};

enum class ImproveStatus {
  budget_spent,  ///< a limit of the budget was reached
  stopped,       ///< the budget's stop token was triggered
  no_particles,  ///< the current belief is empty (after a depletion)
};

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

struct UpdateResult {
  UpdateStatus status = UpdateStatus::ok;
  std::size_t particles = 0;  ///< particles of the new root
  std::size_t added = 0;      ///< of which replenishment added
};

/// How `Solver::apply_changes` brings the tree up to date with a changed model.
enum class ChangeHandling {
  /// ABT's history repair: only the episodes holding an affected state are
  /// recomputed, each from its first affected entry; the rest is kept.
  repair,
  /// The reference for tests: every episode is checked without the index and
  /// every node's statistics are recomputed from the stored episodes. Same
  /// result as `repair` (up to rounding), much slower.
  replay,
  /// The baseline: the tree is discarded and every episode runs again from
  /// the state it started from (deleted ones replaced).
  rebuild,
};

/// What one `apply_changes` call did.
struct ChangeResult {
  std::size_t states_affected = 0;      ///< distinct stored states a change flags
  std::size_t entries_affected = 0;     ///< live history entries holding them
  std::size_t episodes_repaired = 0;    ///< episodes recomputed (their values, or entries too)
  std::size_t episodes_rerouted = 0;    ///< of those, the ones sent down another branch
  std::size_t episodes_kept = 0;        ///< episodes left exactly as they were
  std::size_t episodes_removed = 0;     ///< episodes dropped because their first state was deleted
  std::size_t particles_resampled = 0;  ///< root particles added in place of deleted ones
  std::size_t episodes_rerun = 0;       ///< `rebuild`: episodes sampled again
  std::size_t model_steps = 0;          ///< model simulations spent, rollouts included
  std::size_t root_particles = 0;       ///< the root's particles afterwards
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
      : model_(std::move(model)), options_(options), rng_(options.seed) {
    validate(options_);
    discount_ = static_cast<double>(model_.discount());
    if (!(discount_ > 0.0 && discount_ <= 1.0)) {
      detail::raise<ModelError>("abt::Solver: the model's discount() is " +
                                detail::format_number(discount_) + ", outside (0, 1]");
    }
    if constexpr (!HasHeuristic<Model>) {
      if (options_.leaf == LeafValuation::heuristic) {
        detail::raise<InvalidArgument>(
            "abt::SolverOptions::leaf is heuristic, but the model has no heuristic_value()");
      }
    }
    depth_limit_ = effective_depth_limit();
    reset();
  }

  /// Forgets everything and starts again from the initial belief.
  void reset() {
    clear_storage();
    belief_nodes_.push_back(BeliefNode{});
    at_initial_belief_ = true;
    for (std::size_t i = 0; i < options_.initial_particles; ++i) {
      add_particle(model_.sample_initial_state(rng_));
    }
  }

  /// Samples episodes from the current belief until the budget is spent.
  ImproveResult improve(const Budget& budget) {
    if (!budget.bounded()) {
      detail::raise<InvalidArgument>(
          "abt::Solver::improve: the budget sets no limit (episodes, wall time, CPU time or a "
          "stop token)");
    }
    ImproveResult result;
    if (!at_initial_belief_ && histories_.empty()) {
      result.status = ImproveStatus::no_particles;
      return result;
    }
    const std::size_t steps_before = model_steps_;
    const bool timed = budget.wall_time.count() > 0 || budget.cpu_time.count() > 0;
    const auto wall_start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start = std::clock();
    const double cpu_limit = std::chrono::duration<double>(budget.cpu_time).count();
    // Reading the clocks costs a system call for CPU time, so they are read
    // every `stride` episodes, the stride adapting to keep reads about 20 to
    // 100 microseconds apart: a deadline is overshot by well under a
    // millisecond, and fast models do not pay for the clock.
    std::size_t stride = 1;
    std::size_t until_check = 0;
    double last_check = 0.0;
    for (;;) {
      if (budget.max_episodes > 0 && result.episodes >= budget.max_episodes) break;
      if (budget.stop.stop_requested()) {
        result.status = ImproveStatus::stopped;
        break;
      }
      if (timed && until_check-- == 0) {
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
        if (budget.wall_time.count() > 0 &&
            wall >= std::chrono::duration<double>(budget.wall_time).count()) {
          break;
        }
        double now = wall;
        if (cpu_limit > 0.0) {
          now = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
          if (now >= cpu_limit) break;
        }
        const double gap = now - last_check;
        if (gap < 20e-6 && stride < 1024) stride *= 2;
        if (gap > 100e-6 && stride > 1) stride /= 2;
        last_check = now;
        until_check = stride - 1;
      }
      run_one_episode();
      ++result.episodes;
    }
    result.model_steps = model_steps_ - steps_before;
    return result;
  }

  /// The root action with the highest mean return, or nothing when no episode
  /// has tried any action yet (an empty or terminal belief, or no budget).
  [[nodiscard]] std::optional<Action> best_action() const {
    const std::uint32_t best = best_root_action_node();
    if (best == kNone) return std::nullopt;
    return actions_[best];
  }

  /// The best root action's mean return (NaN when no action was tried).
  [[nodiscard]] double root_value() const {
    const std::uint32_t best = best_root_action_node();
    if (best == kNone) return std::numeric_limits<double>::quiet_NaN();
    return action_nodes_[best].total / action_nodes_[best].visits;
  }

  /// Statistics of every action at the root, in the model's action order.
  [[nodiscard]] std::vector<ActionValue> root_actions() const {
    std::vector<ActionValue> out;
    const BeliefNode& root = belief_nodes_[kRoot];
    for (std::uint32_t i = 0; i < root.n_actions; ++i) {
      const ActionNode& an = action_nodes_[root.first_action + i];
      out.push_back(
          {actions_[root.first_action + i], an.visits ? an.total / an.visits : 0.0, an.visits});
    }
    return out;
  }

  /// Moves the root to the belief reached by taking `action` and receiving
  /// `observation`, prunes the rest, and replenishes the particles. If the
  /// model throws while particles are replenished, the exception propagates
  /// and the solver stays re-rooted with the particles added so far: its state
  /// is consistent, and improve() or another update() may follow.
  UpdateResult update(const Action& action, const Observation& observation) {
    const Key key = key_of(observation);
    const std::uint32_t child = find_child(action, key);

    // The states of the old root, with multiplicity: the prior for rejection.
    std::vector<State> previous = root_particles();
    if (at_initial_belief_) {
      // The initial belief is known exactly: draw fresh samples from it rather
      // than relying on the particles that happened to be stored.
      const std::size_t extra = std::max(options_.min_particles, previous.size());
      for (std::size_t i = 0; i < extra; ++i) previous.push_back(model_.sample_initial_state(rng_));
    }

    UpdateResult result;
    if (child == kNone) {
      clear_storage();
      belief_nodes_.push_back(BeliefNode{});
      result.status = UpdateStatus::unseen_observation;
    } else {
      reroot(child);
    }
    at_initial_belief_ = false;

    const std::size_t before = histories_.size();
    if (before < options_.min_particles) {
      replenish(previous, action, observation, key, options_.min_particles - before);
    }
    result.particles = histories_.size();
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
    Model changed = model_;
    std::size_t count = 0;
    for (const typename Model::Change& c : changes) {
      changed.apply_change(c);
      ++count;
    }
    ChangeResult result;
    if (count == 0) {
      result.root_particles = histories_.size();
      return result;
    }
    if (static_cast<double>(changed.discount()) != discount_) {
      detail::raise<InvalidArgument>(
          "abt::Solver::apply_changes: a change altered the model's discount() from " +
          detail::format_number(discount_) + " to " +
          detail::format_number(static_cast<double>(changed.discount())) +
          "; it must stay the same");
    }
    const Model previous = std::exchange(model_, std::move(changed));
    const std::size_t steps_before = model_steps_;
    auto flags_of = [&](const State& s) {
      Affected f = Affected::none;
      for (const typename Model::Change& c : changes) f |= model_.affected(c, s);
      return f;
    };
    try {
      state_flags_.assign(pool_.size(), Affected::none);
      std::vector<std::uint32_t> affected_states;
      for (std::uint32_t id = 0; id < pool_.size(); ++id) {
        const Affected f = flags_of(pool_[id]);
        if (f == Affected::none) continue;
        state_flags_[id] = f;
        affected_states.push_back(id);
      }
      result.states_affected = affected_states.size();
      if (how == ChangeHandling::rebuild) {
        rebuild_tree(flags_of, result);
      } else {
        repair_tree(affected_states, how, previous, flags_of, result);
      }
    } catch (...) {
      keep_surviving_particles();
      throw;
    }
    result.model_steps = model_steps_ - steps_before;
    result.root_particles = histories_.size();
    return result;
  }

  /// Recomputes every node's statistics from the stored episodes and checks
  /// the solver's bookkeeping (the history starts, the state index, the
  /// links). Throws abt::LogicError naming the first discrepancy beyond
  /// `tolerance` (relative, on the sums of returns). It walks the whole tree:
  /// for tests and debugging, not for the planning loop.
  void check_consistency(double tolerance = 1e-9) const {
    std::vector<double> total(action_nodes_.size(), 0.0);
    std::vector<double> magnitude(action_nodes_.size(), 0.0);
    std::vector<std::uint32_t> visits(action_nodes_.size(), 0);
    std::vector<std::uint32_t> belief_visits(belief_nodes_.size(), 0);
    auto fail = [](const std::string& what) {
      detail::raise<LogicError>("abt::Solver::check_consistency: " + what);
    };
    std::size_t live = 0;
    for (std::size_t h = 0; h < histories_.size(); ++h) {
      const std::uint32_t start = histories_[h];
      if (h > 0 && histories_[h - 1] >= start) fail("the history starts are not ascending");
      if (start >= entries_.size() || entries_[start].belief != kRoot) {
        fail("history " + std::to_string(h) + " does not start at the root");
      }
      if (start > 0 && entries_[start - 1].action_node != kNone) {
        fail("history " + std::to_string(h) + " starts inside another episode");
      }
      std::uint32_t last = start;
      while (entries_[last].action_node != kNone) ++last;
      live += last - start + 1;
      double g = entries_[last].reward;
      for (std::uint32_t i = last; i-- > start;) {
        const Entry& e = entries_[i];
        if (e.belief == kNone) fail("entry " + std::to_string(i) + " is dead but in a history");
        const Entry& next = entries_[i + 1];
        if (find_edge_from(e.action_node, next.belief) == kNone) {
          fail("entry " + std::to_string(i + 1) + " is in a belief that its action has no edge to");
        }
        g = e.reward + discount_ * g;
        total[e.action_node] += g;
        magnitude[e.action_node] += std::abs(g);
        ++visits[e.action_node];
        ++belief_visits[e.belief];
      }
    }
    for (std::uint32_t an = 0; an < action_nodes_.size(); ++an) {
      const ActionNode& node = action_nodes_[an];
      if (node.visits != visits[an]) {
        fail("action node " + std::to_string(an) + " counts " + std::to_string(node.visits) +
             " visits; its episodes make " + std::to_string(visits[an]));
      }
      if (std::abs(node.total - total[an]) > tolerance * std::max(1.0, magnitude[an])) {
        fail("action node " + std::to_string(an) + " holds the return sum " +
             detail::format_number(node.total) + "; its episodes give " +
             detail::format_number(total[an]));
      }
    }
    for (std::uint32_t b = 0; b < belief_nodes_.size(); ++b) {
      const BeliefNode& node = belief_nodes_[b];
      std::uint32_t tried = 0;
      for (std::uint32_t i = 0; i < node.n_actions; ++i) tried += visits[node.first_action + i] > 0;
      if (node.visits != belief_visits[b] || node.n_tried != tried) {
        fail("belief " + std::to_string(b) + " counts " + std::to_string(node.visits) +
             " visits and " + std::to_string(node.n_tried) + " tried actions; its episodes make " +
             std::to_string(belief_visits[b]) + " and " + std::to_string(tried));
      }
    }
    std::size_t indexed = 0;
    for (std::uint32_t id = 0; id < state_head_.size(); ++id) {
      for (std::uint32_t e = state_head_[id]; e != kNone; e = entries_[e].next_same_state) {
        if (entries_[e].state != id) {
          fail("entry " + std::to_string(e) + " is indexed under a state it does not hold");
        }
        indexed += entries_[e].belief != kNone;
      }
    }
    std::size_t alive = 0;
    for (std::size_t i = 0; i < entries_.size(); ++i) alive += entries_[i].belief != kNone;
    if (alive != live) {
      fail(std::to_string(alive) + " live entries, of which the histories hold " +
           std::to_string(live));
    }
    if (indexed != live) {
      fail("the state index reaches " + std::to_string(indexed) + " of " + std::to_string(live) +
           " live entries");
    }
  }

  [[nodiscard]] TreeStats stats() const {
    TreeStats s;
    s.belief_nodes = belief_nodes_.size();
    s.action_nodes = action_nodes_.size();
    s.observation_edges = edges_.size();
    s.history_entries = entries_.size();
    s.histories = histories_.size();
    s.states = pool_.size();
    s.root_particles = histories_.size();
    s.bytes = pool_.bytes() + belief_nodes_.bytes() + action_nodes_.bytes() + actions_.bytes() +
              edges_.bytes() + entries_.bytes() +
              (histories_.capacity() + map_.capacity() + state_head_.capacity() +
               state_uses_.capacity()) *
                  sizeof(std::uint32_t) +
              live_states_.capacity() / 8;
    return s;
  }

  /// The states of the current root's particles (with multiplicity).
  [[nodiscard]] std::vector<State> root_particles() const {
    std::vector<State> out;
    out.reserve(histories_.size());
    for (std::uint32_t e : histories_) out.push_back(pool_[entries_[e].state]);
    return out;
  }

  /// Changes the depth limit (counted from the current root), for example to
  /// plan to a horizon fixed from the initial belief.
  void set_max_depth(std::size_t depth) {
    if (depth == 0) {
      detail::raise<InvalidArgument>("abt::Solver::set_max_depth: depth 0; it must be at least 1");
    }
    options_.max_depth = depth;
    depth_limit_ = effective_depth_limit();
  }

  [[nodiscard]] const Model& model() const { return model_; }
  [[nodiscard]] const SolverOptions& options() const { return options_; }

 private:
  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  static constexpr std::uint32_t kRoot = 0;

  /// A belief node's particles are the entries that reach it. The root's
  /// particles are exactly the first entries of the histories (every history
  /// starts at the root), which is the array the solver samples start states
  /// from.
  struct BeliefNode {
    std::uint32_t first_action = kNone;  ///< block of n_actions action nodes
    std::uint32_t n_actions = 0;
    std::uint32_t n_tried = 0;  ///< action nodes with at least one visit
    std::uint32_t visits = 0;   ///< sum of the action nodes' visits
  };
  struct ActionNode {
    double total = 0.0;  ///< sum of the returns of the entries that took it
    std::uint32_t visits = 0;
    std::uint32_t first_edge = kNone;
  };
  struct Edge {
    Key key;
    std::uint32_t child;
    std::uint32_t next;
  };
  /// One step of a stored episode. The entries of an episode are contiguous;
  /// `histories_` holds the index of each episode's first entry. The entries
  /// that hold one state are linked (newest first) from `state_head_`: the
  /// index that model changes use to find what they affect. An entry that a
  /// repair replaced is dead (belief kNone) until the next re-rooting drops it.
  struct Entry {
    std::uint32_t state;
    std::uint32_t belief;           ///< kNone: a dead entry
    std::uint32_t action_node;      ///< kNone on an episode's last entry
    std::uint32_t next_same_state;  ///< the next older entry holding the same state, or kNone
    /// The step's reward; on an episode's last entry, the value its leaf was
    /// given (0 for a terminal state or the depth limit).
    double reward;
  };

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
    if (o.initial_particles == 0) bad("initial_particles is 0; it must be at least 1");
    if (o.replenish_attempts_per_particle == 0) {
      bad("replenish_attempts_per_particle is 0; it must be at least 1");
    }
  }

  std::size_t effective_depth_limit() const {
    std::size_t limit = options_.max_depth;
    if (options_.discount_cutoff > 0.0 && discount_ < 1.0) {
      const double d = std::ceil(std::log(options_.discount_cutoff) / std::log(discount_));
      if (d < static_cast<double>(limit))
        limit = std::max<std::size_t>(1, static_cast<std::size_t>(d));
    }
    return limit;
  }

  void clear_storage() {
    belief_nodes_.reset();
    action_nodes_.reset();
    actions_.reset();
    edges_.reset();
    entries_.reset();
    std::vector<std::uint32_t>().swap(histories_);
    std::vector<std::uint32_t>().swap(map_);
    std::vector<std::uint32_t>().swap(state_head_);
    std::vector<std::uint32_t>().swap(state_uses_);
    std::vector<Affected>().swap(state_flags_);
    std::vector<bool>().swap(live_states_);
    pool_.reset();
  }

  Key key_of(const Observation& o) const {
    if constexpr (HasObservationKey<Model>) {
      return model_.observation_key(o);
    } else {
      return o;
    }
  }

  static std::uint32_t index(std::size_t i) {
    if (i >= kNone) detail::raise<LogicError>("abt::Solver: more than 2^32 - 1 tree items");
    return static_cast<std::uint32_t>(i);
  }

  /// Adds a one-entry history holding `state` at the root.
  void add_particle(const State& state) {
    histories_.push_back(index(entries_.size()));
    push_entry(state, kRoot);
  }

  std::uint32_t push_entry(const State& state, std::uint32_t belief) {
    return push_entry_id(pool_.intern(state), belief);
  }

  std::uint32_t push_entry_id(std::uint32_t state, std::uint32_t belief) {
    const std::uint32_t e = index(entries_.size());
    if (state >= state_head_.size()) {
      state_head_.resize(state + 1, kNone);
      state_uses_.resize(state + 1, 0);
    }
    entries_.push_back(Entry{state, belief, kNone, state_head_[state], 0.0});
    state_head_[state] = e;
    ++state_uses_[state];
    return e;
  }

  std::uint32_t best_root_action_node() const {
    const BeliefNode& root = belief_nodes_[kRoot];
    std::uint32_t best = kNone;
    double best_q = -std::numeric_limits<double>::infinity();
    for (std::uint32_t i = root.first_action; i < root.first_action + root.n_actions; ++i) {
      const ActionNode& an = action_nodes_[i];
      if (an.visits == 0) continue;
      const double q = an.total / an.visits;
      if (q > best_q) {
        best_q = q;
        best = i;
      }
    }
    return best;
  }

  std::uint32_t find_child(const Action& action, const Key& key) const {
    const BeliefNode& root = belief_nodes_[kRoot];
    for (std::uint32_t i = root.first_action; i < root.first_action + root.n_actions; ++i) {
      if (!(actions_[i] == action)) continue;
      return find_edge(i, key);
    }
    return kNone;
  }

  std::uint32_t find_edge(std::uint32_t action_node, const Key& key) const {
    for (std::uint32_t e = action_nodes_[action_node].first_edge; e != kNone; e = edges_[e].next) {
      if (edges_[e].key == key) return edges_[e].child;
    }
    return kNone;
  }

  /// The edge from `action_node` to the belief `child`, or kNone.
  std::uint32_t find_edge_from(std::uint32_t action_node, std::uint32_t child) const {
    for (std::uint32_t e = action_nodes_[action_node].first_edge; e != kNone; e = edges_[e].next) {
      if (edges_[e].child == child) return e;
    }
    return kNone;
  }

  /// A new belief under `action_node` for observations with `key`.
  std::uint32_t add_child(std::uint32_t action_node, const Key& key) {
    const std::uint32_t child = index(belief_nodes_.size());
    belief_nodes_.push_back(BeliefNode{});
    edges_.push_back(Edge{key, child, action_nodes_[action_node].first_edge});
    action_nodes_[action_node].first_edge = index(edges_.size() - 1);
    return child;
  }

  /// The child of `action_node` for `key`, created when there is none.
  std::uint32_t child_for(std::uint32_t action_node, const Key& key) {
    const std::uint32_t child = find_edge(action_node, key);
    return child == kNone ? add_child(action_node, key) : child;
  }

  /// How many legal actions `legal` (the model's actions(s) for a state
  /// that is not terminal) holds; none breaks the model's contract.
  template <class Range>
  static std::size_t legal_count(const Range& legal) {
    const auto n = std::ranges::size(legal);
    if (n == 0) {
      detail::raise<ModelError>(
          "abt::Solver: the model's actions() returned no action for a "
          "non-terminal state");
    }
    return static_cast<std::size_t>(n);
  }

  /// Gives belief `b` its action nodes, from the legal actions of `s`.
  void expand(std::uint32_t b, const State& s) {
    auto&& legal = model_.actions(s);
    const std::size_t n = legal_count(legal);
    const std::uint32_t first = index(action_nodes_.size());
    for (const auto& a : legal) {
      actions_.push_back(static_cast<Action>(a));
      action_nodes_.push_back(ActionNode{});
    }
    belief_nodes_[b].first_action = first;
    belief_nodes_[b].n_actions = index(n);
  }

  /// UCB1 with untried actions first, chosen uniformly among the untried.
  std::uint32_t select_action(std::uint32_t b) {
    const BeliefNode& node = belief_nodes_[b];
    const std::uint32_t first = node.first_action;
    if (node.n_tried < node.n_actions) {
      auto pick = uniform_index(rng_, node.n_actions - node.n_tried);
      for (std::uint32_t i = first;; ++i) {
        if (action_nodes_[i].visits == 0 && pick-- == 0) return i;
      }
    }
    const double log_n = std::log(static_cast<double>(node.visits));
    std::uint32_t best = first;
    double best_score = -std::numeric_limits<double>::infinity();
    for (std::uint32_t i = first; i < first + node.n_actions; ++i) {
      const ActionNode& an = action_nodes_[i];
      const double n = an.visits;
      const double score = an.total / n + options_.exploration * std::sqrt(log_n / n);
      if (score > best_score) {
        best_score = score;
        best = i;
      }
    }
    return best;
  }

  double leaf_value(const State& s, std::size_t depth) {
    if (depth >= depth_limit_ || model_.is_terminal(s)) return 0.0;
    if constexpr (HasHeuristic<Model>) {
      if (options_.leaf != LeafValuation::rollout) {
        const double h = static_cast<double>(model_.heuristic_value(s));
        if (!std::isfinite(h)) {
          detail::raise<ModelError>("abt::Solver: the model's heuristic_value() returned " +
                                    detail::format_number(h));
        }
        return h;
      }
    }
    return rollout(s, depth);
  }

  double rollout(State s, std::size_t depth) {
    double value = 0.0;
    double weight = 1.0;
    for (std::size_t steps = 0; steps < options_.rollout_depth && depth < depth_limit_;
         ++steps, ++depth) {
      if (model_.is_terminal(s)) break;
      Action a = rollout_action(s);
      auto st = model_.step(s, a, rng_);
      ++model_steps_;
      check_reward(st.reward);
      value += weight * st.reward;
      weight *= discount_;
      if (st.terminal) break;
      s = std::move(st.next_state);
    }
    return value;
  }

  Action rollout_action(const State& s) {
    if constexpr (HasRolloutPolicy<Model>) {
      return model_.rollout_action(s, rng_);
    } else {
      auto&& legal = model_.actions(s);
      return static_cast<Action>(legal[uniform_index(rng_, legal_count(legal))]);
    }
  }

  static void check_reward(double r) {
    if (!std::isfinite(r)) [[unlikely]] {
      detail::raise<ModelError>("abt::Solver: the model's step() returned the reward " +
                                detail::format_number(r));
    }
  }

  /// One episode: descend by UCB from a sampled root state, expand one new
  /// belief, value it, and back the discounted returns up the episode.
  /// `start`: the state to start from; null, one sampled from the root.
  void run_one_episode(const State* start = nullptr) {
    State s = start != nullptr     ? *start
              : at_initial_belief_ ? model_.sample_initial_state(rng_)
                                   : sample_root_state();
    const std::uint32_t first = index(entries_.size());
    histories_.push_back(first);
    push_entry(s, kRoot);
    std::uint32_t b = kRoot;
    double leaf = 0.0;
    for (std::size_t depth = 0;; ++depth) {
      if (depth >= depth_limit_ || model_.is_terminal(s)) break;
      if (belief_nodes_[b].first_action == kNone) expand(b, s);
      const std::uint32_t an = select_action(b);
      auto st = model_.step(s, actions_[an], rng_);
      ++model_steps_;
      check_reward(st.reward);
      Entry& entry = entries_.back();
      entry.action_node = an;
      entry.reward = st.reward;
      const Key key = key_of(st.observation);
      std::uint32_t child = find_edge(an, key);
      const bool is_new = child == kNone;
      if (is_new) child = add_child(an, key);
      s = std::move(st.next_state);
      push_entry(s, child);
      if (st.terminal) break;
      if (is_new) {
        leaf = leaf_value(s, depth + 1);
        break;
      }
      b = child;
    }
    entries_.back().reward = leaf;
    accumulate(first, index(entries_.size() - 1), +1);
  }

  State sample_root_state() {
    return pool_[entries_[histories_[uniform_index(rng_, histories_.size())]].state];
  }

  /// Adds (`sign` +1) or takes away (-1) the discounted returns of the episode
  /// whose entries are first..last to the action nodes it took; the leaf value
  /// is the last entry's reward.
  void accumulate(std::uint32_t first, std::uint32_t last, int sign) {
    double g = entries_[last].reward;
    for (std::uint32_t i = last; i-- > first;) {
      const Entry& e = entries_[i];
      g = e.reward + discount_ * g;
      ActionNode& an = action_nodes_[e.action_node];
      BeliefNode& node = belief_nodes_[e.belief];
      if (sign > 0) {
        an.total += g;
        if (an.visits++ == 0) ++node.n_tried;
        ++node.visits;
      } else {
        an.total -= g;
        if (--an.visits == 0) {
          an.total = 0.0;  // no rounding residue on an action nobody takes any more
          --node.n_tried;
        }
        --node.visits;
      }
    }
  }

  /// Makes `child` (a child of the root) the new root, keeping only its
  /// subtree and the suffixes of the histories that reach it. The storage is
  /// compacted in place, in the original order: a node's parent is always
  /// older than the node, so every kept item moves to a lower index, and the
  /// buffers are reused (fresh pages cost page faults). Capacity is given back
  /// when the kept part is small.
  void reroot(std::uint32_t child) {
    // Beliefs: mark the subtree in one forward pass (children are younger).
    map_.assign(belief_nodes_.size(), kNone);
    map_[child] = 0;
    std::uint32_t kept = 0;
    for (std::size_t b = child; b < belief_nodes_.size(); ++b) {
      if (map_[b] == kNone) continue;
      map_[b] = kept++;
      const BeliefNode& node = belief_nodes_[b];
      for (std::uint32_t i = 0; i < node.n_actions; ++i) {
        for (std::uint32_t e = action_nodes_[node.first_action + i].first_edge; e != kNone;
             e = edges_[e].next) {
          map_[edges_[e].child] = 0;
        }
      }
    }
    const std::size_t n_beliefs = belief_nodes_.size();
    // Action nodes and edges are renumbered after the beliefs; their maps live
    // in map_ after the belief map.
    const std::size_t action_base = n_beliefs;
    const std::size_t edge_base = action_base + action_nodes_.size();
    map_.resize(edge_base + edges_.size(), kNone);
    for (std::size_t b = child; b < n_beliefs; ++b) {
      if (map_[b] == kNone) continue;
      const BeliefNode& node = belief_nodes_[b];
      for (std::uint32_t i = 0; i < node.n_actions; ++i) {
        const std::uint32_t an = node.first_action + i;
        map_[action_base + an] = 0;
        for (std::uint32_t e = action_nodes_[an].first_edge; e != kNone; e = edges_[e].next) {
          map_[edge_base + e] = 0;
        }
      }
    }
    std::uint32_t kept_actions = 0;
    for (std::size_t an = 0; an < action_nodes_.size(); ++an) {
      std::uint32_t& m = map_[action_base + an];
      if (m != kNone) m = kept_actions++;
    }
    std::uint32_t kept_edges = 0;
    for (std::size_t e = 0; e < edges_.size(); ++e) {
      std::uint32_t& m = map_[edge_base + e];
      if (m != kNone) m = kept_edges++;
    }
    auto remap = [&](std::uint32_t id, std::size_t base) {
      return id == kNone ? kNone : map_[base + id];
    };

    for (std::size_t an = 0; an < action_nodes_.size(); ++an) {
      const std::uint32_t to = map_[action_base + an];
      if (to == kNone) continue;
      ActionNode node = action_nodes_[an];
      node.first_edge = remap(node.first_edge, edge_base);
      action_nodes_[to] = node;
      if (to != an) actions_[to] = std::move(actions_[an]);
    }
    action_nodes_.truncate(kept_actions);
    actions_.truncate(kept_actions);
    for (std::size_t e = 0; e < edges_.size(); ++e) {
      const std::uint32_t to = map_[edge_base + e];
      if (to == kNone) continue;
      Edge edge = std::move(edges_[e]);
      edge.child = map_[edge.child];
      edge.next = remap(edge.next, edge_base);
      edges_[to] = std::move(edge);
    }
    edges_.truncate(kept_edges);

    // Entries: exactly those whose belief is kept; a kept entry at the new root
    // starts a history. The states they use are marked for the pool.
    live_states_.assign(pool_.size(), false);
    histories_.clear();
    std::size_t kept_entries = 0;
    const std::size_t entry_base = map_.size();
    map_.resize(entry_base + entries_.size(), kNone);
    for (std::size_t i = 0; i < entries_.size(); ++i) {
      const std::uint32_t b = entries_[i].belief;
      if (b != kNone && map_[b] != kNone) map_[entry_base + i] = index(kept_entries++);
    }
    for (std::size_t i = 0; i < entries_.size(); ++i) {
      const std::uint32_t to = map_[entry_base + i];
      if (to == kNone) continue;
      Entry e = entries_[i];
      e.belief = map_[e.belief];
      e.action_node = remap(e.action_node, action_base);
      live_states_[e.state] = true;
      entries_[to] = e;
      if (e.belief == kRoot) histories_.push_back(to);
    }
    entries_.truncate(kept_entries);

    for (std::size_t b = child; b < n_beliefs; ++b) {
      const std::uint32_t to = map_[b];
      if (to == kNone) continue;
      BeliefNode node = belief_nodes_[b];
      node.first_action = remap(node.first_action, action_base);
      belief_nodes_[to] = node;
    }
    belief_nodes_.truncate(kept);

    // The pool is compacted only when most of it is dead: it is the one part
    // whose compaction costs a rehash.
    std::size_t live = 0;
    for (std::size_t id = 0; id < live_states_.size(); ++id) live += live_states_[id];
    std::vector<std::uint32_t> state_map;
    const bool compact_pool = live * 2 < pool_.size();
    if (compact_pool) pool_.compact(live_states_, state_map);
    // The same-state links are rebuilt, newest first, without the dead entries.
    state_head_.assign(pool_.size(), kNone);
    state_uses_.assign(pool_.size(), 0);
    for (std::size_t i = 0; i < entries_.size(); ++i) {
      Entry& e = entries_[i];
      if (compact_pool) e.state = state_map[e.state];
      e.next_same_state = state_head_[e.state];
      state_head_[e.state] = static_cast<std::uint32_t>(i);
      ++state_uses_[e.state];
    }
    if (histories_.capacity() > 4096 && histories_.size() * 4 < histories_.capacity()) {
      histories_.shrink_to_fit();
    }
  }

  // ---- model changes ----------------------------------------------------

  /// Whether a leaf at a state with these flags must be valued again: its
  /// heuristic changed, or it was valued by a rollout, which any change may
  /// alter.
  bool leaf_affected(Affected flags) const {
    if (flags == Affected::none) return false;
    if constexpr (HasHeuristic<Model>) {
      if (options_.leaf != LeafValuation::rollout) return has(flags, Affected::heuristic);
    }
    return true;
  }

  /// The last entry of the episode that starts at `start`.
  std::uint32_t episode_end(std::uint32_t start) const {
    std::uint32_t last = start;
    while (entries_[last].action_node != kNone) ++last;
    return last;
  }

  /// The first entry of the episode that holds entry `e`: episodes are
  /// contiguous, and every one but the last of an episode takes an action.
  std::uint32_t episode_start(std::uint32_t e) const {
    while (e > 0 && entries_[e - 1].action_node != kNone) --e;
    return e;
  }

  template <class FlagsOf>
  void repair_tree(const std::vector<std::uint32_t>& affected_states, ChangeHandling how,
                   const Model& previous, const FlagsOf& flags_of, ChangeResult& result) {
    // The episodes to look at, each with its first affected entry, ascending.
    std::vector<std::pair<std::uint32_t, std::uint32_t>> touched;
    if (how == ChangeHandling::repair) {
      // Walking a state's entries jumps about the tree; when the affected
      // states hold a good part of it, one pass in order is faster.
      std::size_t uses = 0;
      for (std::uint32_t id : affected_states) uses += state_uses_[id];
      if (uses * 8 < entries_.size()) {
        for (std::uint32_t id : affected_states) {
          for (std::uint32_t e = state_head_[id]; e != kNone; e = entries_[e].next_same_state) {
            if (entries_[e].belief == kNone) continue;
            ++result.entries_affected;
            touched.emplace_back(episode_start(e), e);
          }
        }
        std::sort(touched.begin(), touched.end());
        touched.erase(std::unique(touched.begin(), touched.end(),
                                  [](const auto& a, const auto& b) { return a.first == b.first; }),
                      touched.end());
      } else {
        std::uint32_t start = 0;
        bool starts_episode = true;
        entries_.for_each([&](std::size_t i, const Entry& entry) {
          const auto e = static_cast<std::uint32_t>(i);
          if (starts_episode) start = e;
          starts_episode = entry.action_node == kNone;
          if (entry.belief == kNone || state_flags_[entry.state] == Affected::none) return;
          ++result.entries_affected;
          if (touched.empty() || touched.back().first != start) touched.emplace_back(start, e);
        });
      }
    } else {
      // The reference: every episode, every entry, asking the model again.
      for (std::uint32_t start : histories_) {
        for (std::uint32_t i = start, last = episode_end(start); i <= last; ++i) {
          if (flags_of(pool_[entries_[i].state]) == Affected::none) continue;
          ++result.entries_affected;
          if (touched.empty() || touched.back().first != start) touched.emplace_back(start, i);
        }
      }
    }
    result.episodes_kept = histories_.size() - touched.size();
    std::vector<std::uint32_t> removed;
    std::vector<std::uint32_t> added;
    std::vector<State> deleted_roots;
    for (const auto& [start, from] : touched) {
      const std::uint32_t moved_to = repair_episode(start, from, previous, result, deleted_roots);
      if (moved_to == start) continue;
      removed.push_back(start);
      if (moved_to != kNone) added.push_back(moved_to);
    }
    // `removed` is ascending like `histories_`; new episodes go at the end,
    // past every older entry, so the starts stay ascending.
    if (!removed.empty()) {
      std::size_t r = 0;
      std::size_t out = 0;
      for (std::uint32_t start : histories_) {
        if (r < removed.size() && removed[r] == start) {
          ++r;
          continue;
        }
        histories_[out++] = start;
      }
      histories_.resize(out);
    }
    histories_.insert(histories_.end(), added.begin(), added.end());
    resample_deleted(deleted_roots, flags_of, result);
    if (how == ChangeHandling::replay) recompute_statistics();
  }

  /// Repairs one episode (see apply_changes), whose first affected entry is
  /// `from`. Returns `start` when it was kept or mended in place, the start of
  /// its replacement, or kNone when it was dropped.
  std::uint32_t repair_episode(std::uint32_t start, std::uint32_t from, const Model& previous,
                               ChangeResult& result, std::vector<State>& deleted_roots) {
    const std::uint32_t last = episode_end(from);
    if (has(state_flags_[entries_[start].state], Affected::deleted)) {
      ++result.episodes_repaired;
      ++result.episodes_removed;
      accumulate(start, last, -1);
      deleted_roots.push_back(pool_[entries_[start].state]);
      kill(start, last);
      return kNone;
    }

    // The repaired episode goes to scratch_, but only from its first
    // difference with the stored one: until then the stored entries stand.
    scratch_.clear();
    bool changed = false;   // some entry differs (a reward, at least)
    bool path_same = true;  // the states and beliefs so far are the stored ones
    auto emit = [&](const Entry& e, std::uint32_t j) {
      if (!changed) {
        const Entry& o = entries_[j];
        if (j <= last && o.state == e.state && o.belief == e.belief &&
            o.action_node == e.action_node && o.reward == e.reward) {
          return;
        }
        changed = true;
        for (std::uint32_t k = start; k < j; ++k) scratch_.push_back(entries_[k]);
      }
      if (j > last || entries_[j].state != e.state || entries_[j].belief != e.belief ||
          entries_[j].action_node != e.action_node) {
        path_same = false;
      }
      scratch_.push_back(e);
    };
    bool rerouted = false;
    // Entries before `from` hold no affected state; the step into `from`
    // is the first that may differ.
    const std::uint32_t first = from > start ? from - 1 : start;
    std::uint32_t cur = entries_[first].state;
    std::uint32_t belief = entries_[first].belief;
    bool same = true;  // the current state is the stored one
    for (std::uint32_t j = first;; ++j) {
      const Entry& old = entries_[j];
      const Affected f = same ? state_flags_[cur] : Affected::none;
      const bool last_entry = old.action_node == kNone;
      if (same && f == Affected::none &&
          (last_entry || state_flags_[entries_[j + 1].state] == Affected::none)) {
        // Nothing here changed: the stored step stands.
        if (changed) scratch_.push_back(old);
        if (last_entry) break;
        cur = entries_[j + 1].state;
        belief = entries_[j + 1].belief;
        continue;
      }
      const std::size_t depth = j - start;
      if ((!same || has(f, Affected::transition)) && model_.is_terminal(pool_[cur])) {
        emit(Entry{cur, belief, kNone, kNone, 0.0}, j);
        break;
      }
      if (last_entry) {
        const double leaf =
            same && !leaf_affected(f) ? old.reward : leaf_value(State(pool_[cur]), depth);
        emit(Entry{cur, belief, kNone, kNone, leaf}, j);
        break;
      }
      const std::uint32_t an = old.action_node;
      const Entry next_old = entries_[j + 1];
      const Affected next_flags = same ? state_flags_[next_old.state] : Affected::none;
      std::uint32_t next = next_old.state;
      std::uint32_t child = next_old.belief;
      double reward = old.reward;
      const State state = pool_[cur];
      const Action& action = actions_[an];
      const bool redraw =
          !same || has(f, Affected::transition) || has(next_flags, Affected::deleted);
      bool keep = !redraw;
      std::optional<State> drawn;
      if (redraw) {
        if constexpr (HasTransitionProbability<Model>) {
          if (same) {
            const State& stored = pool_[next_old.state];
            const double p_new = has(next_flags, Affected::deleted)
                                     ? 0.0
                                     : probability(model_, state, action, stored);
            const double p_old = probability(previous, state, action, stored);
            keep = p_old > 0.0 && (p_new >= p_old || bernoulli(rng_, p_new / p_old));
            if (!keep) drawn = draw_residual(previous, state, action);
          }
        }
        if (!keep && !drawn) {
          drawn = model_.next_state(state, action, rng_);
          ++model_steps_;
        }
      }
      if (keep) {
        if (has(f, Affected::reward)) {
          reward = static_cast<double>(model_.reward(state, action, pool_[next]));
        }
        if (has(next_flags, Affected::observation)) {
          child = child_for(an, key_of(model_.observe(pool_[next], action, rng_)));
        }
      } else {
        const Observation o = model_.observe(*drawn, action, rng_);
        reward = static_cast<double>(model_.reward(state, action, *drawn));
        child = child_for(an, key_of(o));
        next = pool_.intern(*drawn);
      }
      check_reward(reward);
      emit(Entry{cur, belief, an, kNone, reward}, j);
      if (child != next_old.belief) {
        // Another branch: the episode ends at its belief, valued as a new leaf.
        rerouted = true;
        emit(Entry{next, child, kNone, kNone, leaf_value(State(pool_[next]), depth + 1)}, j + 1);
        path_same = false;
        break;
      }
      same = same && next == next_old.state;
      cur = next;
      belief = child;
    }

    if (!changed) {
      ++result.episodes_kept;
      return start;
    }
    ++result.episodes_repaired;
    result.episodes_rerouted += rerouted;
    accumulate(start, last, -1);
    if (path_same && scratch_.size() == last - start + 1) {
      for (std::size_t k = 0; k < scratch_.size(); ++k) {
        entries_[start + k].reward = scratch_[k].reward;
      }
      accumulate(start, last, +1);
      return start;
    }
    kill(start, last);
    const std::uint32_t copy = index(entries_.size());
    for (const Entry& n : scratch_) {
      const std::uint32_t e = push_entry_id(n.state, n.belief);
      entries_[e].action_node = n.action_node;
      entries_[e].reward = n.reward;
    }
    accumulate(copy, index(entries_.size() - 1), +1);
    return copy;
  }

  /// P(next | s, a) under `model`, checked.
  static double probability(const Model& model, const State& s, const Action& a,
                            const State& next) {
    const double p = static_cast<double>(model.transition_probability(s, a, next));
    if (!(p >= 0.0 && p <= 1.0 + 1e-9)) {
      detail::raise<ModelError>(
          "abt::Solver::apply_changes: the model's transition_probability() returned " +
          detail::format_number(p));
    }
    return p;
  }

  /// A next state from the part of the new transition distribution that the
  /// old one lacks, (P_new - P_old)+, by rejection from P_new. When 1000 draws
  /// find none (the two differ by a sliver), the last draw is taken as it is.
  State draw_residual(const Model& previous, const State& s, const Action& a) {
    State x = model_.next_state(s, a, rng_);
    ++model_steps_;
    for (int attempt = 0; attempt < 1000; ++attempt) {
      const double p_new = probability(model_, s, a, x);
      const double p_old = probability(previous, s, a, x);
      if (p_old < p_new && bernoulli(rng_, 1.0 - p_old / p_new)) return x;
      x = model_.next_state(s, a, rng_);
      ++model_steps_;
    }
    return x;
  }

  /// Marks entries first..last dead; the next re-rooting drops them.
  void kill(std::uint32_t first, std::uint32_t last) {
    for (std::uint32_t i = first; i <= last; ++i) entries_[i].belief = kNone;
  }

  /// Gives the root a particle for each of its deleted ones (see apply_changes).
  template <class FlagsOf>
  void resample_deleted(const std::vector<State>& deleted, const FlagsOf& flags_of,
                        ChangeResult& result) {
    const std::size_t survivors = histories_.size();
    for (const State& gone : deleted) {
      if (at_initial_belief_) {
        add_particle(model_.sample_initial_state(rng_));
      } else if constexpr (HasRelocation<Model>) {
        State moved = model_.relocate(gone, rng_);
        if (has(flags_of(moved), Affected::deleted)) {
          detail::raise<ModelError>(
              "abt::Solver::apply_changes: the model's relocate() returned a state that the "
              "change deletes");
        }
        add_particle(moved);
      } else {
        if (survivors == 0) continue;
        add_particle(pool_[entries_[histories_[uniform_index(rng_, survivors)]].state]);
      }
      ++result.particles_resampled;
    }
  }

  /// `rebuild`: the tree goes, and every episode runs again from the state
  /// it started from. The root's particles that had no episode stay; deleted
  /// ones are replaced as `repair` replaces them. Before the first `update`
  /// the root is the initial belief: it is sampled again, and as many
  /// episodes run from it.
  template <class FlagsOf>
  void rebuild_tree(const FlagsOf& flags_of, ChangeResult& result) {
    std::vector<State> starts;
    std::vector<State> particles;
    std::vector<State> deleted;
    std::size_t episodes = 0;
    for (std::uint32_t start : histories_) {
      const Entry& e = entries_[start];
      const State& s = pool_[e.state];
      episodes += e.action_node != kNone;
      if (has(state_flags_[e.state], Affected::deleted)) {
        deleted.push_back(s);
      } else {
        (e.action_node != kNone ? starts : particles).push_back(s);
      }
    }
    result.episodes_removed = histories_.size();
    if (at_initial_belief_) {
      reset();
      if (episodes > 0) result.episodes_rerun = improve(Budget::episodes(episodes)).episodes;
      return;
    }
    clear_storage();
    belief_nodes_.push_back(BeliefNode{});
    for (const State& s : particles) add_particle(s);
    resample_deleted(deleted, flags_of, result);
    for (const State& s : starts) run_one_episode(&s);
    result.episodes_rerun = starts.size();
  }

  /// After a model exception in a repair: keeps only the root's particles that
  /// were not deleted, with no tree.
  void keep_surviving_particles() {
    if (at_initial_belief_) {
      reset();
      return;
    }
    std::vector<State> kept;
    for (std::uint32_t start : histories_) {
      const Entry& e = entries_[start];
      if (e.belief == kNone) continue;
      if (e.state < state_flags_.size() && has(state_flags_[e.state], Affected::deleted)) continue;
      kept.push_back(pool_[e.state]);
    }
    clear_storage();
    belief_nodes_.push_back(BeliefNode{});
    for (const State& s : kept) add_particle(s);
  }

  /// `replay`: every node's statistics from the stored episodes alone.
  void recompute_statistics() {
    for (std::size_t an = 0; an < action_nodes_.size(); ++an) {
      action_nodes_[an].total = 0.0;
      action_nodes_[an].visits = 0;
    }
    for (std::size_t b = 0; b < belief_nodes_.size(); ++b) {
      belief_nodes_[b].n_tried = 0;
      belief_nodes_[b].visits = 0;
    }
    for (std::uint32_t start : histories_) accumulate(start, episode_end(start), +1);
  }

  /// Tops the root up with states consistent with (action, observation).
  void replenish(const std::vector<State>& previous, const Action& action,
                 const Observation& observation, const Key& key, std::size_t wanted) {
    std::size_t added = 0;
    if (!previous.empty()) {
      const std::size_t per = options_.replenish_attempts_per_particle;
      const std::size_t attempts = per > std::numeric_limits<std::size_t>::max() / wanted
                                       ? std::numeric_limits<std::size_t>::max()
                                       : wanted * per;
      for (std::size_t i = 0; i < attempts && added < wanted; ++i) {
        const State& s = previous[uniform_index(rng_, previous.size())];
        if (model_.is_terminal(s)) continue;
        auto st = model_.step(s, action, rng_);
        if (key_of(st.observation) == key) {
          add_particle(st.next_state);
          ++added;
        }
      }
    }
    if constexpr (HasObservationLikelihood<Model>) {
      if (added < wanted && !previous.empty()) {
        added += replenish_weighted(previous, action, observation, wanted - added);
      }
    }
    if constexpr (HasParticleGeneration<Model>) {
      if (added < wanted) {
        std::vector<State> generated = model_.generate_particles(
            std::span<const State>(previous), action, observation, wanted - added, rng_);
        for (State& s : generated) {
          if (added == wanted) break;
          add_particle(s);
          ++added;
        }
      }
    }
    (void)observation;
  }

  /// Likelihood weighting: propagate candidates through the model, weight each
  /// by p(o | a, s'), and resample them systematically.
  std::size_t replenish_weighted(const std::vector<State>& previous, const Action& action,
                                 const Observation& observation, std::size_t wanted) {
    std::vector<State> candidates;
    std::vector<double> cumulative;
    candidates.reserve(wanted);
    cumulative.reserve(wanted);
    double total = 0.0;
    for (std::size_t i = 0; i < wanted; ++i) {
      const State& s = previous[uniform_index(rng_, previous.size())];
      if (model_.is_terminal(s)) continue;
      auto st = model_.step(s, action, rng_);
      const double w =
          static_cast<double>(model_.observation_likelihood(st.next_state, action, observation));
      if (!(w >= 0.0) || !std::isfinite(w)) {
        detail::raise<ModelError>("abt::Solver: observation_likelihood() returned " +
                                  detail::format_number(w));
      }
      if (w == 0.0) continue;
      total += w;
      candidates.push_back(std::move(st.next_state));
      cumulative.push_back(total);
    }
    if (total <= 0.0) return 0;
    const double stride = total / static_cast<double>(wanted);
    double target = uniform01(rng_) * stride;
    std::size_t j = 0;
    for (std::size_t i = 0; i < wanted; ++i, target += stride) {
      while (j + 1 < cumulative.size() && cumulative[j] < target) ++j;
      add_particle(candidates[j]);
    }
    return wanted;
  }

  Model model_;
  SolverOptions options_;
  Rng rng_;
  double discount_ = 1.0;
  std::size_t depth_limit_ = 0;
  bool at_initial_belief_ = true;
  std::size_t model_steps_ = 0;

  // The tree and the histories, in blocks: growth never copies them.
  detail::ChunkedVector<BeliefNode> belief_nodes_;
  detail::ChunkedVector<ActionNode> action_nodes_;
  detail::ChunkedVector<Action> actions_;  ///< the action of each action node
  detail::ChunkedVector<Edge> edges_;
  detail::ChunkedVector<Entry> entries_;
  std::vector<std::uint32_t> histories_;  ///< first entry of each history
  detail::StatePool<State> pool_;
  std::vector<std::uint32_t> map_;         ///< reroot's renumbering, kept to reuse its memory
  std::vector<bool> live_states_;          ///< reroot's marks of the states still used
  std::vector<std::uint32_t> state_head_;  ///< per pool state: its newest entry, or kNone
  std::vector<std::uint32_t> state_uses_;  ///< per pool state: entries indexed under it
  std::vector<Affected> state_flags_;      ///< apply_changes: the flags of each pool state
  std::vector<Entry> scratch_;             ///< apply_changes: the episode being repaired
};

}  // namespace abt
