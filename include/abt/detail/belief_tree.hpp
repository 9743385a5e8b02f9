#pragma once
/// The solver's storage: the belief tree, the histories, and re-rooting.
///
/// A belief node owns a block of action nodes (one per legal action of the
/// first state that reached it); an action node heads a list of observation
/// edges to child beliefs. Every sampled episode is stored entry by entry
/// (state, the belief it reached, the action node it took, the reward), its
/// entries contiguous; `histories` holds each episode's first entry, which is
/// at the root, so the root's particles are exactly those first entries. A
/// belief is represented by the entries that reach it. The distinct states
/// live once in a pool, and the entries that hold one state are linked from
/// it: the index that model changes use to find what they affect.
///
/// Everything is contiguous and addressed by 32-bit indices. `reroot` keeps
/// one subtree and compacts the storage in place, so memory does not grow from
/// one step to the next. The storage is public to the solver's parts (the
/// episode search, replenishment, repair), which keep its invariants: a
/// node's parent is older than the node, and an episode's entries are
/// contiguous, every one but the last taking an action.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "abt/detail/chunked_vector.hpp"
#include "abt/detail/state_pool.hpp"
#include "abt/errors.hpp"

namespace abt::detail {

template <class State, class Action, class Key>
class BeliefTree {
 public:
  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  static constexpr std::uint32_t kRoot = 0;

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
  /// One step of a stored episode. The entries that hold one state are linked
  /// (newest first) from `state_head`. An entry that a repair replaced is dead
  /// (belief kNone) until the next re-rooting drops it.
  struct Entry {
    std::uint32_t state;
    std::uint32_t belief;           ///< kNone: a dead entry
    std::uint32_t action_node;      ///< kNone on an episode's last entry
    std::uint32_t next_same_state;  ///< the next older entry holding the same state, or kNone
    /// The step's reward; on an episode's last entry, the value its leaf was
    /// given (0 for a terminal state or the depth limit).
    double reward;
  };

  // In blocks: growth never copies the tree or the histories.
  ChunkedVector<BeliefNode> beliefs;
  ChunkedVector<ActionNode> action_nodes;
  ChunkedVector<Action> actions;  ///< the action of each action node
  ChunkedVector<Edge> edges;
  ChunkedVector<Entry> entries;
  std::vector<std::uint32_t> histories;  ///< first entry of each history, ascending
  StatePool<State> pool;
  std::vector<std::uint32_t> state_head;  ///< per pool state: its newest entry, or kNone
  std::vector<std::uint32_t> state_uses;  ///< per pool state: entries indexed under it

  /// Empties everything down to a bare root belief, giving the memory back.
  void clear() {
    beliefs.reset();
    action_nodes.reset();
    actions.reset();
    edges.reset();
    entries.reset();
    std::vector<std::uint32_t>().swap(histories);
    std::vector<std::uint32_t>().swap(map_);
    std::vector<std::uint32_t>().swap(state_head);
    std::vector<std::uint32_t>().swap(state_uses);
    std::vector<bool>().swap(live_states_);
    pool.reset();
    beliefs.push_back(BeliefNode{});
  }

  /// `i` as an index; the 32-bit indices are a limit of the tree's size.
  static std::uint32_t index(std::size_t i) {
    if (i >= kNone) raise<LogicError>("abt::Solver: more than 2^32 - 1 tree items");
    return static_cast<std::uint32_t>(i);
  }

  // ---- entries and histories --------------------------------------------------

  /// Adds a one-entry history holding `state` at the root.
  void add_particle(const State& state) {
    histories.push_back(index(entries.size()));
    push_entry(state, kRoot);
  }

  /// The state of the root's particle `i`.
  [[nodiscard]] const State& root_state(std::size_t i) const {
    return pool[entries[histories[i]].state];
  }

  /// The states of the root's particles (with multiplicity).
  [[nodiscard]] std::vector<State> root_particles() const {
    std::vector<State> out;
    out.reserve(histories.size());
    for (std::size_t i = 0; i < histories.size(); ++i) out.push_back(root_state(i));
    return out;
  }

  std::uint32_t push_entry(const State& state, std::uint32_t belief) {
    return push_entry_id(pool.intern(state), belief);
  }

