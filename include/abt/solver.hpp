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
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "abt/budget.hpp"
#include "abt/detail/chunked_vector.hpp"
#include "abt/detail/state_pool.hpp"
#include "abt/errors.hpp"
#include "abt/model.hpp"
#include "abt/random.hpp"

namespace abt {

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
  budget_spent,    ///< a limit of the budget was reached
  stopped,         ///< the budget's stop token was triggered
  no_particles,    ///< the current belief is empty (after a depletion)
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
                                std::to_string(discount_) + ", outside (0, 1]");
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
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                                          wall_start).count();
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
      out.push_back({actions_[root.first_action + i],
                     an.visits ? an.total / an.visits : 0.0, an.visits});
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
              edges_.bytes() +
              entries_.bytes() +
              (histories_.capacity() + map_.capacity()) * sizeof(std::uint32_t) +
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

  /// A belief node's particles are the entries that reach it, linked through
  /// `Entry::next_in_belief`. The root's particles are also exactly the first
  /// entries of the histories (every history starts at the root), which is
  /// the array the solver samples start states from.
  struct BeliefNode {
    std::uint32_t first_particle = kNone;
    std::uint32_t particle_count = 0;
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
  /// `histories_` holds the index of each episode's first entry.
  struct Entry {
    std::uint32_t state;
    std::uint32_t belief;
    std::uint32_t action_node;     ///< kNone on an episode's last entry
    std::uint32_t next_in_belief;  ///< the belief's next particle, or kNone
    double reward;
  };

  static void validate(const SolverOptions& o) {
    auto bad = [](const std::string& what) {
      detail::raise<InvalidArgument>("abt::SolverOptions: " + what);
    };
    if (!(o.exploration >= 0.0) || !std::isfinite(o.exploration)) {
      bad("exploration is " + std::to_string(o.exploration) + "; it must be finite and >= 0");
    }
    if (o.max_depth == 0) bad("max_depth is 0; it must be at least 1");
    if (!(o.discount_cutoff >= 0.0 && o.discount_cutoff < 1.0)) {
      bad("discount_cutoff is " + std::to_string(o.discount_cutoff) + "; it must be in [0, 1)");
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
      if (d < static_cast<double>(limit)) limit = std::max<std::size_t>(1, static_cast<std::size_t>(d));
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
    const std::uint32_t e = index(entries_.size());
    BeliefNode& node = belief_nodes_[belief];
    entries_.push_back(Entry{pool_.intern(state), belief, kNone, node.first_particle, 0.0});
    node.first_particle = e;
    ++node.particle_count;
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

  /// How many legal actions `legal` (the model's actions(s) for a state
  /// that is not terminal) holds; none breaks the model's contract.
  template <class Range>
  static std::size_t legal_count(const Range& legal) {
    const auto n = std::ranges::size(legal);
    if (n == 0) {
      detail::raise<ModelError>("abt::Solver: the model's actions() returned no action for a "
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
                                    std::to_string(h));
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
                                std::to_string(r));
    }
  }

  /// One episode: descend by UCB from a sampled root state, expand one new
  /// belief, value it, and back the discounted returns up the episode.
  void run_one_episode() {
    State s = at_initial_belief_ ? model_.sample_initial_state(rng_) : sample_root_state();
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
      if (is_new) {
        child = index(belief_nodes_.size());
        belief_nodes_.push_back(BeliefNode{});
        edges_.push_back(Edge{key, child, action_nodes_[an].first_edge});
        action_nodes_[an].first_edge = index(edges_.size() - 1);
      }
      s = std::move(st.next_state);
      push_entry(s, child);
      if (st.terminal) break;
      if (is_new) {
        leaf = leaf_value(s, depth + 1);
        break;
      }
      b = child;
    }
    backup(first, leaf);
  }

  State sample_root_state() {
    return pool_[entries_[histories_[uniform_index(rng_, histories_.size())]].state];
  }

  void backup(std::uint32_t first, double leaf) {
    double g = leaf;
    for (std::size_t i = entries_.size() - 1; i-- > first;) {
      const Entry& e = entries_[i];
      g = e.reward + discount_ * g;
      ActionNode& an = action_nodes_[e.action_node];
      an.total += g;
      BeliefNode& node = belief_nodes_[e.belief];
      if (an.visits++ == 0) ++node.n_tried;
      ++node.visits;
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
      if (map_[entries_[i].belief] != kNone) map_[entry_base + i] = index(kept_entries++);
    }
    for (std::size_t i = 0; i < entries_.size(); ++i) {
      const std::uint32_t to = map_[entry_base + i];
      if (to == kNone) continue;
      Entry e = entries_[i];
      e.belief = map_[e.belief];
      e.action_node = remap(e.action_node, action_base);
      e.next_in_belief = remap(e.next_in_belief, entry_base);
      live_states_[e.state] = true;
      entries_[to] = e;
      if (e.belief == kRoot) histories_.push_back(to);
    }
    entries_.truncate(kept_entries);

    for (std::size_t b = child; b < n_beliefs; ++b) {
      const std::uint32_t to = map_[b];
      if (to == kNone) continue;
      BeliefNode node = belief_nodes_[b];
      node.first_particle = remap(node.first_particle, entry_base);
      node.first_action = remap(node.first_action, action_base);
      belief_nodes_[to] = node;
    }
    belief_nodes_.truncate(kept);

    // The pool is compacted only when most of it is dead: it is the one part
    // whose compaction costs a rehash.
    std::size_t live = 0;
    for (std::size_t id = 0; id < live_states_.size(); ++id) live += live_states_[id];
    if (live * 2 < pool_.size()) {
      std::vector<std::uint32_t> state_map;
      pool_.compact(live_states_, state_map);
      for (std::size_t i = 0; i < entries_.size(); ++i) entries_[i].state = state_map[entries_[i].state];
    }
    if (histories_.capacity() > 4096 && histories_.size() * 4 < histories_.capacity()) {
      histories_.shrink_to_fit();
    }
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
        std::vector<State> generated =
            model_.generate_particles(std::span<const State>(previous), action, observation,
                                      wanted - added, rng_);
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
      const double w = static_cast<double>(model_.observation_likelihood(st.next_state, action,
                                                                         observation));
      if (!(w >= 0.0) || !std::isfinite(w)) {
        detail::raise<ModelError>("abt::Solver: observation_likelihood() returned " +
                                  std::to_string(w));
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
  std::vector<std::uint32_t> map_;  ///< reroot's renumbering, kept to reuse its memory
  std::vector<bool> live_states_;   ///< reroot's marks of the states still used
};

}  // namespace abt
