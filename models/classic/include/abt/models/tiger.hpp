#pragma once
/// Tiger (Kaelbling, Littman & Cassandra 1998), the infinite-horizon version of
/// `tiger.95.POMDP`: a tiger is behind the left or the right door; listening
/// costs 1 and reports the tiger's side correctly with probability 0.85;
/// opening the other door pays +10, opening the tiger's door -100. After any
/// open the tiger is placed behind a door uniformly at random and the
/// observation is uniform noise, exactly as the `.pomdp` file says, so the
/// problem never ends. Discount 0.95.
///
/// Heuristic: the value with the hidden state revealed for good (the fully
/// observed MDP): open the safe door at every step, 10 / (1 - 0.95) = 200. It
/// is an upper bound on the value of every belief and uses nothing of the
/// POMDP's solution; the solver's mean backup corrects it as the tree deepens.
/// (A tighter symmetric bound, 10 + 0.95 V*(b0), needs the optimal value
/// itself, which would make a benchmark against V*(b0) circular.)
///
/// `optimal_initial_value()` gives V*(b0), the figure benchmarks compare
/// against. It is computed exactly in the constructor: from b0 the reachable
/// beliefs are the points of a lattice in log-odds (each listen moves one
/// step), so value iteration over that chain gives V*(b0) to machine precision.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string_view>
#include <type_traits>

#include "abt/model.hpp"
#include "abt/random.hpp"

namespace abt::models {

enum class TigerSide : std::uint8_t { kLeft, kRight };

struct TigerState {
  TigerSide tiger = TigerSide::kLeft;
  friend constexpr bool operator==(const TigerState&, const TigerState&) = default;
};

enum class TigerAction : std::uint8_t { kListen, kOpenLeft, kOpenRight };

/// The side the agent heard the tiger on. After an open it carries no
/// information (uniform), as in the `.pomdp` file.
struct TigerObservation {
  TigerSide heard = TigerSide::kLeft;
  friend constexpr bool operator==(const TigerObservation&, const TigerObservation&) = default;
};

/// The names used in `tiger.95.POMDP`.
constexpr std::string_view to_string(TigerSide side) {
  return side == TigerSide::kLeft ? "tiger-left" : "tiger-right";
}

constexpr std::string_view to_string(TigerAction action) {
  switch (action) {
    case TigerAction::kListen:
      return "listen";
    case TigerAction::kOpenLeft:
      return "open-left";
    case TigerAction::kOpenRight:
      return "open-right";
  }
  return "invalid";
}

class Tiger {
 public:
  using State = TigerState;
  using Action = TigerAction;
  using Observation = TigerObservation;

  static constexpr double kListenReward = -1.0;
  static constexpr double kTreasureReward = 10.0;
  static constexpr double kTigerReward = -100.0;
  static constexpr double kListenAccuracy = 0.85;
  static constexpr double kDiscount = 0.95;

  /// In the order of the `.pomdp` file (listen, open-left, open-right).
  static constexpr std::array<TigerAction, 3> kActions = {
      TigerAction::kListen, TigerAction::kOpenLeft, TigerAction::kOpenRight};

  Tiger() : optimal_initial_value_(solve_initial_value()) {}

  double discount() const { return kDiscount; }

  State sample_initial_state(Rng& rng) const { return State{random_side(rng)}; }

  /// The tiger is reset after every open: no state ends the problem.
  bool is_terminal(const State&) const { return false; }

  std::span<const Action> actions(const State&) const { return kActions; }

  Step<State, Observation> step(const State& state, const Action& action, Rng& rng) const {
    if (action == TigerAction::kListen) {
      const bool correct = bernoulli(rng, kListenAccuracy);
      return {state, Observation{correct ? state.tiger : other(state.tiger)}, kListenReward,
              false};
    }
    const TigerSide opened =
        action == TigerAction::kOpenLeft ? TigerSide::kLeft : TigerSide::kRight;
    const double reward = opened == state.tiger ? kTigerReward : kTreasureReward;
    // Next state first, then the observation: the order is part of what makes
    // a seed reproduce a run.
    const State next{random_side(rng)};
    const Observation observation{random_side(rng)};
    return {next, observation, reward, false};
  }