  /// Appends an entry holding pool state `state`, indexed under it.
  std::uint32_t push_entry_id(std::uint32_t state, std::uint32_t belief) {
    const std::uint32_t e = index(entries.size());
    if (state >= state_head.size()) {
      state_head.resize(state + 1, kNone);
      state_uses.resize(state + 1, 0);
    }
    entries.push_back(Entry{state, belief, kNone, state_head[state], 0.0});
    state_head[state] = e;
    ++state_uses[state];
    return e;
  }

  /// The last entry of the episode that starts at `start`.
  [[nodiscard]] std::uint32_t episode_end(std::uint32_t start) const {
    std::uint32_t last = start;
    while (entries[last].action_node != kNone) ++last;
    return last;
  }

  /// The first entry of the episode that holds entry `e`: episodes are
  /// contiguous, and every one but the last of an episode takes an action.
  [[nodiscard]] std::uint32_t episode_start(std::uint32_t e) const {
    while (e > 0 && entries[e - 1].action_node != kNone) --e;
    return e;
  }

  /// Marks entries first..last dead; the next re-rooting drops them.
  void kill(std::uint32_t first, std::uint32_t last) {
    for (std::uint32_t i = first; i <= last; ++i) entries[i].belief = kNone;
  }

  /// Drops the histories that start at `removed` (ascending, like `histories`)
  /// and appends those that start at `added`. New episodes are stored past
  /// every older entry, so the starts stay ascending.
  void replace_histories(const std::vector<std::uint32_t>& removed,
                         const std::vector<std::uint32_t>& added) {
    if (!removed.empty()) {
      std::size_t r = 0;
      std::size_t out = 0;
      for (std::uint32_t start : histories) {
        if (r < removed.size() && removed[r] == start) {
          ++r;
          continue;
        }
        histories[out++] = start;
      }
      histories.resize(out);
    }
    histories.insert(histories.end(), added.begin(), added.end());
  }

  // ---- nodes and edges --------------------------------------------------------

  /// The root action node with the highest mean return, or kNone when no
  /// action was tried.
  [[nodiscard]] std::uint32_t best_root_action_node() const {
    const BeliefNode& root = beliefs[kRoot];
    std::uint32_t best = kNone;
    double best_q = -std::numeric_limits<double>::infinity();
    for (std::uint32_t i = root.first_action; i < root.first_action + root.n_actions; ++i) {
      const ActionNode& an = action_nodes[i];
      if (an.visits == 0) continue;
      const double q = an.total / an.visits;
      if (q > best_q) {
        best_q = q;
        best = i;
      }
    }
    return best;
  }

  /// The root's child for `action` and `key`, or kNone.
  [[nodiscard]] std::uint32_t find_child(const Action& action, const Key& key) const {
    const BeliefNode& root = beliefs[kRoot];
    for (std::uint32_t i = root.first_action; i < root.first_action + root.n_actions; ++i) {
      if (!(actions[i] == action)) continue;
      return find_edge(i, key);
    }
    return kNone;
  }

  /// The child of `action_node` for `key`, or kNone.
  [[nodiscard]] std::uint32_t find_edge(std::uint32_t action_node, const Key& key) const {
    for (std::uint32_t e = action_nodes[action_node].first_edge; e != kNone; e = edges[e].next) {
      if (edges[e].key == key) return edges[e].child;
    }
    return kNone;
  }

  /// The edge from `action_node` to the belief `child`, or kNone.
  [[nodiscard]] std::uint32_t find_edge_from(std::uint32_t action_node,
                                             std::uint32_t child) const {
    for (std::uint32_t e = action_nodes[action_node].first_edge; e != kNone; e = edges[e].next) {
      if (edges[e].child == child) return e;
    }
    return kNone;
  }

  /// A new belief under `action_node` for observations with `key`.
  std::uint32_t add_child(std::uint32_t action_node, const Key& key) {
    const std::uint32_t child = index(beliefs.size());
    beliefs.push_back(BeliefNode{});
    edges.push_back(Edge{key, child, action_nodes[action_node].first_edge});
    action_nodes[action_node].first_edge = index(edges.size() - 1);
    return child;
  }

  /// The child of `action_node` for `key`, created when there is none.
  std::uint32_t child_for(std::uint32_t action_node, const Key& key) {
    const std::uint32_t child = find_edge(action_node, key);
    return child == kNone ? add_child(action_node, key) : child;
  }

