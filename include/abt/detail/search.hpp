#pragma once
/// The solver's state and its episodes: what every part of the solver works
/// on (the model, the random stream, the tree), and the sampling of one
/// episode into the tree.
///
/// An episode starts from a root particle, descends by UCB1 (untried actions
/// first, in random order), takes one untried action, and values the new leaf
/// with the model's heuristic or a rollout; its discounted returns are then
/// added to the action nodes it passed (mean backup). The episode loop makes no
/// virtual call and allocates only when a vector grows. Everything random comes
/// from the one `rng` (a paired episode's stream is seeded from it), so the
/// same seed and the same calls give the same tree.
///
/// With `paired_root` (common random numbers at the root) an episode picks
/// its root action first, by UCB1, and then the particle: the k-th paired
/// episode of every root action starts from the k-th particle of one random
/// order of the root's particles, with a random stream seeded from k.
///
/// `Search` holds that state in public members: the solver's parts
/// (`abt::Solver` in abt/solver.hpp, replenishment, repair) share it, and the
/// solver keeps it private, so it is no part of the API.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <ranges>
#include <string>
#include <utility>
#include <vector>

#include "abt/detail/belief_tree.hpp"
#include "abt/detail/format.hpp"
#include "abt/errors.hpp"
#include "abt/model.hpp"
#include "abt/random.hpp"

// A function of the episode loop that must stay inlined there although it has
// another caller (GCC and Clang; elsewhere a plain inline). Undefined at the
// end of this header.
#if defined(__GNUC__) || defined(__clang__)
#define ABT_ALWAYS_INLINE [[gnu::always_inline]] inline
#else
#define ABT_ALWAYS_INLINE inline
#endif

namespace abt::detail {

/// What the episodes take from `SolverOptions`, in their own terms.
struct EpisodeSettings {
  double exploration = 1.0;
  std::size_t depth_limit = 90;  ///< max_depth, shortened by the discount cutoff
  std::size_t rollout_depth = 90;
  std::size_t initial_particles = 1000;
  bool heuristic_leaves = false;  ///< leaves take the model's heuristic, not a rollout
  bool paired_root = false;       ///< root actions draw their particles in one shared order
};

template <class Model>
struct Search {
  using State = typename Model::State;
  using Action = typename Model::Action;
  using Observation = typename Model::Observation;
  using Key = ObservationKey<Model>;
  using Tree = BeliefTree<State, Action, Key>;
  static constexpr std::uint32_t kNone = Tree::kNone;
  static constexpr std::uint32_t kRoot = Tree::kRoot;

  Search(Model m, std::uint64_t seed) : model(std::move(m)), rng(seed) {}

  Model model;
  Rng rng;
  double discount = 1.0;
  EpisodeSettings settings;
  /// The root is the initial belief (no update yet): root states are drawn
  /// from the model's initial distribution rather than from the particles.
  bool at_initial_belief = true;
  std::size_t model_steps = 0;  ///< calls of the model's simulation so far
  Tree tree;

  /// Forgets the tree and starts again from the initial belief.
  void reset() {
    tree.clear();
    root_changed();
    at_initial_belief = true;
    for (std::size_t i = 0; i < settings.initial_particles; ++i) {
      tree.add_particle(model.sample_initial_state(rng));
    }
  }

  Key key_of(const Observation& o) const {
    if constexpr (HasObservationKey<Model>) {
      return model.observation_key(o);
    } else {
      return o;
    }
  }

  /// How many legal actions `legal` (the model's actions(s) for a state
  /// that is not terminal) holds; none breaks the model's contract.
  template <class Range>
  static std::size_t legal_count(const Range& legal) {
    const auto n = std::ranges::size(legal);
    if (n == 0) {
      raise<ModelError>(
          "abt::Solver: the model's actions() returned no action for a "
          "non-terminal state");
    }
    return static_cast<std::size_t>(n);
  }

  static void check_reward(double r) {
    if (!std::isfinite(r)) [[unlikely]] {
      raise<ModelError>("abt::Solver: the model's step() returned the reward " +
                        format_number(r));
    }
  }

