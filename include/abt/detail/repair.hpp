#pragma once
/// History repair: bringing the tree up to date after the model changed
/// (`Solver::apply_changes`; ABT's model changes, Kurniawati & Yadav, ISRR
/// 2013). One `Repair` serves one call: the changed model is already the
/// search's, the model before the changes is `previous`.
///
/// The changed model flags the distinct states the tree holds, the index from
/// states to entries gives the episodes that hold them, and each is repaired
/// from its first affected entry (see `Solver::apply_changes` for the rules).
/// Every action node the old and the new episode pass is corrected by taking
/// the old returns away and adding the new ones, so the statistics are what a
/// recomputation from the stored episodes gives. A repaired episode whose path
/// stays the same is mended in place; one whose path differs is stored anew at
/// the end and the old entries are marked dead, for the next re-rooting to drop.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "abt/change.hpp"
#include "abt/detail/format.hpp"
#include "abt/detail/search.hpp"
#include "abt/errors.hpp"
#include "abt/model.hpp"
#include "abt/random.hpp"

namespace abt::detail {

/// `FlagsOf`: `Affected(const State&)`, what the changes do to a state, asked
/// of the changed model.
template <class Model, class FlagsOf>
class Repair {
  using State = typename Model::State;
  using Action = typename Model::Action;
  using Observation = typename Model::Observation;
  using Tree = typename Search<Model>::Tree;
  using Entry = typename Tree::Entry;
  static constexpr std::uint32_t kNone = Tree::kNone;

 public:
  Repair(Search<Model>& search, const Model& previous, const FlagsOf& flags_of,
         ChangeResult& result)
      : s_(search), tree_(search.tree), previous_(previous), flags_of_(flags_of),
        result_(result) {}

  /// Flags every stored state, then brings the tree up to date as `how` says.
  void run(ChangeHandling how) {
    const std::vector<std::uint32_t> affected = flag_states();
    result_.states_affected = affected.size();
    if (how == ChangeHandling::rebuild) {
      rebuild();
    } else {
      repair(affected, how);
    }
  }

  /// After the model threw during `run`: keeps only the root's particles that
  /// were not deleted, with no tree (the initial belief is sampled again).
  void keep_surviving_particles() {
    if (s_.at_initial_belief) {
      s_.reset();
      return;
    }
    std::vector<State> kept;
    for (std::uint32_t start : tree_.histories) {
      const Entry& e = tree_.entries[start];
      if (e.belief == kNone) continue;
      if (e.state < flags_.size() && has(flags_[e.state], Affected::deleted)) continue;
      kept.push_back(tree_.pool[e.state]);
    }
    tree_.clear();
    for (const State& state : kept) tree_.add_particle(state);
  }

 private:
  /// The episodes to repair, each with its first affected entry, ascending.
  using Touched = std::vector<std::pair<std::uint32_t, std::uint32_t>>;

  /// Flags of every pool state into flags_; returns the ids of the affected.
  std::vector<std::uint32_t> flag_states() {
    flags_.assign(tree_.pool.size(), Affected::none);
    std::vector<std::uint32_t> affected;
    for (std::uint32_t id = 0; id < tree_.pool.size(); ++id) {
      const Affected f = flags_of_(tree_.pool[id]);
      if (f == Affected::none) continue;
      flags_[id] = f;
      affected.push_back(id);
    }
    return affected;
  }

  // ---- repair and replay ------------------------------------------------------

  void repair(const std::vector<std::uint32_t>& affected, ChangeHandling how) {
    const Touched touched = how == ChangeHandling::repair ? touched_episodes(affected)
                                                          : touched_by_model();
    result_.episodes_kept = tree_.histories.size() - touched.size();
    std::vector<std::uint32_t> removed;
    std::vector<std::uint32_t> added;
    std::vector<State> deleted_roots;
    for (const auto& [start, from] : touched) {
      const std::uint32_t moved_to = repair_episode(start, from, deleted_roots);
      if (moved_to == start) continue;
      removed.push_back(start);
      if (moved_to != kNone) added.push_back(moved_to);
    }
    tree_.replace_histories(removed, added);
    resample_deleted(deleted_roots);
    if (how == ChangeHandling::replay) tree_.recompute_statistics(s_.discount);
  }