  // ---- statistics -------------------------------------------------------------

  /// Adds (`sign` +1) or takes away (-1) the discounted returns of the episode
  /// whose entries are first..last to the action nodes it took; the leaf value
  /// is the last entry's reward. Returns the episode's discounted return
  /// from its first entry.
  double accumulate(std::uint32_t first, std::uint32_t last, int sign, double discount) {
    double g = entries[last].reward;
    for (std::uint32_t i = last; i-- > first;) {
      const Entry& e = entries[i];
      g = e.reward + discount * g;
      ActionNode& an = action_nodes[e.action_node];
      BeliefNode& node = beliefs[e.belief];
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
    return g;
  }

  /// Every node's statistics from the stored episodes alone.
  void recompute_statistics(double discount) {
    for (std::size_t an = 0; an < action_nodes.size(); ++an) {
      action_nodes[an].total = 0.0;
      action_nodes[an].visits = 0;
    }
    for (std::size_t b = 0; b < beliefs.size(); ++b) {
      beliefs[b].n_tried = 0;
      beliefs[b].visits = 0;
    }
    for (std::uint32_t start : histories) accumulate(start, episode_end(start), +1, discount);
  }

  /// Memory held by the containers (capacity, not size).
  [[nodiscard]] std::size_t bytes() const {
    return pool.bytes() + beliefs.bytes() + action_nodes.bytes() + actions.bytes() +
           edges.bytes() + entries.bytes() +
           (histories.capacity() + map_.capacity() + state_head.capacity() +
            state_uses.capacity()) *
               sizeof(std::uint32_t) +
           live_states_.capacity() / 8;
  }

  // ---- re-rooting -------------------------------------------------------------

  /// Makes `child` (a child of the root) the new root, keeping only its
  /// subtree and the suffixes of the histories that reach it. The storage is
  /// compacted in place, in the original order: a node's parent is always
  /// older than the node, so every kept item moves to a lower index, and the
  /// buffers are reused (fresh pages cost page faults). Capacity is given back
  /// when the kept part is small.
  void reroot(std::uint32_t child) {
    Renumbering r = number_beliefs(child);
    number_actions_and_edges(r);
    move_actions_and_edges(r);
    move_entries(r);
    move_beliefs(r);
    rebuild_state_index();
    if (histories.capacity() > 4096 && histories.size() * 4 < histories.capacity()) {
      histories.shrink_to_fit();
    }
  }

 private:
  /// Where `reroot` keeps each item: map_ holds the new index of every belief,
  /// then (from action_base) of every action node, then of every edge, then of
  /// every entry; kNone for what goes.
  struct Renumbering {
    std::uint32_t child = kNone;  ///< the new root
    std::size_t n_beliefs = 0;    ///< beliefs before re-rooting
    std::size_t action_base = 0;
    std::size_t edge_base = 0;
    std::uint32_t beliefs = 0;  ///< kept, of each kind
    std::uint32_t actions = 0;
    std::uint32_t edges = 0;
  };

  [[nodiscard]] std::uint32_t renumbered(std::uint32_t id, std::size_t base) const {
    return id == kNone ? kNone : map_[base + id];
  }

  /// Numbers the subtree of `child` in one forward pass (children are younger
  /// than their parents), `child` first.
  Renumbering number_beliefs(std::uint32_t child) {
    Renumbering r;
    r.child = child;
    map_.assign(beliefs.size(), kNone);
    map_[child] = 0;
    for (std::size_t b = child; b < beliefs.size(); ++b) {
      if (map_[b] == kNone) continue;
      map_[b] = r.beliefs++;
      const BeliefNode& node = beliefs[b];
      for (std::uint32_t i = 0; i < node.n_actions; ++i) {
        for (std::uint32_t e = action_nodes[node.first_action + i].first_edge; e != kNone;
             e = edges[e].next) {
          map_[edges[e].child] = 0;
        }
      }
    }
    r.n_beliefs = beliefs.size();
    return r;
  }

  /// Numbers the action nodes and edges under the kept beliefs, after the
  /// beliefs in map_.
  void number_actions_and_edges(Renumbering& r) {
    r.action_base = r.n_beliefs;
    r.edge_base = r.action_base + action_nodes.size();
    map_.resize(r.edge_base + edges.size(), kNone);
    for (std::size_t b = r.child; b < r.n_beliefs; ++b) {
      if (map_[b] == kNone) continue;
      const BeliefNode& node = beliefs[b];
      for (std::uint32_t i = 0; i < node.n_actions; ++i) {
        const std::uint32_t an = node.first_action + i;
        map_[r.action_base + an] = 0;
        for (std::uint32_t e = action_nodes[an].first_edge; e != kNone; e = edges[e].next) {
          map_[r.edge_base + e] = 0;
        }
      }
    }
    for (std::size_t an = 0; an < action_nodes.size(); ++an) {
      std::uint32_t& m = map_[r.action_base + an];
      if (m != kNone) m = r.actions++;
    }
    for (std::size_t e = 0; e < edges.size(); ++e) {
      std::uint32_t& m = map_[r.edge_base + e];
      if (m != kNone) m = r.edges++;
    }
  }

  void move_actions_and_edges(const Renumbering& r) {
    for (std::size_t an = 0; an < action_nodes.size(); ++an) {
      const std::uint32_t to = map_[r.action_base + an];
      if (to == kNone) continue;
      ActionNode node = action_nodes[an];
      node.first_edge = renumbered(node.first_edge, r.edge_base);
      action_nodes[to] = node;
      if (to != an) actions[to] = std::move(actions[an]);
    }
    action_nodes.truncate(r.actions);
    actions.truncate(r.actions);
    for (std::size_t e = 0; e < edges.size(); ++e) {
      const std::uint32_t to = map_[r.edge_base + e];
      if (to == kNone) continue;
      Edge edge = std::move(edges[e]);
      edge.child = map_[edge.child];
      edge.next = renumbered(edge.next, r.edge_base);
      edges[to] = std::move(edge);
    }
    edges.truncate(r.edges);
  }

  /// Keeps exactly the entries whose belief is kept; a kept entry at the new
  /// root starts a history. The states they use are marked for the pool.
  void move_entries(const Renumbering& r) {
    live_states_.assign(pool.size(), false);
    histories.clear();
    std::size_t kept = 0;
    const std::size_t entry_base = map_.size();
    map_.resize(entry_base + entries.size(), kNone);
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const std::uint32_t b = entries[i].belief;
      if (b != kNone && map_[b] != kNone) map_[entry_base + i] = index(kept++);
    }
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const std::uint32_t to = map_[entry_base + i];
      if (to == kNone) continue;
      Entry e = entries[i];
      e.belief = map_[e.belief];
      e.action_node = renumbered(e.action_node, r.action_base);
      live_states_[e.state] = true;
      entries[to] = e;
      if (e.belief == kRoot) histories.push_back(to);
    }
    entries.truncate(kept);
  }

