#pragma once
// Small models with hand-computable values, for the solver's unit tests.

#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "abt/model.hpp"

namespace abt::testing {

/// A deterministic corridor: the state counts steps taken; action 0 pays
/// `reward0`, action 1 pays `reward1`; every step observes 0; terminal at
/// `length` (0 for never). The heuristic is `leaf` for every state.
struct Corridor {
  using State = int;
  using Action = int;
  using Observation = int;

  double reward0 = 1.0;
  double reward1 = 0.0;
  int length = 0;
  double leaf = 0.0;
  double gamma = 0.9;

  double discount() const { return gamma; }
  State sample_initial_state(Rng&) const { return 0; }
  bool is_terminal(const State& s) const { return length > 0 && s >= length; }
  std::span<const Action> actions(const State&) const {
    static constexpr std::array<Action, 2> kActions{0, 1};
    return kActions;
  }
  Step<State, Observation> step(const State& s, const Action& a, Rng&) const {
    return {s + 1, 0, a == 0 ? reward0 : reward1, length > 0 && s + 1 >= length};
  }
  double heuristic_value(const State&) const { return leaf; }
};

/// One action only, so that every episode walks the same path one step deeper.
struct SingleActionCorridor : Corridor {
  std::span<const Action> actions(const State&) const {
    static constexpr std::array<Action, 1> kActions{0};
    return kActions;
  }
};

/// A hidden coin: state 0 or 1, uniform at the start and never changing.
/// Action 0 peeks (reward -1, observes the coin correctly with `accuracy`);
/// actions 1 and 2 guess 0 or 1 (+10 right, -20 wrong) and end the episode.
struct Coin {
  using State = int;
  using Action = int;
  using Observation = int;  // 0 or 1 after a peek, 2 after a guess

  double accuracy = 0.9;

  double discount() const { return 0.95; }
  State sample_initial_state(Rng& rng) const { return static_cast<int>(uniform_index(rng, 2)); }
  bool is_terminal(const State& s) const { return s >= 2; }
  std::span<const Action> actions(const State&) const {
    static constexpr std::array<Action, 3> kActions{0, 1, 2};
    return kActions;
  }
  Step<State, Observation> step(const State& s, const Action& a, Rng& rng) const {
    if (a == 0) return {s, bernoulli(rng, accuracy) ? s : 1 - s, -1.0, false};
    return {2, 2, (a - 1 == s) ? 10.0 : -20.0, true};
  }
  RewardRange reward_range() const { return {-20.0, 10.0}; }
};

/// A Coin whose peek never shows 1 (so observing 1 is impossible).
struct BiasedCoin : Coin {
  Step<State, Observation> step(const State& s, const Action& a, Rng& rng) const {
    if (a == 0) return {s, 0, -1.0, false};
    return Coin::step(s, a, rng);
  }
};

/// A Coin that can also generate particles for any history, so that no
/// observation can deplete it.
struct GeneratingCoin : BiasedCoin {
  std::vector<State> generate_particles(std::span<const State>, const Action&,
                                        const Observation& o, std::size_t count, Rng&) const {
    return std::vector<State>(count, o == 1 ? 1 : 0);
  }
};

/// A dial at 0..9, drawn uniformly. Action 0 reads it: the observation is
/// the state, and p(o | s) a Gaussian in o - s of width `spread`. Action 1
/// ends the episode (state -1). generate_particles puts the dial at the
/// observation, even outside 0..9, so the replenishment's stages can be told
/// apart.
struct Dial {
  using State = int;
  using Action = int;
  using Observation = int;

  double spread = 1.0;