  /// The episodes that hold an affected state, from the flags. Walking a
  /// state's entries jumps about the tree; when the affected states hold a
  /// good part of it, one pass in order is faster.
  Touched touched_episodes(const std::vector<std::uint32_t>& affected) {
    std::size_t uses = 0;
    for (std::uint32_t id : affected) uses += tree_.state_uses[id];
    return uses * 8 < tree_.entries.size() ? touched_by_index(affected) : touched_by_scan();
  }

  Touched touched_by_index(const std::vector<std::uint32_t>& affected) {
    Touched touched;
    for (std::uint32_t id : affected) {
      for (std::uint32_t e = tree_.state_head[id]; e != kNone;
           e = tree_.entries[e].next_same_state) {
        if (tree_.entries[e].belief == kNone) continue;
        ++result_.entries_affected;
        touched.emplace_back(tree_.episode_start(e), e);
      }
    }
    std::sort(touched.begin(), touched.end());
    touched.erase(std::unique(touched.begin(), touched.end(),
                              [](const auto& a, const auto& b) { return a.first == b.first; }),
                  touched.end());
    return touched;
  }

  Touched touched_by_scan() {
    Touched touched;
    std::uint32_t start = 0;
    bool starts_episode = true;
    tree_.entries.for_each([&](std::size_t i, const Entry& entry) {
      const auto e = static_cast<std::uint32_t>(i);
      if (starts_episode) start = e;
      starts_episode = entry.action_node == kNone;
      if (entry.belief == kNone || flags_[entry.state] == Affected::none) return;
      ++result_.entries_affected;
      if (touched.empty() || touched.back().first != start) touched.emplace_back(start, e);
    });
    return touched;
  }

  /// The reference: every episode, every entry, asking the model again.
  Touched touched_by_model() {
    Touched touched;
    for (std::uint32_t start : tree_.histories) {
      for (std::uint32_t i = start, last = tree_.episode_end(start); i <= last; ++i) {
        if (flags_of_(tree_.pool[tree_.entries[i].state]) == Affected::none) continue;
        ++result_.entries_affected;
        if (touched.empty() || touched.back().first != start) touched.emplace_back(start, i);
      }
    }
    return touched;
  }

  /// Repairs the episode that starts at `start`, whose first affected entry is
  /// `from`. Returns `start` when it was kept or mended in place, the start of
  /// its replacement, or kNone when it was dropped.
  std::uint32_t repair_episode(std::uint32_t start, std::uint32_t from,
                               std::vector<State>& deleted_roots) {
    const std::uint32_t last = tree_.episode_end(from);
    if (has(flags_[tree_.entries[start].state], Affected::deleted)) {
      return drop_episode(start, last, deleted_roots);
    }
    Rewrite w{start, last};
    scratch_.clear();
    rewrite(w, from);
    return store(w);
  }

  /// The first state was deleted: the episode goes, and the root will get a
  /// replacement particle.
  std::uint32_t drop_episode(std::uint32_t start, std::uint32_t last,
                             std::vector<State>& deleted_roots) {
    ++result_.episodes_repaired;
    ++result_.episodes_removed;
    tree_.accumulate(start, last, -1, s_.discount);
    deleted_roots.push_back(tree_.pool[tree_.entries[start].state]);
    tree_.kill(start, last);
    return kNone;
  }

  /// An episode being repaired. Its new entries go to scratch_, but only from
  /// its first difference with the stored ones: until then those stand.
  struct Rewrite {
    std::uint32_t start;    ///< the stored episode's first entry
    std::uint32_t last;     ///< and its last
    bool changed = false;   ///< some entry differs (a reward, at least)
    bool path_same = true;  ///< the states and beliefs so far are the stored ones
    bool rerouted = false;  ///< it went down another branch
  };

