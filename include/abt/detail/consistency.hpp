#pragma once
/// A debug check of the solver's bookkeeping, for tests: every node's
/// statistics are recomputed from the stored episodes and compared, and the
/// history starts, the links between entries and beliefs and the state index
/// are checked. It walks the whole tree, so it is no part of the planning loop
/// nor of the API; `abt::detail::check_consistency(solver)` (declared with the
/// solver, abt/solver.hpp) calls it on a solver's tree.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "abt/detail/belief_tree.hpp"
#include "abt/detail/format.hpp"
#include "abt/errors.hpp"

namespace abt::detail {

[[noreturn]] inline void inconsistency(const std::string& what) {
  raise<LogicError>("abt::detail::check_consistency: " + what);
}

/// What the stored episodes add up to, per node.
struct EpisodeTally {
  std::vector<double> total;      ///< per action node: the sum of the returns
  std::vector<double> magnitude;  ///< per action node: the sum of their magnitudes
  std::vector<std::uint32_t> visits;         ///< per action node
  std::vector<std::uint32_t> belief_visits;  ///< per belief
  std::size_t live = 0;                      ///< entries in the histories
};

/// Walks every history, checking where it starts and that each of its steps
/// follows an edge, and adds up its returns.
template <class Tree>
EpisodeTally tally_episodes(const Tree& tree, double discount) {
  EpisodeTally t{std::vector<double>(tree.action_nodes.size(), 0.0),
                 std::vector<double>(tree.action_nodes.size(), 0.0),
                 std::vector<std::uint32_t>(tree.action_nodes.size(), 0),
                 std::vector<std::uint32_t>(tree.beliefs.size(), 0)};
  const auto& entries = tree.entries;
  for (std::size_t h = 0; h < tree.histories.size(); ++h) {
    const std::uint32_t start = tree.histories[h];
    if (h > 0 && tree.histories[h - 1] >= start) {
      inconsistency("the history starts are not ascending");
    }
    if (start >= entries.size() || entries[start].belief != Tree::kRoot) {
      inconsistency("history " + std::to_string(h) + " does not start at the root");
    }
    if (start > 0 && entries[start - 1].action_node != Tree::kNone) {
      inconsistency("history " + std::to_string(h) + " starts inside another episode");
    }
    const std::uint32_t last = tree.episode_end(start);
    t.live += last - start + 1;
    double g = entries[last].reward;
    for (std::uint32_t i = last; i-- > start;) {
      const auto& e = entries[i];
      if (e.belief == Tree::kNone) {
        inconsistency("entry " + std::to_string(i) + " is dead but in a history");
      }
      if (tree.find_edge_from(e.action_node, entries[i + 1].belief) == Tree::kNone) {
        inconsistency("entry " + std::to_string(i + 1) +
                      " is in a belief that its action has no edge to");
      }
      g = e.reward + discount * g;
      t.total[e.action_node] += g;
      t.magnitude[e.action_node] += std::abs(g);
      ++t.visits[e.action_node];
      ++t.belief_visits[e.belief];
    }
  }
  return t;
}

/// Compares every node's statistics with the tally; the sums of returns within
/// `tolerance`, relative.
template <class Tree>
void check_statistics(const Tree& tree, const EpisodeTally& t, double tolerance) {
  for (std::uint32_t an = 0; an < tree.action_nodes.size(); ++an) {
    const auto& node = tree.action_nodes[an];
    if (node.visits != t.visits[an]) {
      inconsistency("action node " + std::to_string(an) + " counts " +
                    std::to_string(node.visits) + " visits; its episodes make " +
                    std::to_string(t.visits[an]));
    }
    if (std::abs(node.total - t.total[an]) > tolerance * std::max(1.0, t.magnitude[an])) {
      inconsistency("action node " + std::to_string(an) + " holds the return sum " +
                    format_number(node.total) + "; its episodes give " +
                    format_number(t.total[an]));
    }
  }
  for (std::uint32_t b = 0; b < tree.beliefs.size(); ++b) {
    const auto& node = tree.beliefs[b];
    std::uint32_t tried = 0;
    for (std::uint32_t i = 0; i < node.n_actions; ++i) tried += t.visits[node.first_action + i] > 0;
    if (node.visits != t.belief_visits[b] || node.n_tried != tried) {
      inconsistency("belief " + std::to_string(b) + " counts " + std::to_string(node.visits) +
                    " visits and " + std::to_string(node.n_tried) +
                    " tried actions; its episodes make " + std::to_string(t.belief_visits[b]) +
                    " and " + std::to_string(tried));
    }
  }
}

/// Checks that the state index reaches exactly the `live` entries of the
/// histories, each under the state it holds, and that no other entry lives.
template <class Tree>
void check_state_index(const Tree& tree, std::size_t live) {
  std::size_t indexed = 0;
  for (std::uint32_t id = 0; id < tree.state_head.size(); ++id) {
    for (std::uint32_t e = tree.state_head[id]; e != Tree::kNone;
         e = tree.entries[e].next_same_state) {
      if (tree.entries[e].state != id) {
        inconsistency("entry " + std::to_string(e) + " is indexed under a state it does not hold");
      }
      indexed += tree.entries[e].belief != Tree::kNone;
    }
  }
  std::size_t alive = 0;
  tree.entries.for_each([&](std::size_t, const auto& e) { alive += e.belief != Tree::kNone; });
  if (alive != live) {
    inconsistency(std::to_string(alive) + " live entries, of which the histories hold " +
                  std::to_string(live));
  }
  if (indexed != live) {
    inconsistency("the state index reaches " + std::to_string(indexed) + " of " +
                  std::to_string(live) + " live entries");
  }
}

/// The whole check of `tree`, whose returns are discounted by `discount`.
/// Throws abt::LogicError naming the first discrepancy.
template <class State, class Action, class Key>
void check_tree_consistency(const BeliefTree<State, Action, Key>& tree, double discount,
                            double tolerance) {
  const EpisodeTally t = tally_episodes(tree, discount);
  check_statistics(tree, t, tolerance);
  check_state_index(tree, t.live);
}

}  // namespace abt::detail