  double discount() const { return 0.95; }
  State sample_initial_state(Rng& rng) const { return static_cast<int>(uniform_index(rng, 10)); }
  bool is_terminal(const State& s) const { return s < 0; }
  std::span<const Action> actions(const State&) const {
    static constexpr std::array<Action, 2> kActions{0, 1};
    return kActions;
  }
  Step<State, Observation> step(const State& s, const Action& a, Rng&) const {
    if (a == 0) return {s, s, -1.0, false};
    return {-1, -1, 0.0, true};
  }
  RewardRange reward_range() const { return {-1.0, 0.0}; }
  double observation_likelihood(const State& s, const Action&, const Observation& o) const {
    const double u = static_cast<double>(o - s) / spread;
    return std::exp(-0.5 * u * u);
  }
  std::vector<State> generate_particles(std::span<const State>, const Action&,
                                        const Observation& o, std::size_t count, Rng&) const {
    return std::vector<State>(count, o);
  }
};

/// A ticket 0..999, drawn uniformly. Actions 0 to 3 cash it and end the
/// episode, paying the ticket plus a uniform draw in [0, 1): each is worth
/// the same, and its return tells which particle the episode started from
/// and which random number it drew. Action 4 waits (reward 0, observation 0).
struct Lottery {
  using State = int;
  using Action = int;
  using Observation = int;

  double discount() const { return 0.95; }
  State sample_initial_state(Rng& rng) const { return static_cast<int>(uniform_index(rng, 1000)); }
  bool is_terminal(const State& s) const { return s < 0; }
  std::span<const Action> actions(const State&) const {
    static constexpr std::array<Action, 5> kActions{0, 1, 2, 3, 4};
    return kActions;
  }
  Step<State, Observation> step(const State& s, const Action& a, Rng& rng) const {
    if (a == 4) return {s, 0, 0.0, false};
    return {-1, 0, static_cast<double>(s) + uniform01(rng), true};
  }
};

/// Lottery tickets with a default: ticket 0 pays its draw s + u; ticket 1
/// pays the same on average with a spread of its own (300 wide); ticket 2,
/// when offered, pays exactly 0.5 more than ticket 0 on the same draw. The
/// draws s (0..999) dwarf that 0.5 unless the tickets are compared on the
/// same draws.
struct Tickets {
  using State = int;
  using Action = int;
  using Observation = int;

  bool offer_better = true;
  int default_ticket = 0;

  double discount() const { return 0.95; }
  State sample_initial_state(Rng& rng) const { return static_cast<int>(uniform_index(rng, 1000)); }
  bool is_terminal(const State& s) const { return s < 0; }
  std::span<const Action> actions(const State&) const {
    static constexpr std::array<Action, 3> kActions{0, 1, 2};
    return std::span<const Action>(kActions).first(offer_better ? 3 : 2);
  }
  std::optional<Action> default_action(const State&) const { return default_ticket; }
  Step<State, Observation> step(const State& s, const Action& a, Rng& rng) const {
    double pay = static_cast<double>(s) + uniform01(rng);
    if (a == 1) pay += 300.0 * (uniform01(rng) - 0.5);
    if (a == 2) pay += 0.5;
    return {-1, 0, pay, true};
  }
};

/// A corridor whose every step observes a fair coin flip, unrelated to the
/// state: each update keeps only the branch of the flip that was seen.
struct FlipCorridor : Corridor {
  Step<State, Observation> step(const State& s, const Action& a, Rng& rng) const {
    return {s + 1, static_cast<int>(uniform_index(rng, 2)), a == 0 ? reward0 : reward1, false};
  }
};

/// A Coin whose peek shows 1 only once in twenty, so that few episodes
/// reach that belief and rejection sampling rarely finds more.
struct RareCoin : Coin {
  Step<State, Observation> step(const State& s, const Action& a, Rng& rng) const {
    if (a == 0) return {s, bernoulli(rng, 0.05) ? 1 : 0, -1.0, false};
    return Coin::step(s, a, rng);
  }
};

/// A model whose rewards are NaN: the solver must refuse them.
struct NanReward : Corridor {
  Step<State, Observation> step(const State& s, const Action&, Rng&) const {
    return {s + 1, 0, std::numeric_limits<double>::quiet_NaN(), false};
  }
};

}  // namespace abt::testing
