// TabularModel built from definitions written here: the checks of the
// constructor, sampling against the tables, rewards that depend on the next
// state and the observation, terminal states, the MDP heuristic against
// values computed by hand, and the conformance battery on real files.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "abt/pomdp_file/read.hpp"
#include "abt/pomdp_file/tabular_model.hpp"
#include "abt/solver.hpp"
#include "pomdp_file/corpus.hpp"
#include "support/conformance.hpp"

namespace abt::pomdp_file {
namespace {

using ::testing::HasSubstr;

/// Two states, two actions, two observations: "stay" keeps the state, "flip"
/// moves to the other state with probability 0.8; the observation reports
/// the state reached with probability 0.9. R(s, a, s', o) = 1 when s' = 1,
/// plus 10 when o = 1 under "flip": it depends on the outcome.
TabularDefinition two_states() {
  TabularDefinition d;
  d.state_names = {"left", "right"};
  d.action_names = {"stay", "flip"};
  d.observation_names = {"saw-left", "saw-right"};
  d.discount = 0.9;
  d.start = {0.25, 0.75};
  d.transitions = {
      {{0, 1.0}},            // stay, left
      {{1, 1.0}},            // stay, right
      {{0, 0.2}, {1, 0.8}},  // flip, left
      {{0, 0.8}, {1, 0.2}},  // flip, right
  };
  d.observations = {
      {{0, 0.9}, {1, 0.1}},  // stay, into left
      {{0, 0.1}, {1, 0.9}},  // stay, into right
      {{0, 0.9}, {1, 0.1}},  // flip, into left
      {{0, 0.1}, {1, 0.9}},  // flip, into right
  };
  d.reward = [](std::uint32_t a, std::uint32_t, std::uint32_t next, std::uint32_t o) {
    return (next == 1 ? 1.0 : 0.0) + (a == 1 && o == 1 ? 10.0 : 0.0);
  };
  return d;
}

TEST(TabularModel, KeepsTheTablesItWasGiven) {
  const TabularModel m(two_states());
  EXPECT_EQ(m.state_count(), 2u);
  EXPECT_EQ(m.action_count(), 2u);
  EXPECT_EQ(m.observation_count(), 2u);
  EXPECT_EQ(m.discount(), 0.9);
  EXPECT_EQ(m.name(State{1}), "right");
  EXPECT_EQ(m.name(Action{1}), "flip");
  EXPECT_EQ(m.name(Observation{0}), "saw-left");
  EXPECT_EQ(m.find_state("right"), State{1});
  EXPECT_EQ(m.find_action("jump"), std::nullopt);
  EXPECT_THAT(m.start_belief(), ::testing::ElementsAre(0.25, 0.75));
  EXPECT_EQ(m.transition_probability(State{0}, Action{1}, State{1}), 0.8);
  EXPECT_EQ(m.transition_probability(State{0}, Action{0}, State{1}), 0.0);
  EXPECT_EQ(m.observation_probability(Action{0}, State{1}, Observation{1}), 0.9);
  EXPECT_EQ(m.observation_likelihood(State{1}, Action{0}, Observation{0}), 0.1);
}

TEST(TabularModel, RewardsThatDependOnTheOutcomeAreKeptPerOutcome) {
  const TabularModel m(two_states());
  // stay from right: s' = right always; R = 1 whatever is observed.
  EXPECT_FALSE(m.reward_depends_on_outcome(State{1}, Action{0}));
  EXPECT_EQ(m.expected_reward(State{1}, Action{0}), 1.0);
  // stay from left: s' = left, R = 0.
  EXPECT_EQ(m.expected_reward(State{0}, Action{0}), 0.0);
  // flip from left: R = [s'=right] + 10 [o=saw-right].
  EXPECT_TRUE(m.reward_depends_on_outcome(State{0}, Action{1}));
  EXPECT_EQ(m.reward(State{0}, Action{1}, State{1}, Observation{1}), 11.0);
  EXPECT_EQ(m.reward(State{0}, Action{1}, State{1}, Observation{0}), 1.0);
  EXPECT_EQ(m.reward(State{0}, Action{1}, State{0}, Observation{1}), 10.0);
  EXPECT_EQ(m.reward(State{0}, Action{1}, State{0}, Observation{0}), 0.0);
  // E = 0.8 (1 + 10 * 0.9) + 0.2 (10 * 0.1) = 8.0 + 0.2 = 8.2
  EXPECT_NEAR(m.expected_reward(State{0}, Action{1}), 8.2, 1e-12);
  EXPECT_EQ(m.reward_range().min, 0.0);
  EXPECT_EQ(m.reward_range().max, 11.0);
}

TEST(TabularModel, StepDrawsFromTheTablesAndPaysTheOutcomesReward) {
  const TabularModel m(two_states());
  Rng rng(12345);
  constexpr int kDraws = 200'000;
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> counts;
  double reward_sum = 0.0;
  for (int i = 0; i < kDraws; ++i) {
    const auto step = m.step(State{0}, Action{1}, rng);
    ++counts[std::pair{step.next_state.index, step.observation.index}];
    EXPECT_EQ(step.reward, m.reward(State{0}, Action{1}, step.next_state, step.observation));
    reward_sum += step.reward;
  }
  // P(s', o) = T(s'|left, flip) O(o|s', flip); 4 standard errors at most.
  for (std::uint32_t next = 0; next < 2; ++next) {
    for (std::uint32_t o = 0; o < 2; ++o) {
      const double p = m.transition_probability(State{0}, Action{1}, State{next}) *
                       m.observation_probability(Action{1}, State{next}, Observation{o});
      const double se = std::sqrt(p * (1 - p) / kDraws);
      const double seen = counts[std::pair{next, o}] / double(kDraws);
      EXPECT_NEAR(seen, p, 4 * se) << next << ", " << o;
    }
  }
  EXPECT_NEAR(reward_sum / kDraws, 8.2, 0.05);
}

TEST(TabularModel, SamplesTheStartBelief) {
  const TabularModel m(two_states());
  Rng rng(7);
  int right = 0;
  constexpr int kDraws = 100'000;
  for (int i = 0; i < kDraws; ++i) right += m.sample_initial_state(rng).index == 1 ? 1 : 0;
  EXPECT_NEAR(right / double(kDraws), 0.75, 4 * std::sqrt(0.75 * 0.25 / kDraws));
}

TEST(TabularModel, MdpHeuristicIsTheFullyObservedValue) {
  // Hand-solved: from right, "stay" earns 1 a step: V(right) >= 1 / (1 - 0.9) = 10.
  // flip from right: E R = 0.8 (10 * 0.1) + 0.2 (1 + 10 * 0.9) = 0.8 + 2.0 = 2.8.
  // flip from left:  E R = 8.2. The fixed point of
  //   V(l) = max(0 + 0.9 V(l), 8.2 + 0.9 (0.2 V(l) + 0.8 V(r)))
  //   V(r) = max(1 + 0.9 V(r), 2.8 + 0.9 (0.8 V(l) + 0.2 V(r)))
  // is found by iterating the same equations here to 1e-12.
  double l = 0.0;
  double r = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const double nl = std::max(0.9 * l, 8.2 + 0.9 * (0.2 * l + 0.8 * r));
    const double nr = std::max(1 + 0.9 * r, 2.8 + 0.9 * (0.8 * l + 0.2 * r));
    l = nl;
    r = nr;
  }
  const TabularModel m(two_states());
  EXPECT_NEAR(m.heuristic_value(State{0}), l, 1e-6 * l);
  EXPECT_NEAR(m.heuristic_value(State{1}), r, 1e-6 * r);
  // Both exceed what either state earns by staying put.
  EXPECT_GT(m.heuristic_value(State{1}), 10.0);