  void move_beliefs(const Renumbering& r) {
    for (std::size_t b = r.child; b < r.n_beliefs; ++b) {
      const std::uint32_t to = map_[b];
      if (to == kNone) continue;
      BeliefNode node = beliefs[b];
      node.first_action = renumbered(node.first_action, r.action_base);
      beliefs[to] = node;
    }
    beliefs.truncate(r.beliefs);
  }

  /// Compacts the pool when most of it is dead (it is the one part whose
  /// compaction costs a rehash), then links the same-state entries again,
  /// newest first, without the dropped ones.
  void rebuild_state_index() {
    std::size_t live = 0;
    for (std::size_t id = 0; id < live_states_.size(); ++id) live += live_states_[id];
    std::vector<std::uint32_t> state_map;
    const bool compact_pool = live * 2 < pool.size();
    if (compact_pool) pool.compact(live_states_, state_map);
    state_head.assign(pool.size(), kNone);
    state_uses.assign(pool.size(), 0);
    for (std::size_t i = 0; i < entries.size(); ++i) {
      Entry& e = entries[i];
      if (compact_pool) e.state = state_map[e.state];
      e.next_same_state = state_head[e.state];
      state_head[e.state] = static_cast<std::uint32_t>(i);
      ++state_uses[e.state];
    }
  }

  std::vector<std::uint32_t> map_;  ///< reroot's renumbering, kept to reuse its memory
  std::vector<bool> live_states_;   ///< reroot's marks of the states still used
};

}  // namespace abt::detail