  /// Writes `e` as the repaired episode's entry at the stored position `j`.
  void emit(Rewrite& w, const Entry& e, std::uint32_t j) {
    const bool in_stored = j <= w.last;
    if (!w.changed) {
      if (in_stored) {
        const Entry& o = tree_.entries[j];
        if (o.state == e.state && o.belief == e.belief && o.action_node == e.action_node &&
            o.reward == e.reward) {
          return;
        }
      }
      w.changed = true;
      for (std::uint32_t k = w.start; k < j; ++k) scratch_.push_back(tree_.entries[k]);
    }
    if (!in_stored || tree_.entries[j].state != e.state || tree_.entries[j].belief != e.belief ||
        tree_.entries[j].action_node != e.action_node) {
      w.path_same = false;
    }
    scratch_.push_back(e);
  }

  /// Walks the episode from the step into `from` (entries before it hold no
  /// affected state, so that step is the first that may differ), simulating
  /// again what the changes reach, until the episode ends or leaves its branch.
  void rewrite(Rewrite& w, std::uint32_t from) {
    const std::uint32_t first = from > w.start ? from - 1 : w.start;
    std::uint32_t cur = tree_.entries[first].state;
    std::uint32_t belief = tree_.entries[first].belief;
    bool same = true;  // the current state is the stored one
    for (std::uint32_t j = first;; ++j) {
      const Entry& old = tree_.entries[j];
      const Affected f = same ? flags_[cur] : Affected::none;
      const bool last_entry = old.action_node == kNone;
      if (same && f == Affected::none &&
          (last_entry || flags_[tree_.entries[j + 1].state] == Affected::none)) {
        // Nothing here changed: the stored step stands.
        if (w.changed) scratch_.push_back(old);
        if (last_entry) return;
        cur = tree_.entries[j + 1].state;
        belief = tree_.entries[j + 1].belief;
        continue;
      }
      const std::size_t depth = j - w.start;
      if ((!same || has(f, Affected::transition)) && s_.model.is_terminal(tree_.pool[cur])) {
        emit(w, Entry{cur, belief, kNone, kNone, 0.0}, j);
        return;
      }
      if (last_entry) {
        const double leaf = same && !leaf_affected(f)
                                ? old.reward
                                : s_.leaf_value(State(tree_.pool[cur]), depth);
        emit(w, Entry{cur, belief, kNone, kNone, leaf}, j);
        return;
      }
      const Entry next_old = tree_.entries[j + 1];
      const Affected next_flags = same ? flags_[next_old.state] : Affected::none;
      const StepAgain step = step_again(cur, old, next_old, f, next_flags, same);
      emit(w, Entry{cur, belief, old.action_node, kNone, step.reward}, j);
      if (step.child != next_old.belief) {
        // Another branch: the episode ends at its belief, valued as a new leaf.
        w.rerouted = true;
        emit(w,
             Entry{step.next, step.child, kNone, kNone,
                   s_.leaf_value(State(tree_.pool[step.next]), depth + 1)},
             j + 1);
        w.path_same = false;
        return;
      }
      same = same && step.next == next_old.state;
      cur = step.next;
      belief = step.child;
    }
  }

  /// One step of an episode under the changed model.
  struct StepAgain {
    std::uint32_t next;   ///< the next state (pool id)
    std::uint32_t child;  ///< the belief it reaches
    double reward;
  };