  const TabularModel zero(two_states(), {.heuristic = TabularOptions::Heuristic::zero});
  EXPECT_EQ(zero.heuristic_value(State{0}), 0.0);
  EXPECT_EQ(zero.heuristic_value(State{1}), 0.0);
}

TEST(TabularModel, UndiscountedHeuristicCountsTheHorizonsSteps) {
  TabularDefinition d = two_states();
  d.discount = 1.0;
  // Staying right pays 1 a step: over h steps at least h.
  const TabularModel m(d, {.mdp_horizon = 7});
  EXPECT_GE(m.heuristic_value(State{1}), 7.0);
  const TabularModel longer(d, {.mdp_horizon = 70});
  EXPECT_GE(longer.heuristic_value(State{1}), 70.0);
}

TEST(TabularModel, AbsorbingZeroRewardStatesAreTerminal) {
  TabularDefinition d = two_states();
  // "right" now stays put under both actions and pays nothing.
  d.transitions[1] = {{1, 1.0}};
  d.transitions[3] = {{1, 1.0}};
  d.reward = [](std::uint32_t, std::uint32_t s, std::uint32_t, std::uint32_t) {
    return s == 1 ? 0.0 : -1.0;
  };
  const TabularModel m(d);
  EXPECT_TRUE(m.is_terminal(State{1}));
  EXPECT_FALSE(m.is_terminal(State{0}));
  EXPECT_EQ(m.heuristic_value(State{1}), 0.0);
  Rng rng(3);
  bool reached = false;
  for (int i = 0; i < 100 && !reached; ++i) {
    const auto step = m.step(State{0}, Action{1}, rng);
    EXPECT_EQ(step.terminal, step.next_state.index == 1);
    reached = step.terminal;
  }
  EXPECT_TRUE(reached);
  // An absorbing state that pays is not terminal.
  EXPECT_FALSE(TabularModel(two_states()).is_terminal(State{1}));
}

TEST(TabularModel, RenormalisesRowsWithinTheTolerance) {
  TabularDefinition d = two_states();
  d.start = {0.333333, 0.666666};
  d.transitions[2] = {{0, 0.199999}, {1, 0.8}};
  const TabularModel m(d);
  EXPECT_TRUE(m.start_renormalised());
  EXPECT_EQ(m.renormalised_rows(), 2u);
  EXPECT_NEAR(m.start_belief()[0] + m.start_belief()[1], 1.0, 1e-15);
  EXPECT_NEAR(m.transition_probability(State{0}, Action{1}, State{0}), 0.199999 / 0.999999, 1e-15);
}

void expect_rejected(TabularDefinition d, const std::string& words) {
  try {
    const TabularModel m(std::move(d));
    ADD_FAILURE() << "accepted; expected an error with: " << words;
  } catch (const InvalidArgument& e) {
    EXPECT_THAT(e.what(), HasSubstr(words));
  }
}

TEST(TabularModel, RejectsBadDefinitionsNamingTheRow) {
  {
    TabularDefinition d = two_states();
    d.transitions[2] = {{0, 0.3}, {1, 0.8}};
    expect_rejected(d, "T(. | left, flip) sums to 1.1");
  }
  {
    TabularDefinition d = two_states();
    d.observations[1] = {{0, 0.5}};
    expect_rejected(d, "O(. | right, stay) sums to 0.5");
  }
  {
    TabularDefinition d = two_states();
    d.transitions[0] = {{1, 0.5}, {0, 0.5}};
    expect_rejected(d, "increasing");
  }
  {
    TabularDefinition d = two_states();
    d.transitions[0] = {{2, 1.0}};
    expect_rejected(d, "index 2 is out of range");
  }
  {
    TabularDefinition d = two_states();
    d.transitions[0] = {{0, std::nan("")}, {1, 1.0}};
    expect_rejected(d, "not in [0, 1]");
  }
  {
    TabularDefinition d = two_states();
    d.start = {0.5, 0.6};
    expect_rejected(d, "the start belief sums to");
  }
  {
    TabularDefinition d = two_states();
    d.start = {1.0};
    expect_rejected(d, "1 probabilities for 2 states");
  }
  {
    TabularDefinition d = two_states();
    d.discount = 0.0;
    expect_rejected(d, "discount must be in (0, 1]");
  }
  {
    TabularDefinition d = two_states();
    d.state_names = {"same", "same"};
    expect_rejected(d, "share the name 'same'");
  }
  {
    TabularDefinition d = two_states();
    d.transitions.pop_back();
    expect_rejected(d, "expected 4 transition and observation rows");
  }
  {
    TabularDefinition d = two_states();
    d.reward = [](std::uint32_t, std::uint32_t, std::uint32_t, std::uint32_t) {
      return std::nan("");
    };
    expect_rejected(d, "R(left, stay, left, saw-left) is nan");
  }
}

TEST(TabularModel, TheSolverListensFirstInTigerFromTheFile) {
  // At the uniform start belief of tiger.95.POMDP listening is optimal (an
  // open pays 0.5 (10 - 100) = -45 in expectation).
  const TabularModel m = read_model_file(test::data_path("pomdp/tiger.95.POMDP")).model;
  SolverOptions options;
  options.seed = 11;
  options.exploration = 100.0;
  Solver<TabularModel> solver(m, options);
  solver.improve(Budget::episodes(20'000));
  const auto action = solver.best_action();
  ASSERT_TRUE(action.has_value());
  EXPECT_EQ(m.name(*action), "listen");
}

}  // namespace
}  // namespace abt::pomdp_file

// ---- the conformance battery on models read from the corpus ---------------------

namespace abt::test {

inline abt::pomdp_file::TabularModel load(const std::string& relative) {
  return abt::pomdp_file::read_model_file(abt::pomdp_file::test::data_path(relative)).model;
}

struct TigerFileTraits {
  static abt::pomdp_file::TabularModel make() { return load("pomdp/tiger.95.POMDP"); }
};
struct HallwayFileTraits {
  static abt::pomdp_file::TabularModel make() { return load("pomdp/hallway.POMDP"); }
};
struct RockSample44FileTraits {
  static abt::pomdp_file::TabularModel make() { return load("pomdp/RockSample_4_4.pomdp"); }
};
struct OneDimensionFileTraits {  // rewards that depend on the next state
  static abt::pomdp_file::TabularModel make() { return load("pomdp/1d.POMDP"); }
};

INSTANTIATE_TYPED_TEST_SUITE_P(TigerFile, ModelConformance, ::testing::Types<TigerFileTraits>);
INSTANTIATE_TYPED_TEST_SUITE_P(HallwayFile, ModelConformance, ::testing::Types<HallwayFileTraits>);
INSTANTIATE_TYPED_TEST_SUITE_P(RockSample44File, ModelConformance,
                               ::testing::Types<RockSample44FileTraits>);
INSTANTIATE_TYPED_TEST_SUITE_P(OneDimensionFile, ModelConformance,
                               ::testing::Types<OneDimensionFileTraits>);

}  // namespace abt::test