  /// One episode: descend by UCB from a root state, expand one new belief,
  /// value it, and back the discounted returns up the episode. `start`: the
  /// state to start from; null, one sampled from the root.
  void run_episode(const State* start = nullptr) {
    // Paired (paired_root, at an expanded root): the root's action comes
    // first and the particle after it, and the episode draws its randomness
    // from a stream of its own.
    if (start == nullptr && settings.paired_root && !tree.histories.empty() &&
        tree.beliefs[kRoot].first_action != kNone) [[unlikely]] {
      const std::uint32_t an = select_action(kRoot);
      State s = paired_root_state(an);
      Rng stream(derive_seed(root_salt, paired_index(an)));
      std::swap(rng, stream);
      struct Restore {
        Rng& a;
        Rng& b;
        ~Restore() { std::swap(a, b); }
      } restore{rng, stream};
      const std::size_t k = paired_index(an);
      const double g = descend(std::move(s), an);
      // Kept only while every earlier paired episode of the action was (an
      // episode the model threw in leaves a gap, after which nothing pairs).
      auto& returns = paired_returns[an - tree.beliefs[kRoot].first_action];
      if (returns.size() == k) returns.push_back(g);
      return;
    }
    descend(start != nullptr    ? *start
            : at_initial_belief ? model.sample_initial_state(rng)
                                : sample_root_state(),
            kNone);
  }

  /// The episode from root state `s`; `root_action`: the root's action node
  /// to take first (kNone: by UCB1, as at every other node). Returns the
  /// episode's discounted return from the root.
  double descend(State s, std::uint32_t root_action) {
    const std::uint32_t first = Tree::index(tree.entries.size());
    tree.histories.push_back(first);
    tree.push_entry(s, kRoot);
    std::uint32_t b = kRoot;
    double leaf = 0.0;
    for (std::size_t depth = 0;; ++depth) {
      if (depth >= settings.depth_limit || model.is_terminal(s)) break;
      if (tree.beliefs[b].first_action == kNone) expand(b, s);
      const std::uint32_t an = depth == 0 && root_action != kNone ? root_action : select_action(b);
      auto st = model.step(s, tree.actions[an], rng);
      ++model_steps;
      check_reward(st.reward);
      auto& entry = tree.entries.back();
      entry.action_node = an;
      entry.reward = st.reward;
      const Key key = key_of(st.observation);
      std::uint32_t child = tree.find_edge(an, key);
      const bool is_new = child == kNone;
      if (is_new) child = tree.add_child(an, key);
      s = std::move(st.next_state);
      tree.push_entry(s, child);
      if (st.terminal) break;
      if (is_new) {
        leaf = leaf_value(s, depth + 1);
        break;
      }
      b = child;
    }
    tree.entries.back().reward = leaf;
    return tree.accumulate(first, Tree::index(tree.entries.size() - 1), +1, discount);
  }

  /// The value a new leaf at `s`, `depth` steps below the root, starts with.
  double leaf_value(const State& s, std::size_t depth) {
    if (depth >= settings.depth_limit || model.is_terminal(s)) return 0.0;
    if constexpr (HasHeuristic<Model>) {
      if (settings.heuristic_leaves) {
        const double h = static_cast<double>(model.heuristic_value(s));
        if (!std::isfinite(h)) {
          raise<ModelError>("abt::Solver: the model's heuristic_value() returned " +
                            format_number(h));
        }
        return h;
      }
    }
    return rollout(s, depth);
  }

  /// Forgets the shared order of the root's particles (the root's particles
  /// changed: a new root, replenished or repaired histories).
  void root_changed() {
    root_order.clear();
    paired_returns.clear();
  }

  /// The root action node that the paired comparison picks with `fallback`
  /// (a root action node) as the default: another root action takes its
  /// place only if, over the paired episodes both had (the same particles
  /// and random streams), its mean return exceeds the default's by more
  /// than `margin` standard errors of the mean difference; the largest such
  /// excess wins. kNone when the default has had fewer than two paired
  /// episodes.
  std::uint32_t paired_choice(std::uint32_t fallback, double margin) const {
    const std::uint32_t first = tree.beliefs[kRoot].first_action;
    const std::size_t d = fallback - first;
    if (d >= paired_returns.size() || paired_returns[d].size() < 2) return kNone;
    const std::vector<double>& base = paired_returns[d];
    std::uint32_t best = fallback;
    double best_excess = 0.0;
    for (std::size_t i = 0; i < paired_returns.size(); ++i) {
      const std::size_t m = std::min(paired_returns[i].size(), base.size());
      if (i == d || m < 2) continue;
      double sum = 0.0;
      double squares = 0.0;
      for (std::size_t k = 0; k < m; ++k) {
        const double diff = paired_returns[i][k] - base[k];
        sum += diff;
        squares += diff * diff;
      }
      const double n = static_cast<double>(m);
      const double mean = sum / n;
      const double variance = std::max(0.0, (squares - n * mean * mean) / (n - 1.0));
      const double excess = mean - margin * std::sqrt(variance / n);
      if (excess > best_excess) {
        best_excess = excess;
        best = first + Tree::index(i);
      }
    }
    return best;
  }

