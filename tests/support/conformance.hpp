#pragma once
/// The model conformance battery: one GoogleTest suite that every model runs,
/// checking the contract of `abt/model.hpp` on states the model itself
/// produces. It uses only the model concept, never the solver, so a model can
/// be checked before anything plans with it.
///
/// A model is handed to the suite through a traits type:
///
///     struct TigerTraits {
///       static abt::models::Tiger make() { return {}; }
///       // optional: static constexpr std::size_t kWalks = 64;       random walks
///       //           static constexpr std::size_t kWalkLength = 40;  steps per walk
///       //           static constexpr std::uint64_t kSeed = 7;       walk seed
///     };
///     namespace abt::test {
///     INSTANTIATE_TYPED_TEST_SUITE_P(Tiger, ModelConformance,
///                                    ::testing::Types<TigerTraits>);
///     }
///
/// (the instantiation must sit in namespace abt::test, where the suite is).
///
/// The states come from random walks: `sample_initial_state`, then actions
/// drawn uniformly from `actions(s)` until a terminal state or the walk length,
/// all from fixed seeds, so a failure reproduces. The checks:
/// - `discount()` is in (0, 1]; `reward_range()`, when offered, is ordered;
/// - `sample_initial_state` and `step` are functions of the RNG alone: the
///   same engine state gives an identical result and leaves the engine in the
///   same state;
/// - every reward is finite and, when the model offers `reward_range()`,
///   inside it; `Step::terminal` agrees with `is_terminal(next_state)`;
/// - `actions(s)` is non-empty for non-terminal states and the same list each
///   time it is asked;
/// - `std::hash` agrees with `==` for states, actions and observations, and
///   copies compare equal;
/// - `heuristic_value` is finite, when offered;
/// - `observation_key` gives equal keys (with equal hashes) for equal
///   observations, when offered;
/// - for a changeable model (`abt::ChangeableModel`, `abt/change.hpp`), the
///   split dynamics agree with `step` draw for draw: from the same engine
///   state, `next_state`, then `observe`, then `reward` give `step`'s result
///   and leave the engine where `step` leaves it; the reward is finite.

#include <gtest/gtest.h>

#include <algorithm>
#include <utility>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <ranges>
#include <type_traits>
#include <vector>

#include "abt/change.hpp"
#include "abt/model.hpp"
#include "abt/random.hpp"

namespace abt::test {

namespace conformance_detail {

template <class Traits>
constexpr std::size_t walks() {
  if constexpr (requires { Traits::kWalks; }) {
    return Traits::kWalks;
  } else {
    return 64;
  }
}

template <class Traits>
constexpr std::size_t walk_length() {
  if constexpr (requires { Traits::kWalkLength; }) {
    return Traits::kWalkLength;
  } else {
    return 40;
  }
}

template <class Traits>
constexpr std::uint64_t seed() {
  if constexpr (requires { Traits::kSeed; }) {
    return Traits::kSeed;
  } else {
    return 0x5eed2024ULL;
  }
}

/// Pairwise checks are quadratic; this many values of each kind are enough to
/// meet the equal pairs that a discrete model revisits.
inline constexpr std::size_t kPairwiseLimit = 400;

template <class T>
void expect_hash_agrees_with_equality(const std::vector<T>& values, const char* what) {
  const std::hash<T> hash{};
  for (std::size_t i = 0; i < values.size(); ++i) {
    const T copy = values[i];
    EXPECT_TRUE(copy == values[i]) << what << " " << i << ": a copy does not compare equal";
    EXPECT_EQ(hash(copy), hash(values[i])) << what << " " << i << ": a copy hashes differently";
  }
  const std::size_t n = std::min(values.size(), kPairwiseLimit);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      if (values[i] == values[j]) {
        EXPECT_EQ(hash(values[i]), hash(values[j]))
            << what << "s " << i << " and " << j << " compare equal but hash differently";
      }
    }
  }
}

}  // namespace conformance_detail

template <class Traits>
class ModelConformance : public ::testing::Test {
 protected:
  using Model = std::remove_cvref_t<decltype(Traits::make())>;
  using State = typename Model::State;
  using Action = typename Model::Action;
  using Observation = typename Model::Observation;