  /// The step from pool state `cur` by the action of `old`, whose stored next
  /// entry is `next_old`. `f` and `next_flags` are the flags of the two states
  /// while the episode is still on its stored states (`same`), none after.
  /// A step keeps its stored next state unless its transition changed, the
  /// next state was deleted or the episode already left its states; it is
  /// then re-priced and re-observed only where the flags say so.
  StepAgain step_again(std::uint32_t cur, const Entry& old, const Entry& next_old, Affected f,
                       Affected next_flags, bool same) {
    const std::uint32_t an = old.action_node;
    const State state = tree_.pool[cur];
    const Action& action = tree_.actions[an];
    StepAgain out{next_old.state, next_old.belief, old.reward};
    std::optional<State> drawn;
    if (!same || has(f, Affected::transition) || has(next_flags, Affected::deleted)) {
      drawn = draw_next(state, action, next_old.state, has(next_flags, Affected::deleted), same);
    }
    if (!drawn) {
      if (has(f, Affected::reward)) {
        out.reward = static_cast<double>(s_.model.reward(state, action, tree_.pool[out.next]));
      }
      if (has(next_flags, Affected::observation)) {
        out.child = tree_.child_for(
            an, s_.key_of(s_.model.observe(tree_.pool[out.next], action, s_.rng)));
      }
    } else {
      const Observation o = s_.model.observe(*drawn, action, s_.rng);
      out.reward = static_cast<double>(s_.model.reward(state, action, *drawn));
      out.child = tree_.child_for(an, s_.key_of(o));
      out.next = tree_.pool.intern(*drawn);
    }
    s_.check_reward(out.reward);
    return out;
  }

  /// A new next state for a step whose transition changed, or nothing when the
  /// stored one (pool id `stored`) stands. With transition_probability, while
  /// the episode is on its stored states, the stored one stays with
  /// probability min(1, P_new / P_old) and the new one comes from what the new
  /// distribution has more of (a maximal coupling); otherwise it is drawn.
  std::optional<State> draw_next(const State& state, const Action& action, std::uint32_t stored,
                                 bool stored_deleted, bool same) {
    if constexpr (HasTransitionProbability<Model>) {
      if (same) {
        const State& next = tree_.pool[stored];
        const double p_new = stored_deleted ? 0.0 : probability(s_.model, state, action, next);
        const double p_old = probability(previous_, state, action, next);
        if (p_old > 0.0 && (p_new >= p_old || bernoulli(s_.rng, p_new / p_old))) {
          return std::nullopt;
        }
        return draw_residual(state, action);
      }
    }
    State next = s_.model.next_state(state, action, s_.rng);
    ++s_.model_steps;
    return next;
  }

  /// A next state from the part of the new transition distribution that the
  /// old one lacks, (P_new - P_old)+, by rejection from P_new. When 1000 draws
  /// find none (the two differ by a sliver), the last draw is taken as it is.
  State draw_residual(const State& state, const Action& action) {
    State x = s_.model.next_state(state, action, s_.rng);
    ++s_.model_steps;
    for (int attempt = 0; attempt < 1000; ++attempt) {
      const double p_new = probability(s_.model, state, action, x);
      const double p_old = probability(previous_, state, action, x);
      if (p_old < p_new && bernoulli(s_.rng, 1.0 - p_old / p_new)) return x;
      x = s_.model.next_state(state, action, s_.rng);
      ++s_.model_steps;
    }
    return x;
  }

  /// P(next | s, a) under `model`, checked.
  static double probability(const Model& model, const State& s, const Action& a,
                            const State& next) {
    const double p = static_cast<double>(model.transition_probability(s, a, next));
    if (!(p >= 0.0 && p <= 1.0 + 1e-9)) {
      raise<ModelError>(
          "abt::Solver::apply_changes: the model's transition_probability() returned " +
          format_number(p));
    }
    return p;
  }

  /// Whether a leaf at a state with these flags must be valued again: its
  /// heuristic changed, or it was valued by a rollout, which any change may
  /// alter.
  bool leaf_affected(Affected flags) const {
    if (flags == Affected::none) return false;
    if constexpr (HasHeuristic<Model>) {
      if (s_.settings.heuristic_leaves) return has(flags, Affected::heuristic);
    }
    return true;
  }

