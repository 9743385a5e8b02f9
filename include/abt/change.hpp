#pragma once
/// Model changes: what a model offers so that the solver can repair its tree
/// when the model changes during planning (ABT's history repair; Kurniawati &
/// Yadav, ISRR 2013), instead of planning again from scratch.
///
/// A changeable model (concept `abt::ChangeableModel`) has, besides the core
/// concept:
/// - a member type `Change`: one change of the model (a wall that appears, a
///   reward that is revised...), a plain value;
/// - `void apply_change(const Change&)`: changes the model; a change that does
///   not fit the model (a cell outside the map, a NaN) throws
///   `abt::InvalidArgument` and leaves the model as it was;
/// - `abt::Affected affected(const Change&, const State&) const`: what the
///   change does to one state. The solver calls it on the changed model, for
///   every distinct state its histories hold, and repairs the history entries
///   that use the states it flags (see `Affected` for what each flag means);
/// - the split dynamics: `State next_state(const State&, const Action&, Rng&)
///   const`, `Observation observe(const State& next, const Action&, Rng&)
///   const` and `double reward(const State&, const Action&, const State& next)
///   const`. They must agree with `step` draw for draw: from the same engine
///   state, `step(s, a, rng)` gives next_state's state, then observe's
///   observation and reward's reward, and leaves the engine where next_state
///   followed by observe leaves it (the conformance battery checks it). A state
///   that ends episodes is recognised by `is_terminal` alone.
///
/// Optional: `double transition_probability(const State& s, const Action& a,
/// const State& next) const`, P(next | s, a), for models with discrete
/// transitions. With it, a step whose transition changed keeps its stored next
/// state with probability min(1, P_new / P_old), and only otherwise draws a new
/// one, from the part of the new distribution that the old one lacks (a
/// maximal coupling: the result is distributed exactly as the new model says,
/// and as few episodes as possible change). Without it the step is drawn
/// again, and every later step of the episode with it.
///
/// Optional: `State relocate(const State&, Rng&) const` says where a state that
/// a change deleted goes (the opponent pushed out of a new wall, say). The
/// solver uses it for the current belief's particles whose state was deleted,
/// and a simulator for the true state; without it such particles are replaced
/// by copies of the surviving ones.
///
/// The solver keeps the action nodes it has: a change that alters `actions()`
/// (RockSample's `move_rock` moves SAMPLE to the rock's new cell) reaches only
/// the belief nodes created after it, while the existing ones keep their list
/// (and the model prices an action that is no longer legal).
///
/// The solver's side closes the header: how `Solver::apply_changes` brings its
/// tree up to date (`ChangeHandling`) and what one call did (`ChangeResult`),
/// here so that the repair (abt/detail/repair.hpp) and the solver share them.

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "abt/model.hpp"
#include "abt/random.hpp"

namespace abt {

/// What a change does to one state; the flags combine with `|`.
enum class Affected : std::uint8_t {
  none = 0,
  /// The reward r(s, a, s') of a step leaving this state may differ.
  reward = 1U << 0U,
  /// The next-state distribution of a step leaving this state may differ
  /// (including whether the state is now terminal).
  transition = 1U << 1U,
  /// The observation distribution of a step arriving in this state may differ.
  observation = 1U << 2U,
  /// The heuristic value of this state may differ; with rollout leaves, so may
  /// a rollout from it.
  heuristic = 1U << 3U,
  /// The state can no longer occur: every entry holding it goes.
  deleted = 1U << 4U,
};

constexpr Affected operator|(Affected a, Affected b) {
  return static_cast<Affected>(static_cast<std::uint8_t>(a) | static_cast<std::uint8_t>(b));
}
constexpr Affected& operator|=(Affected& a, Affected b) { return a = a | b; }
/// Whether `flags` holds any of the flags in `of`.
constexpr bool has(Affected flags, Affected of) {
  return (static_cast<std::uint8_t>(flags) & static_cast<std::uint8_t>(of)) != 0;
}

template <class M>
concept HasSplitDynamics = HasModelTypes<M> &&
    requires(const M& m, const typename M::State& s, const typename M::Action& a, Rng& rng) {
  { m.next_state(s, a, rng) } -> std::same_as<typename M::State>;
  { m.observe(s, a, rng) } -> std::same_as<typename M::Observation>;
  { m.reward(s, a, s) } -> std::convertible_to<double>;
};

template <class M>
concept HasChangeType = requires {
  typename M::Change;
};

template <class M>
concept HasApplyChange = HasChangeType<M> && requires(M& m, const typename M::Change& c) {
  m.apply_change(c);
};

template <class M>
concept HasAffected = HasModelTypes<M> && HasChangeType<M> &&
    requires(const M& m, const typename M::Change& c, const typename M::State& s) {
  { m.affected(c, s) } -> std::convertible_to<Affected>;
};

/// Everything `Solver::apply_changes` needs. See the header comment.
template <class M>
concept ChangeableModel = GenerativeModel<M> && std::copyable<M> && HasApplyChange<M> &&
    HasAffected<M> && HasSplitDynamics<M>;

template <class M>
concept HasTransitionProbability = HasModelTypes<M> &&
    requires(const M& m, const typename M::State& s, const typename M::Action& a) {
  { m.transition_probability(s, a, s) } -> std::convertible_to<double>;
};

template <class M>
concept HasRelocation = HasModelTypes<M> &&
    requires(const M& m, const typename M::State& s, Rng& rng) {
  { m.relocate(s, rng) } -> std::same_as<typename M::State>;
};

/// Checks a changeable model one requirement at a time, naming what is missing.
template <class M>
consteval bool check_changeable_model() {
  static_assert(HasChangeType<M>,
                "abt: changes need a model with a member "
                "type `Change` (this model does not "
                "support changes)");
  static_assert(HasApplyChange<M>, "abt: changes need `void apply_change(const Change&)`");
  static_assert(HasAffected<M>,
                "abt: changes need `abt::Affected "
                "affected(const Change&, const State&) const`");
  static_assert(HasSplitDynamics<M>,
                "abt: changes need the split dynamics "
                "`State next_state(const State&, const "
                "Action&, abt::Rng&) const`, `Observation "
                "observe(const State& next, const "
                "Action&, abt::Rng&) const` and `double "
                "reward(const State&, const Action&, "
                "const State& next) const`");
  static_assert(std::copyable<M>, "abt: changes need a copyable model");
  return ChangeableModel<M>;
}

// ---- the solver's side ------------------------------------------------------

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

/// The enumerator's name ("invalid" for other values), as for the solver's
/// status enums.
[[nodiscard]] constexpr std::string_view to_string(ChangeHandling how) {
  switch (how) {
    case ChangeHandling::repair: return "repair";
    case ChangeHandling::replay: return "replay";
    case ChangeHandling::rebuild: return "rebuild";
  }
  return "invalid";
}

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

}  // namespace abt