  static constexpr std::uint64_t kSeed = conformance_detail::seed<Traits>();

  ModelConformance() : model_(Traits::make()) {
    static_assert(GenerativeModel<Model>, "the conformance battery needs a GenerativeModel");
    Rng rng(kSeed);
    for (std::size_t walk = 0; walk < conformance_detail::walks<Traits>(); ++walk) {
      State state = model_.sample_initial_state(rng);
      states_.push_back(state);
      for (std::size_t t = 0; t < conformance_detail::walk_length<Traits>(); ++t) {
        if (model_.is_terminal(state)) break;
        const auto& available = model_.actions(state);
        const auto count = static_cast<std::size_t>(std::ranges::size(available));
        if (count == 0) break;  // reported by NonTerminalStatesOfferActions
        const Action action =
            std::ranges::begin(available)[static_cast<std::ptrdiff_t>(uniform_index(rng, count))];
        auto result = model_.step(state, action, rng);
        actions_.push_back(action);
        observations_.push_back(result.observation);
        state = result.next_state;
        states_.push_back(state);
      }
    }
  }

  /// The actions of a state as a vector (the model may return any range).
  std::vector<Action> actions_of(const State& state) const {
    std::vector<Action> out;
    for (const auto& action : model_.actions(state)) out.push_back(action);
    return out;
  }

  const Model model_;
  std::vector<State> states_;
  std::vector<Action> actions_;
  std::vector<Observation> observations_;
};

TYPED_TEST_SUITE_P(ModelConformance);

TYPED_TEST_P(ModelConformance, DiscountIsInUnitInterval) {
  const double discount = this->model_.discount();
  EXPECT_GT(discount, 0.0);
  EXPECT_LE(discount, 1.0);
}

TYPED_TEST_P(ModelConformance, RewardRangeIsOrdered) {
  using M = typename TestFixture::Model;
  if constexpr (HasRewardRange<M>) {
    const RewardRange range = this->model_.reward_range();
    EXPECT_TRUE(std::isfinite(range.min));
    EXPECT_TRUE(std::isfinite(range.max));
    EXPECT_LE(range.min, range.max);
  } else {
    GTEST_SKIP() << "the model offers no reward_range()";
  }
}

TYPED_TEST_P(ModelConformance, WalksReachSeveralStates) {
  // Guards the other checks against a walk that never left its first state.
  EXPECT_GT(this->states_.size(), conformance_detail::walks<TypeParam>());
}

TYPED_TEST_P(ModelConformance, InitialStateIsReproducibleFromCopiedRng) {
  for (std::uint64_t i = 0; i < 32; ++i) {
    Rng first(derive_seed(TestFixture::kSeed, i));
    Rng second = first;
    const auto a = this->model_.sample_initial_state(first);
    const auto b = this->model_.sample_initial_state(second);
    EXPECT_TRUE(a == b) << "draw " << i;
    EXPECT_TRUE(first == second) << "draw " << i << ": the engines diverged";
  }
}

TYPED_TEST_P(ModelConformance, StepIsReproducibleFromCopiedRng) {
  const auto& model = this->model_;
  for (std::size_t i = 0; i < this->states_.size(); ++i) {
    const auto& state = this->states_[i];
    if (model.is_terminal(state)) continue;
    for (const auto& action : this->actions_of(state)) {
      Rng first(derive_seed(TestFixture::kSeed, i));
      Rng second = first;
      const auto a = model.step(state, action, first);
      const auto b = model.step(state, action, second);
      EXPECT_TRUE(a.next_state == b.next_state) << "state " << i << ": next states differ";
      EXPECT_TRUE(a.observation == b.observation) << "state " << i << ": observations differ";
      if (!(std::isnan(a.reward) && std::isnan(b.reward))) {
        EXPECT_EQ(a.reward, b.reward) << "state " << i;
      }
      EXPECT_EQ(a.terminal, b.terminal) << "state " << i;
      EXPECT_TRUE(first == second) << "state " << i << ": the engines diverged";
    }
  }
}

