#pragma once
/// The model concept: what a class must offer to be planned with.
///
/// A model is a plain `const` value with three member types and five member
/// functions; everything else is an optional capability that the solver detects
/// at compile time and uses when present. Nothing here is virtual: a model is a
/// template argument, so the solver's inner loop calls it directly.
///
/// Required (concept `abt::GenerativeModel`):
/// - `State`, `Action`, `Observation`: regular types (copyable, `==`) with a
///   `std::hash` specialisation;
/// - `double discount() const` in (0, 1];
/// - `State sample_initial_state(abt::Rng&) const`: one draw from the initial belief;
/// - `bool is_terminal(const State&) const`;
/// - `actions(const State&) const`: a sized random-access range of `Action`,
///   non-empty for non-terminal states. It must depend only on what the agent
///   can tell apart (the history), since one belief node uses the list computed
///   from the first state that reaches it;
/// - `abt::Step<State, Observation> step(const State&, const Action&, abt::Rng&) const`.
///
/// Optional (each its own concept; see docs/MODELS.md for what each costs):
/// - `double heuristic_value(const State&) const`: an estimate of the value of a
///   state, used to value new leaves instead of a rollout;
/// - `Action rollout_action(const State&, abt::Rng&) const`: the rollout policy
///   (uniform over `actions(s)` when absent);
/// - `K observation_key(const Observation&) const`: buckets observations; two
///   observations with equal keys share a belief node (for continuous parts);
/// - `abt::RewardRange reward_range() const`: bounds on every step reward;
/// - `std::vector<State> generate_particles(std::span<const State> previous,
///   const Action&, const Observation&, std::size_t count, abt::Rng&) const`:
///   states consistent with a history, used when rejection sampling cannot
///   replenish a belief;
/// - `double observation_likelihood(const State& next, const Action&,
///   const Observation&) const`: p(o | a, s'), used to weight particles when
///   rejection sampling fails (continuous observations).
/// - `std::optional<Action> default_action(const State&) const`: the action
///   to take unless the search shows another to be better (with
///   `SolverOptions::paired_root`; see `default_margin`). Like `actions()`,
///   it must depend only on the history; nothing: no default there.

#include <concepts>
#include <cstddef>
#include <functional>
#include <optional>
#include <ranges>
#include <span>
#include <type_traits>
#include <vector>

#include "abt/random.hpp"