  /// Puts the rewritten episode in place of the stored one: nothing to do when
  /// nothing changed, its values mended in place when its path is the same,
  /// else a new copy at the end. Returns where the episode starts now.
  std::uint32_t store(const Rewrite& w) {
    if (!w.changed) {
      ++result_.episodes_kept;
      return w.start;
    }
    ++result_.episodes_repaired;
    result_.episodes_rerouted += w.rerouted;
    tree_.accumulate(w.start, w.last, -1, s_.discount);
    if (w.path_same && scratch_.size() == w.last - w.start + 1) {
      for (std::size_t k = 0; k < scratch_.size(); ++k) {
        tree_.entries[w.start + k].reward = scratch_[k].reward;
      }
      tree_.accumulate(w.start, w.last, +1, s_.discount);
      return w.start;
    }
    tree_.kill(w.start, w.last);
    const std::uint32_t copy = Tree::index(tree_.entries.size());
    for (const Entry& n : scratch_) {
      const std::uint32_t e = tree_.push_entry_id(n.state, n.belief);
      tree_.entries[e].action_node = n.action_node;
      tree_.entries[e].reward = n.reward;
    }
    tree_.accumulate(copy, Tree::index(tree_.entries.size() - 1), +1, s_.discount);
    return copy;
  }

  /// Gives the root a particle for each of its deleted ones: a fresh draw from
  /// the initial belief before the first update, else the model's `relocate`
  /// of the deleted state, or without it a copy of a surviving particle.
  void resample_deleted(const std::vector<State>& deleted) {
    const std::size_t survivors = tree_.histories.size();
    for (const State& gone : deleted) {
      if (s_.at_initial_belief) {
        tree_.add_particle(s_.model.sample_initial_state(s_.rng));
      } else if constexpr (HasRelocation<Model>) {
        State moved = s_.model.relocate(gone, s_.rng);
        if (has(flags_of_(moved), Affected::deleted)) {
          raise<ModelError>(
              "abt::Solver::apply_changes: the model's relocate() returned a state that the "
              "change deletes");
        }
        tree_.add_particle(moved);
      } else {
        if (survivors == 0) continue;
        tree_.add_particle(tree_.root_state(uniform_index(s_.rng, survivors)));
      }
      ++result_.particles_resampled;
    }
  }

  // ---- rebuild ----------------------------------------------------------------

  /// The tree goes, and every episode runs again from the state it started
  /// from. The root's particles that had no episode stay; deleted ones are
  /// replaced as `repair` replaces them. Before the first update the root is
  /// the initial belief: it is sampled again, and as many episodes run from it.
  void rebuild() {
    std::vector<State> starts;
    std::vector<State> particles;
    std::vector<State> deleted;
    std::size_t episodes = 0;
    for (std::uint32_t start : tree_.histories) {
      const Entry& e = tree_.entries[start];
      const State& state = tree_.pool[e.state];
      episodes += e.action_node != kNone;
      if (has(flags_[e.state], Affected::deleted)) {
        deleted.push_back(state);
      } else {
        (e.action_node != kNone ? starts : particles).push_back(state);
      }
    }
    result_.episodes_removed = tree_.histories.size();
    if (s_.at_initial_belief) {
      s_.reset();
      for (std::size_t i = 0; i < episodes; ++i) s_.run_episode();
      result_.episodes_rerun = episodes;
      return;
    }
    tree_.clear();
    for (const State& state : particles) tree_.add_particle(state);
    resample_deleted(deleted);
    for (const State& state : starts) s_.run_episode(&state);
    result_.episodes_rerun = starts.size();
  }

  Search<Model>& s_;
  Tree& tree_;
  const Model& previous_;
  const FlagsOf& flags_of_;
  ChangeResult& result_;
  std::vector<Affected> flags_;  ///< the flags of each pool state
  std::vector<Entry> scratch_;   ///< the episode being repaired
};

}  // namespace abt::detail