  /// 10 / (1 - 0.95) for either state; see the header comment.
  double heuristic_value(const State&) const { return kTreasureReward / (1.0 - kDiscount); }

  RewardRange reward_range() const { return {kTigerReward, kTreasureReward}; }

  /// V*(b0): the optimal discounted return from the uniform initial belief.
  double optimal_initial_value() const { return optimal_initial_value_; }

 private:
  static constexpr TigerSide other(TigerSide side) {
    return side == TigerSide::kLeft ? TigerSide::kRight : TigerSide::kLeft;
  }

  static TigerSide random_side(Rng& rng) {
    return uniform_index(rng, 2) == 0 ? TigerSide::kLeft : TigerSide::kRight;
  }

  /// Value iteration over the beliefs reachable from b0. Belief k (|k| <= kHalf)
  /// has P(tiger left) = q^k / (1 + q^k) with q = 0.85 / 0.15: k counts "heard
  /// left" minus "heard right" since the last open. Opening returns to k = 0.
  /// At |k| = kHalf the belief is certain to 1e-30, so clamping the chain
  /// there changes nothing the optimal policy (which opens at |k| = 2) sees.
  static double solve_initial_value() {
    constexpr int kHalf = 40;
    constexpr int kCount = 2 * kHalf + 1;
    const double odds_step = kListenAccuracy / (1.0 - kListenAccuracy);
    std::array<double, kCount> left{};  // P(tiger left) at each k
    for (int k = -kHalf; k <= kHalf; ++k) {
      left[static_cast<std::size_t>(k + kHalf)] = 1.0 / (1.0 + std::pow(odds_step, -k));
    }
    std::array<double, kCount> value{};
    std::array<double, kCount> next{};
    // The Bellman operator contracts by 0.95 per sweep; from 0, 1000 sweeps
    // leave an error below 200 * 0.95^1000 = 1e-20, far under one ulp.
    for (int sweep = 0; sweep < 1000; ++sweep) {
      const double reset = kDiscount * value[kHalf];
      for (int i = 0; i < kCount; ++i) {
        const double p = left[static_cast<std::size_t>(i)];
        const double open_left = p * kTigerReward + (1.0 - p) * kTreasureReward + reset;
        const double open_right = p * kTreasureReward + (1.0 - p) * kTigerReward + reset;
        const double hear_left = kListenAccuracy * p + (1.0 - kListenAccuracy) * (1.0 - p);
        const int up = std::min(i + 1, kCount - 1);
        const int down = std::max(i - 1, 0);
        const double listen =
            kListenReward + kDiscount * (hear_left * value[static_cast<std::size_t>(up)] +
                                         (1.0 - hear_left) * value[static_cast<std::size_t>(down)]);
        next[static_cast<std::size_t>(i)] = std::max({listen, open_left, open_right});
      }
      value = next;
    }
    return value[kHalf];
  }

  double optimal_initial_value_;
};

}  // namespace abt::models

template <>
struct std::hash<abt::models::TigerState> {
  std::size_t operator()(const abt::models::TigerState& s) const noexcept {
    return static_cast<std::size_t>(s.tiger);
  }
};

template <>
struct std::hash<abt::models::TigerAction> {
  std::size_t operator()(abt::models::TigerAction a) const noexcept {
    return static_cast<std::size_t>(a);
  }
};

template <>
struct std::hash<abt::models::TigerObservation> {
  std::size_t operator()(const abt::models::TigerObservation& o) const noexcept {
    return static_cast<std::size_t>(o.heard);
  }
};

static_assert(abt::check_model<abt::models::Tiger>());
static_assert(abt::HasHeuristic<abt::models::Tiger>);
static_assert(abt::HasRewardRange<abt::models::Tiger>);
static_assert(std::is_trivially_copyable_v<abt::models::TigerState>);