namespace abt {

/// What one call of `step` returns.
template <class State, class Observation>
struct Step {
  State next_state;
  Observation observation;
  double reward = 0.0;
  bool terminal = false;
};

/// Bounds on the reward of a single step.
struct RewardRange {
  double min = 0.0;
  double max = 0.0;
};

/// A type usable as a key: regular and hashable with `std::hash`.
template <class T>
concept Hashable = std::regular<T> && requires(const T& t) {
  { std::hash<T>{}(t) } -> std::convertible_to<std::size_t>;
};

template <class M>
concept HasModelTypes = requires {
  typename M::State;
  typename M::Action;
  typename M::Observation;
} && Hashable<typename M::State> && Hashable<typename M::Action> &&
                        Hashable<typename M::Observation>;

template <class M>
concept HasDiscount = requires(const M& m) {
  { m.discount() } -> std::convertible_to<double>;
};

template <class M>
concept HasInitialState = HasModelTypes<M> && requires(const M& m, Rng& rng) {
  { m.sample_initial_state(rng) } -> std::same_as<typename M::State>;
};

template <class M>
concept HasTerminal = HasModelTypes<M> && requires(const M& m, const typename M::State& s) {
  { m.is_terminal(s) } -> std::convertible_to<bool>;
};

template <class M>
concept HasActions = HasModelTypes<M> && requires(const M& m, const typename M::State& s) {
  { m.actions(s) } -> std::ranges::random_access_range;
  requires std::ranges::sized_range<decltype(m.actions(s))>;
  requires std::convertible_to<std::ranges::range_value_t<decltype(m.actions(s))>,
                               typename M::Action>;
};

template <class M>
concept HasStep = HasModelTypes<M> && requires(const M& m, const typename M::State& s,
                                               const typename M::Action& a, Rng& rng) {
  { m.step(s, a, rng) } -> std::same_as<Step<typename M::State, typename M::Observation>>;
};

/// Everything the solver needs. See the header comment for the signatures.
template <class M>
concept GenerativeModel = HasModelTypes<M> && HasDiscount<M> && HasInitialState<M> &&
                          HasTerminal<M> && HasActions<M> && HasStep<M>;

// ---- optional capabilities ------------------------------------------------

template <class M>
concept HasHeuristic = HasModelTypes<M> && requires(const M& m, const typename M::State& s) {
  { m.heuristic_value(s) } -> std::convertible_to<double>;
};

template <class M>
concept HasRolloutPolicy = HasModelTypes<M> && requires(const M& m, const typename M::State& s,
                                                        Rng& rng) {
  { m.rollout_action(s, rng) } -> std::convertible_to<typename M::Action>;
};

template <class M>
concept HasObservationKey = HasModelTypes<M> && requires(const M& m,
                                                         const typename M::Observation& o) {
  { m.observation_key(o) } -> Hashable;
};

template <class M>
concept HasRewardRange = requires(const M& m) {
  { m.reward_range() } -> std::convertible_to<RewardRange>;
};

template <class M>
concept HasParticleGeneration =
    HasModelTypes<M> && requires(const M& m, std::span<const typename M::State> previous,
                                 const typename M::Action& a, const typename M::Observation& o,
                                 std::size_t count, Rng& rng) {
      {
        m.generate_particles(previous, a, o, count, rng)
        } -> std::same_as<std::vector<typename M::State>>;
    };

template <class M>
concept HasObservationLikelihood =
    HasModelTypes<M> && requires(const M& m, const typename M::State& s,
                                 const typename M::Action& a, const typename M::Observation& o) {
      { m.observation_likelihood(s, a, o) } -> std::convertible_to<double>;
    };

template <class M>
concept HasDefaultAction = HasModelTypes<M> && requires(const M& m, const typename M::State& s) {
  { m.default_action(s) } -> std::same_as<std::optional<typename M::Action>>;
};

/// The type observations are grouped by: the model's key when it offers one,
/// else the observation itself.
template <class M>
struct ObservationKeyType {
  using type = typename M::Observation;
};
template <HasObservationKey M>
struct ObservationKeyType<M> {
  using type = std::remove_cvref_t<decltype(std::declval<const M&>().observation_key(
      std::declval<const typename M::Observation&>()))>;
};
template <class M>
using ObservationKey = typename ObservationKeyType<M>::type;

/// Checks a model type one requirement at a time, so that a missing member is
/// reported by name rather than as a page of template errors. The solver calls
/// it; call it yourself under a model with `static_assert(abt::check_model<M>())`.
template <class M>
consteval bool check_model() {
  static_assert(HasModelTypes<M>,
                "abt: a model needs member types State, Action and Observation, each "
                "regular (copyable, ==) and hashable with std::hash");
  static_assert(HasDiscount<M>, "abt: a model needs `double discount() const`");
  static_assert(HasInitialState<M>,
                "abt: a model needs `State sample_initial_state(abt::Rng&) const`");
  static_assert(HasTerminal<M>, "abt: a model needs `bool is_terminal(const State&) const`");
  static_assert(HasActions<M>,
                "abt: a model needs `actions(const State&) const` returning a sized "
                "random-access range of Action");
  static_assert(HasStep<M>,
                "abt: a model needs `abt::Step<State, Observation> step(const State&, "
                "const Action&, abt::Rng&) const`");
  return GenerativeModel<M>;
}

/// Combines a hash value into a seed (for writing `std::hash` of model types).
constexpr void hash_combine(std::size_t& seed, std::size_t value) {
  seed ^= value + 0x9e3779b97f4a7c15ULL + (seed << 6) + (seed >> 2);
}

}  // namespace abt