TYPED_TEST_P(ModelConformance, RewardsAreFiniteAndInRange) {
  using M = typename TestFixture::Model;
  const auto& model = this->model_;
  Rng rng(TestFixture::kSeed + 1);
  for (std::size_t i = 0; i < this->states_.size(); ++i) {
    const auto& state = this->states_[i];
    if (model.is_terminal(state)) continue;
    for (const auto& action : this->actions_of(state)) {
      const auto result = model.step(state, action, rng);
      ASSERT_TRUE(std::isfinite(result.reward)) << "state " << i << ": reward " << result.reward;
      if constexpr (HasRewardRange<M>) {
        const RewardRange range = model.reward_range();
        EXPECT_GE(result.reward, range.min) << "state " << i;
        EXPECT_LE(result.reward, range.max) << "state " << i;
      }
    }
  }
}

TYPED_TEST_P(ModelConformance, StepTerminalFlagMatchesIsTerminal) {
  const auto& model = this->model_;
  Rng rng(TestFixture::kSeed + 2);
  for (std::size_t i = 0; i < this->states_.size(); ++i) {
    const auto& state = this->states_[i];
    if (model.is_terminal(state)) continue;
    for (const auto& action : this->actions_of(state)) {
      const auto result = model.step(state, action, rng);
      EXPECT_EQ(result.terminal, static_cast<bool>(model.is_terminal(result.next_state)))
          << "state " << i;
    }
  }
}

TYPED_TEST_P(ModelConformance, NonTerminalStatesOfferActions) {
  const auto& model = this->model_;
  for (std::size_t i = 0; i < this->states_.size(); ++i) {
    const auto& state = this->states_[i];
    if (model.is_terminal(state)) continue;
    const auto first = this->actions_of(state);
    EXPECT_FALSE(first.empty()) << "non-terminal state " << i << " has no actions";
    const auto again = this->actions_of(state);
    EXPECT_TRUE(first == again) << "state " << i << ": actions(s) changed between calls";
  }
}

TYPED_TEST_P(ModelConformance, HashAgreesWithEquality) {
  conformance_detail::expect_hash_agrees_with_equality(this->states_, "state");
  conformance_detail::expect_hash_agrees_with_equality(this->actions_, "action");
  conformance_detail::expect_hash_agrees_with_equality(this->observations_, "observation");
}

TYPED_TEST_P(ModelConformance, HeuristicIsFinite) {
  using M = typename TestFixture::Model;
  if constexpr (HasHeuristic<M>) {
    for (std::size_t i = 0; i < this->states_.size(); ++i) {
      const double value = this->model_.heuristic_value(this->states_[i]);
      EXPECT_TRUE(std::isfinite(value)) << "state " << i << ": heuristic " << value;
    }
  } else {
    GTEST_SKIP() << "the model offers no heuristic_value()";
  }
}

TYPED_TEST_P(ModelConformance, ObservationKeyIsConsistent) {
  using M = typename TestFixture::Model;
  if constexpr (HasObservationKey<M>) {
    using Key = ObservationKey<M>;
    const auto& model = this->model_;
    const auto& observations = this->observations_;
    const std::hash<Key> hash{};
    for (std::size_t i = 0; i < observations.size(); ++i) {
      const auto copy = observations[i];
      const Key a = model.observation_key(observations[i]);
      const Key b = model.observation_key(copy);
      EXPECT_TRUE(a == b) << "observation " << i << ": a copy gets another key";
      EXPECT_EQ(hash(a), hash(b)) << "observation " << i;
    }
    const std::size_t n = std::min(observations.size(), conformance_detail::kPairwiseLimit);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        if (!(observations[i] == observations[j])) continue;
        const Key a = model.observation_key(observations[i]);
        const Key b = model.observation_key(observations[j]);
        EXPECT_TRUE(a == b) << "observations " << i << " and " << j
                            << " are equal but get different keys";
        EXPECT_EQ(hash(a), hash(b)) << "observations " << i << " and " << j;
      }
    }
  } else {
    GTEST_SKIP() << "the model offers no observation_key()";
  }
}