 private:
  /// The particles' order that paired_root draws from: a random permutation
  /// of the root's histories as they were at the first paired draw.
  std::vector<std::uint32_t> root_order;
  std::uint64_t root_salt = 0;  ///< seeds the paired episodes' streams
  /// The root actions' visits at the first paired draw (a kept subtree's),
  /// which the pairing counts from.
  std::vector<std::uint32_t> root_base;
  /// Each root action's paired returns (the discounted return from the
  /// root), in pairing order: the k-th of every action shares its particle
  /// and stream with the k-th of the others.
  std::vector<std::vector<double>> paired_returns;

  State sample_root_state() { return tree.root_state(uniform_index(rng, tree.histories.size())); }

  /// The particle of root action `an`'s next episode: the next in the
  /// shared order after the paired episodes that action has had.
  State paired_root_state(std::uint32_t an) {
    const std::size_t n = tree.histories.size();
    if (root_order.empty() || root_order.size() > n) {
      root_order.resize(n);
      for (std::size_t i = 0; i < n; ++i) root_order[i] = static_cast<std::uint32_t>(i);
      for (std::size_t i = n; i > 1; --i) {
        std::swap(root_order[i - 1], root_order[uniform_index(rng, i)]);
      }
      root_salt = rng();
      const auto& root = tree.beliefs[kRoot];
      root_base.resize(root.n_actions);
      paired_returns.assign(root.n_actions, {});
      for (std::uint32_t i = 0; i < root.n_actions; ++i) {
        root_base[i] = tree.action_nodes[root.first_action + i].visits;
      }
    }
    return tree.root_state(root_order[paired_index(an) % root_order.size()]);
  }

  /// How many paired episodes root action `an` has had.
  std::size_t paired_index(std::uint32_t an) const {
    return tree.action_nodes[an].visits - root_base[an - tree.beliefs[kRoot].first_action];
  }

  /// Gives belief `b` its action nodes, from the legal actions of `s`.
  void expand(std::uint32_t b, const State& s) {
    auto&& legal = model.actions(s);
    const std::size_t n = legal_count(legal);
    const std::uint32_t first = Tree::index(tree.action_nodes.size());
    for (const auto& a : legal) {
      tree.actions.push_back(static_cast<Action>(a));
      tree.action_nodes.push_back(typename Tree::ActionNode{});
    }
    tree.beliefs[b].first_action = first;
    tree.beliefs[b].n_actions = Tree::index(n);
  }

  /// UCB1 with untried actions first, chosen uniformly among the untried.
  /// Inlined into the episode loop (it has a second caller, the paired root).
  ABT_ALWAYS_INLINE std::uint32_t select_action(std::uint32_t b) {
    const auto& node = tree.beliefs[b];
    const std::uint32_t first = node.first_action;
    if (node.n_tried < node.n_actions) {
      auto pick = uniform_index(rng, node.n_actions - node.n_tried);
      for (std::uint32_t i = first;; ++i) {
        if (tree.action_nodes[i].visits == 0 && pick-- == 0) return i;
      }
    }
    const double log_n = std::log(static_cast<double>(node.visits));
    std::uint32_t best = first;
    double best_score = -std::numeric_limits<double>::infinity();
    for (std::uint32_t i = first; i < first + node.n_actions; ++i) {
      const auto& an = tree.action_nodes[i];
      const double n = an.visits;
      const double score = an.total / n + settings.exploration * std::sqrt(log_n / n);
      if (score > best_score) {
        best_score = score;
        best = i;
      }
    }
    return best;
  }

  double rollout(State s, std::size_t depth) {
    double value = 0.0;
    double weight = 1.0;
    for (std::size_t steps = 0; steps < settings.rollout_depth && depth < settings.depth_limit;
         ++steps, ++depth) {
      if (model.is_terminal(s)) break;
      Action a = rollout_action(s);
      auto st = model.step(s, a, rng);
      ++model_steps;
      check_reward(st.reward);
      value += weight * st.reward;
      weight *= discount;
      if (st.terminal) break;
      s = std::move(st.next_state);
    }
    return value;
  }

  Action rollout_action(const State& s) {
    if constexpr (HasRolloutPolicy<Model>) {
      return model.rollout_action(s, rng);
    } else {
      auto&& legal = model.actions(s);
      return static_cast<Action>(legal[uniform_index(rng, legal_count(legal))]);
    }
  }
};

}  // namespace abt::detail

#undef ABT_ALWAYS_INLINE