TYPED_TEST_P(ModelConformance, SplitDynamicsAgreeWithStep) {
  using M = typename TestFixture::Model;
  if constexpr (ChangeableModel<M>) {
    const auto& model = this->model_;
    for (std::size_t i = 0; i < this->states_.size(); ++i) {
      const auto& state = this->states_[i];
      if (model.is_terminal(state)) continue;
      for (const auto& action : this->actions_of(state)) {
        Rng whole(derive_seed(TestFixture::kSeed + 3, i));
        Rng split = whole;
        const auto expected = model.step(state, action, whole);
        const auto next = model.next_state(state, action, split);
        const auto observation = model.observe(next, action, split);
        const double reward = model.reward(state, action, next);
        EXPECT_TRUE(next == expected.next_state) << "state " << i << ": next_state differs";
        EXPECT_TRUE(observation == expected.observation) << "state " << i << ": observe differs";
        EXPECT_TRUE(std::isfinite(reward)) << "state " << i << ": reward " << reward;
        if (!(std::isnan(reward) && std::isnan(expected.reward))) {
          EXPECT_EQ(reward, expected.reward) << "state " << i << ": reward differs";
        }
        EXPECT_EQ(expected.terminal, static_cast<bool>(model.is_terminal(next))) << "state " << i;
        EXPECT_TRUE(whole == split)
            << "state " << i << ": next_state and observe leave the engine elsewhere than step";
      }
    }
  } else {
    GTEST_SKIP() << "the model is not an abt::ChangeableModel";
  }
}

/// transition_probability, where offered, agrees with next_state: every drawn
/// next state has a positive probability and turns up about as often as it
/// says (within four standard errors over 400 draws from each state).
TYPED_TEST_P(ModelConformance, TransitionProbabilityMatchesNextState) {
  using M = typename TestFixture::Model;
  if constexpr (ChangeableModel<M> && HasTransitionProbability<M>) {
    const auto& model = this->model_;
    constexpr int kDraws = 400;
    for (std::size_t i = 0; i < this->states_.size(); i += 7) {
      const auto& state = this->states_[i];
      if (model.is_terminal(state)) continue;
      for (const auto& action : this->actions_of(state)) {
        Rng rng(derive_seed(TestFixture::kSeed + 5, i));
        std::vector<std::pair<typename M::State, int>> seen;
        for (int d = 0; d < kDraws; ++d) {
          const auto next = model.next_state(state, action, rng);
          auto it = std::find_if(seen.begin(), seen.end(),
                                 [&](const auto& p) { return p.first == next; });
          if (it == seen.end()) {
            seen.emplace_back(next, 1);
          } else {
            ++it->second;
          }
        }
        double total = 0.0;
        for (const auto& [next, count] : seen) {
          const double p = model.transition_probability(state, action, next);
          total += p;
          const double share = static_cast<double>(count) / kDraws;
          EXPECT_GT(p, 0.0) << "state " << i << ": a drawn next state has probability 0";
          EXPECT_NEAR(share, p, 4.0 * std::sqrt(p * (1.0 - p) / kDraws) + 1e-9)
              << "state " << i << ": next_state's frequency and transition_probability differ";
        }
        EXPECT_LE(total, 1.0 + 1e-9) << "state " << i << ": probabilities sum above 1";
      }
    }
  } else {
    GTEST_SKIP() << "the model offers no transition_probability";
  }
}

REGISTER_TYPED_TEST_SUITE_P(ModelConformance, DiscountIsInUnitInterval, RewardRangeIsOrdered,
                            WalksReachSeveralStates, InitialStateIsReproducibleFromCopiedRng,
                            StepIsReproducibleFromCopiedRng, RewardsAreFiniteAndInRange,
                            StepTerminalFlagMatchesIsTerminal, NonTerminalStatesOfferActions,
                            HashAgreesWithEquality, HeuristicIsFinite, ObservationKeyIsConsistent,
                            SplitDynamicsAgreeWithStep, TransitionProbabilityMatchesNextState);

}  // namespace abt::test
