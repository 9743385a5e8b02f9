// The POMDPX reader (abt::pomdp_file::parse_pomdpx): the corpus files against their .pomdp
// twins, hand-written factored models whose flattened tables are checked by hand, and every
// error with the line and column of the element at fault.
//
// Error tests edit one fragment of a small model and name the text the error must point at;
// `locate` finds its line and column (from 1), so the expected location is exact without
// counting lines by hand.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "abt/pomdp_file/read.hpp"
#include "abt/pomdp_file/tabular_model.hpp"
#include "pomdp_file/corpus.hpp"

namespace abt::pomdp_file {
namespace {

using ::testing::AllOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

constexpr std::string_view kSource = "snippet.pomdpx";

const auto data = test::data_path;

LoadedModel load(std::string_view text, const ReadOptions& options = {}) {
  return parse_pomdpx(text, kSource, options);
}

/// Line and column (from 1) of the first occurrence of `needle` in `text`.
std::pair<std::size_t, std::size_t> locate(std::string_view text, std::string_view needle) {
  const std::size_t at = text.find(needle);
  if (at == std::string_view::npos) {
    ADD_FAILURE() << "'" << needle << "' is not in the text";
    return {0, 0};
  }
  std::size_t line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < at; ++i) {
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  return {line, at - line_start + 1};
}

/// `text` with its one occurrence of `from` replaced by `to`.
std::string edit(std::string text, std::string_view from, std::string_view to) {
  const std::size_t at = text.find(from);
  if (at == std::string::npos || text.find(from, at + 1) != std::string::npos) {
    ADD_FAILURE() << "'" << from << "' does not occur exactly once";
    return text;
  }
  return text.replace(at, from.size(), to);
}

/// Whether parsing `text` throws a ParseError at the first occurrence of `at` whose message
/// matches `message`, and whose what() is "snippet.pomdpx:line:column: message".
::testing::AssertionResult fails_at(std::string_view text, std::string_view at,
                                    const ::testing::Matcher<const std::string&>& message,
                                    const ReadOptions& options = {}) {
  const auto [line, column] = locate(text, at);
  try {
    load(text, options);
  } catch (const ParseError& e) {
    const std::string where =
        std::string(kSource) + ":" + std::to_string(line) + ":" + std::to_string(column) + ": ";
    if (e.file() == kSource && e.line() == line && e.column() == column &&
        message.Matches(e.message()) && std::string(e.what()) == where + e.message()) {
      return ::testing::AssertionSuccess();
    }
    return ::testing::AssertionFailure()
           << "expected an error at " << line << ":" << column << ", got " << e.what();
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "threw something else than a ParseError: " << e.what();
  }
  return ::testing::AssertionFailure() << "parsed without an error";
}

// ---- a small factored model ----------------------------------------------------------
//
// x in {a, b} and y in {s0, s1, s2} (from NumValues); one observation o in {hi, lo} that
// depends on the next x; actions stay and move. Flattened states, x most significant:
//   0 a_s0, 1 a_s1, 2 a_s2, 3 b_s0, 4 b_s1, 5 b_s2.
// - start: x is a with 1/4, b with 3/4; y uniform.
// - stay: both variables keep their value (identity). move: x goes a -> (a .1, b .9) and
//   b -> (a .8, b .2); y keeps its value ('*' with identity) except that from s0 it goes to
//   s1 or s2 with 1/2 each (a later entry overwriting part of the identity).
// - O: x' = a -> hi .7, lo .3; x' = b -> 1/2 each ('*' with one number).
// - R: the sum of two Funcs: move costs 1, and 10 when the previous x is b, except that a next
//   y of s2 pays 5 whatever x was (a later entry again).
struct Parts {
  std::string head =
      "<?xml version=\"1.0\" encoding=\"ISO-8859-1\"?>\n"
      "<pomdpx version=\"0.1\" id=\"two\">\n"
      "<Description>two state variables</Description>\n"
      "<Discount>0.9</Discount>\n";
  std::string variables =
      "<Variable>\n"
      "<StateVar vnamePrev=\"x0\" vnameCurr=\"x1\" fullyObs=\"false\">\n"
      "  <ValueEnum>a b</ValueEnum>\n"
      "</StateVar>\n"
      "<StateVar vnamePrev=\"y0\" vnameCurr=\"y1\"><NumValues>3</NumValues></StateVar>\n"
      "<ObsVar vname=\"o\"><ValueEnum>hi lo</ValueEnum></ObsVar>\n"
      "<ActionVar vname=\"act\"><ValueEnum>stay move</ValueEnum></ActionVar>\n"
      "<RewardVar vname=\"r\"/>\n"
      "</Variable>\n";
  std::string belief =
      "<InitialStateBelief>\n"
      "<CondProb><Var>x0</Var><Parent>null</Parent><Parameter type=\"TBL\">\n"
      "  <Entry><Instance>-</Instance><ProbTable>0.25 0.75</ProbTable></Entry>\n"
      "</Parameter></CondProb>\n"
      "<CondProb><Var>y0</Var><Parent>null</Parent><Parameter>\n"
      "  <Entry><Instance>-</Instance><ProbTable>uniform</ProbTable></Entry>\n"
      "</Parameter></CondProb>\n"
      "</InitialStateBelief>\n";
  std::string transitions =
      "<StateTransitionFunction>\n"
      "<CondProb><Var>x1</Var><Parent>act x0</Parent><Parameter type=\"TBL\">\n"
      "  <Entry><Instance>stay - -</Instance><ProbTable>identity</ProbTable></Entry>\n"
      "  <Entry><Instance>move - -</Instance><ProbTable>0.1 0.9 0.8 0.2</ProbTable></Entry>\n"
      "</Parameter></CondProb>\n"
      "<CondProb><Var>y1</Var><Parent>act y0</Parent><Parameter type=\"TBL\">\n"
      "  <Entry><Instance>* - -</Instance><ProbTable>identity</ProbTable></Entry>\n"
      "  <Entry><Instance>move s0 -</Instance><ProbTable>0 0.5 0.5</ProbTable></Entry>\n"
      "</Parameter></CondProb>\n"
      "</StateTransitionFunction>\n";
  std::string observations =
      "<ObsFunction>\n"
      "<CondProb><Var>o</Var><Parent>x1</Parent><Parameter type=\"TBL\">\n"
      "  <Entry><Instance>a -</Instance><ProbTable>0.7 0.3</ProbTable></Entry>\n"
      "  <Entry><Instance>b *</Instance><ProbTable>0.5</ProbTable></Entry>\n"
      "</Parameter></CondProb>\n"
      "</ObsFunction>\n";
  std::string rewards =
      "<RewardFunction>\n"
      "<Func><Var>r</Var><Parent>act</Parent><Parameter type=\"TBL\">\n"
      "  <Entry><Instance>-</Instance><ValueTable>0 -1</ValueTable></Entry>\n"
      "</Parameter></Func>\n"
      "<Func><Var>r</Var><Parent>x0 y1</Parent><Parameter type=\"TBL\">\n"
      "  <Entry><Instance>b *</Instance><ValueTable>10</ValueTable></Entry>\n"
      "  <Entry><Instance>* s2</Instance><ValueTable>5</ValueTable></Entry>\n"
      "</Parameter></Func>\n"
      "</RewardFunction>\n";
  std::string tail = "</pomdpx>\n";

  std::string text() const {
    return head + variables + belief + transitions + observations + rewards + tail;
  }
};

std::string two_vars() { return Parts().text(); }

constexpr State kAS0{0}, kAS1{1}, kAS2{2}, kBS0{3}, kBS1{4}, kBS2{5};
constexpr Action kStay{0}, kMove{1};
constexpr Observation kHi{0}, kLo{1};

TEST(Pomdpx, FlattensTwoStateVariablesFirstMostSignificant) {
  const LoadedModel loaded = load(two_vars());
  const TabularModel& m = loaded.model;
  EXPECT_THAT(loaded.warnings, IsEmpty());
  EXPECT_DOUBLE_EQ(m.discount(), 0.9);
  EXPECT_THAT(m.state_names(), ElementsAre("a_s0", "a_s1", "a_s2", "b_s0", "b_s1", "b_s2"));
  EXPECT_THAT(m.action_names(), ElementsAre("stay", "move"));
  EXPECT_THAT(m.observation_names(), ElementsAre("hi", "lo"));

  // The start is the product of the two factors.
  const std::vector<double> start(m.start_belief().begin(), m.start_belief().end());
  ASSERT_EQ(start.size(), 6u);
  for (std::size_t s = 0; s < 6; ++s) {
    EXPECT_NEAR(start[s], (s < 3 ? 0.25 : 0.75) / 3.0, 1e-15) << s;
  }

  // stay: identity on both variables ("-" "-" identity, and "*" "-" "-" identity).
  for (std::uint32_t s = 0; s < 6; ++s) {
    EXPECT_THAT(m.transition_row(State{s}, kStay), ElementsAre(Outcome{s, 1.0}));
  }
  // move from a_s0: x -> a .1 / b .9, y -> s1 / s2 at 1/2 (the later entry overrides the
  // identity's row for s0), in increasing index.
  EXPECT_THAT(m.transition_row(kAS0, kMove),
              ElementsAre(Outcome{1, 0.05}, Outcome{2, 0.05}, Outcome{4, 0.45}, Outcome{5, 0.45}));
  // move from b_s2: x -> a .8 / b .2, y stays s2.
  EXPECT_THAT(m.transition_row(kBS2, kMove), ElementsAre(Outcome{2, 0.8}, Outcome{5, 0.2}));
  EXPECT_DOUBLE_EQ(m.transition_probability(kAS1, kMove, kBS1), 0.9);
  EXPECT_DOUBLE_EQ(m.transition_probability(kAS1, kMove, kBS2), 0.0);

  // O depends on the next x only.
  for (const Action a : {kStay, kMove}) {
    for (const State next : {kAS0, kAS1, kAS2}) {
      EXPECT_THAT(m.observation_row(a, next), ElementsAre(Outcome{0, 0.7}, Outcome{1, 0.3}));
    }
    for (const State next : {kBS0, kBS1, kBS2}) {
      EXPECT_THAT(m.observation_row(a, next), ElementsAre(Outcome{0, 0.5}, Outcome{1, 0.5}));
    }
  }
}

TEST(Pomdpx, SumsRewardFuncsThatDependOnTheNextState) {
  const TabularModel m = load(two_vars()).model;
  // stay: 0 from the first Func, plus f(x, y'): 10 when x was b, 5 when y' is s2 (the later
  // entry wins for b as well).
  EXPECT_DOUBLE_EQ(m.expected_reward(kAS0, kStay), 0.0);
  EXPECT_DOUBLE_EQ(m.expected_reward(kAS2, kStay), 5.0);
  EXPECT_DOUBLE_EQ(m.expected_reward(kBS1, kStay), 10.0);
  EXPECT_DOUBLE_EQ(m.expected_reward(kBS2, kStay), 5.0);
  // move from b_s0 reaches y' = s1 (10) or s2 (5) at 1/2 each, minus 1.
  EXPECT_TRUE(m.reward_depends_on_outcome(kBS0, kMove));
  EXPECT_DOUBLE_EQ(m.reward(kBS0, kMove, kAS1, kHi), 9.0);
  EXPECT_DOUBLE_EQ(m.reward(kBS0, kMove, kBS1, kLo), 9.0);
  EXPECT_DOUBLE_EQ(m.reward(kBS0, kMove, kAS2, kHi), 4.0);
  EXPECT_DOUBLE_EQ(m.reward(kBS0, kMove, kBS2, kLo), 4.0);
  EXPECT_DOUBLE_EQ(m.expected_reward(kBS0, kMove), 6.5);
  // from a_s0: y' is s1 (0) or s2 (5).
  EXPECT_DOUBLE_EQ(m.expected_reward(kAS0, kMove), -1.0 + 2.5);
}

TEST(Pomdpx, ReadsValueIndicesAndKeywordsInAnyCase) {
  // The schema lets an <Instance> give a value's index; APPL reads the keywords in any case.
  Parts p;
  p.transitions =
      edit(p.transitions, "<Instance>move s0 -</Instance>", "<Instance>move 0 -</Instance>");
  p.transitions = edit(p.transitions, "<Instance>stay - -</Instance><ProbTable>identity",
                       "<Instance>stay - -</Instance><ProbTable>Identity");
  p.belief = edit(p.belief, ">uniform<", "> UNIFORM <");
  const TabularModel m = load(p.text()).model;
  EXPECT_EQ(m, load(two_vars()).model);
}

TEST(Pomdpx, NumValuesNamesValuesAsApplDoes) {
  const TabularModel m = read_model_file(data("pomdpx/Hallway.pomdpx")).model;
  ASSERT_EQ(m.state_count(), 60u);
  ASSERT_EQ(m.action_count(), 5u);
  ASSERT_EQ(m.observation_count(), 21u);
  for (std::uint32_t i = 0; i < 60; ++i) EXPECT_EQ(m.name(State{i}), "s" + std::to_string(i));
  for (std::uint32_t i = 0; i < 5; ++i) EXPECT_EQ(m.name(Action{i}), "a" + std::to_string(i));
  for (std::uint32_t i = 0; i < 21; ++i) {
    EXPECT_EQ(m.name(Observation{i}), "o" + std::to_string(i));
  }
}

// ---- fully observed state variables --------------------------------------------------
//
// pos in {l, r} is fully observed; rock in {good, bad} is not; the sensor says yes or no.
// Flattened states (pos, rock): 0 l_good, 1 l_bad, 2 r_good, 3 r_bad. Observations are
// (sense, pos), sense most significant: 0 yes_l, 1 yes_r, 2 no_l, 3 no_r.
constexpr std::string_view kMomdp = R"(<pomdpx version="0.1">
<Discount>0.95</Discount>
<Variable>
<StateVar vnamePrev="pos0" vnameCurr="pos1" fullyObs="true"><ValueEnum>l r</ValueEnum></StateVar>
<StateVar vnamePrev="rock0" vnameCurr="rock1"><ValueEnum>good bad</ValueEnum></StateVar>
<ObsVar vname="sense"><ValueEnum>yes no</ValueEnum></ObsVar>
<ActionVar vname="act"><ValueEnum>go check</ValueEnum></ActionVar>
<RewardVar vname="r"/>
</Variable>
<InitialStateBelief>
<CondProb><Var>pos0</Var><Parent>null</Parent><Parameter>
<Entry><Instance>l</Instance><ProbTable>1</ProbTable></Entry></Parameter></CondProb>
<CondProb><Var>rock0</Var><Parent>null</Parent><Parameter>
<Entry><Instance>-</Instance><ProbTable>uniform</ProbTable></Entry></Parameter></CondProb>
</InitialStateBelief>
<StateTransitionFunction>
<CondProb><Var>pos1</Var><Parent>act pos0</Parent><Parameter>
<Entry><Instance>go - -</Instance><ProbTable>0 1 1 0</ProbTable></Entry>
<Entry><Instance>check - -</Instance><ProbTable>identity</ProbTable></Entry></Parameter></CondProb>
<CondProb><Var>rock1</Var><Parent>rock0</Parent><Parameter>
<Entry><Instance>- -</Instance><ProbTable>identity</ProbTable></Entry></Parameter></CondProb>
</StateTransitionFunction>
<ObsFunction>
<CondProb><Var>sense</Var><Parent>act rock1</Parent><Parameter>
<Entry><Instance>go * -</Instance><ProbTable>1 0</ProbTable></Entry>
<Entry><Instance>check - -</Instance><ProbTable>0.9 0.1 0.2 0.8</ProbTable></Entry>
</Parameter></CondProb>
</ObsFunction>
<RewardFunction>
<Func><Var>r</Var><Parent>act</Parent><Parameter>
<Entry><Instance>*</Instance><ValueTable>-1</ValueTable></Entry></Parameter></Func>
</RewardFunction>
</pomdpx>
)";

TEST(Pomdpx, FullyObservedVariableIsPartOfTheObservation) {
  const LoadedModel loaded = load(kMomdp);
  const TabularModel& m = loaded.model;
  EXPECT_THAT(loaded.warnings, IsEmpty());
  EXPECT_THAT(m.state_names(), ElementsAre("l_good", "l_bad", "r_good", "r_bad"));
  EXPECT_THAT(m.observation_names(), ElementsAre("yes_l", "yes_r", "no_l", "no_r"));
  const Action go{0}, check{1};
  // The agent sees the next pos whatever the sensor says.
  EXPECT_THAT(m.observation_row(check, State{3}), ElementsAre(Outcome{1, 0.2}, Outcome{3, 0.8}));
  EXPECT_THAT(m.observation_row(check, State{0}), ElementsAre(Outcome{0, 0.9}, Outcome{2, 0.1}));
  EXPECT_THAT(m.observation_row(go, State{1}), ElementsAre(Outcome{0, 1.0}));
  EXPECT_THAT(m.observation_row(go, State{2}), ElementsAre(Outcome{1, 1.0}));
  EXPECT_THAT(m.transition_row(State{1}, go), ElementsAre(Outcome{3, 1.0}));
  EXPECT_THAT(std::vector<double>(m.start_belief().begin(), m.start_belief().end()),
              ElementsAre(0.5, 0.5, 0.0, 0.0));
}

TEST(Pomdpx, WarnsWhenAFullyObservedVariableStartsUncertain) {
  const std::string text =
      edit(std::string(kMomdp), "<Instance>l</Instance><ProbTable>1</ProbTable>",
           "<Instance>-</Instance><ProbTable>0.5 0.5</ProbTable>");
  const LoadedModel loaded = load(text);
  ASSERT_EQ(loaded.warnings.size(), 1u);
  const auto [line, column] = locate(text, "<CondProb><Var>pos0");
  EXPECT_EQ(loaded.warnings[0].line, line);
  EXPECT_EQ(loaded.warnings[0].column, column);
  EXPECT_THAT(loaded.warnings[0].message, AllOf(HasSubstr("pos0"), HasSubstr("starts uncertain")));
}

TEST(Pomdpx, OnlyFullyObservedVariablesMakeTheObservation) {
  std::string text = edit(std::string(kMomdp), "<StateVar vnamePrev=\"rock0\" vnameCurr=\"rock1\">",
                          "<StateVar vnamePrev=\"rock0\" vnameCurr=\"rock1\" fullyObs=\"true\">");
  text = edit(text, "<ObsVar vname=\"sense\"><ValueEnum>yes no</ValueEnum></ObsVar>\n", "");
  text.erase(text.find("<ObsFunction>"),
             text.find("<RewardFunction>") - text.find("<ObsFunction>"));
  const TabularModel m = load(text).model;
  EXPECT_THAT(m.observation_names(), ElementsAre("l_good", "l_bad", "r_good", "r_bad"));
  for (std::uint32_t s = 0; s < 4; ++s) {
    EXPECT_THAT(m.observation_row(Action{0}, State{s}), ElementsAre(Outcome{s, 1.0}));
  }
}

TEST(Pomdpx, NextStateVariableMayDependOnAnotherNextValue) {
  // y1 copies the next x (a parent of the current slice), so move from a_s0 (x -> a .1, b .9)
  // lands on a_s0 and b_s1.
  Parts p;
  p.transitions =
      edit(p.transitions,
           "<CondProb><Var>y1</Var><Parent>act y0</Parent><Parameter type=\"TBL\">\n"
           "  <Entry><Instance>* - -</Instance><ProbTable>identity</ProbTable></Entry>\n"
           "  <Entry><Instance>move s0 -</Instance><ProbTable>0 0.5 0.5</ProbTable></Entry>\n",
           "<CondProb><Var>y1</Var><Parent>x1</Parent><Parameter type=\"TBL\">\n"
           "  <Entry><Instance>a s0</Instance><ProbTable>1</ProbTable></Entry>\n"
           "  <Entry><Instance>b s1</Instance><ProbTable>1</ProbTable></Entry>\n");
  const TabularModel m = load(p.text()).model;
  EXPECT_THAT(m.transition_row(kAS2, kMove), ElementsAre(Outcome{0, 0.1}, Outcome{4, 0.9}));
  EXPECT_THAT(m.transition_row(kBS0, kStay), ElementsAre(Outcome{4, 1.0}));
}

TEST(Pomdpx, WarnsAndRenormalisesADistributionWithinTheTolerance) {
  Parts p;
  p.belief = edit(p.belief, "0.25 0.75", "0.25 0.750001");
  const std::string text = p.text();
  const LoadedModel loaded = load(text);
  ASSERT_EQ(loaded.warnings.size(), 1u);
  EXPECT_EQ(loaded.warnings[0].line, locate(text, "<CondProb><Var>x0").first);
  EXPECT_THAT(loaded.warnings[0].message, HasSubstr("renormalised"));
  EXPECT_NEAR(loaded.model.start_belief()[0], 0.25 / 1.000001 / 3.0, 1e-15);
}

// ---- the corpus against the .pomdp files ------------------------------------------------

/// Same sizes, discount, start, T, O and expected rewards, entry by entry by index.
void expect_same_numbers(const TabularModel& x, const TabularModel& p, double tolerance) {
  ASSERT_EQ(x.state_count(), p.state_count());
  ASSERT_EQ(x.action_count(), p.action_count());
  ASSERT_EQ(x.observation_count(), p.observation_count());
  EXPECT_DOUBLE_EQ(x.discount(), p.discount());
  for (std::size_t s = 0; s < x.state_count(); ++s) {
    EXPECT_NEAR(x.start_belief()[s], p.start_belief()[s], tolerance) << "start " << s;
  }
  for (std::uint32_t a = 0; a < x.action_count(); ++a) {
    for (std::uint32_t s = 0; s < x.state_count(); ++s) {
      const State state{s};
      const Action action{a};
      const auto xt = x.transition_row(state, action);
      const auto pt = p.transition_row(state, action);
      ASSERT_EQ(xt.size(), pt.size()) << "T row a" << a << " s" << s;
      for (std::size_t k = 0; k < xt.size(); ++k) {
        EXPECT_EQ(xt[k].index, pt[k].index);
        EXPECT_NEAR(xt[k].probability, pt[k].probability, tolerance);
      }
      const auto xo = x.observation_row(action, state);
      const auto po = p.observation_row(action, state);
      ASSERT_EQ(xo.size(), po.size()) << "O row a" << a << " s'" << s;
      for (std::size_t k = 0; k < xo.size(); ++k) {
        EXPECT_EQ(xo[k].index, po[k].index);
        EXPECT_NEAR(xo[k].probability, po[k].probability, tolerance);
      }
      EXPECT_NEAR(x.expected_reward(state, action), p.expected_reward(state, action), tolerance)
          << "R a" << a << " s" << s;
    }
  }
}

TEST(Pomdpx, TigerMatchesTigerPomdp) {
  const LoadedModel x = read_model_file(data("pomdpx/Tiger.pomdpx"));
  const LoadedModel p = read_model_file(data("pomdp/Tiger.pomdp"));
  EXPECT_THAT(x.warnings, IsEmpty());
  expect_same_numbers(x.model, p.model, 0.0);
  // The names agree too, so the two are the same model, table for table.
  EXPECT_THAT(x.model.state_names(), ElementsAre("tiger-left", "tiger-right"));
  EXPECT_EQ(x.model, p.model);
  // tiger.95.POMDP is the same problem.
  expect_same_numbers(x.model, read_model_file(data("pomdp/tiger.95.POMDP")).model, 0.0);
}

TEST(Pomdpx, HallwayMatchesHallwayPomdp) {
  // The orderings agree (s<i> is state i), so the comparison is by index. The files pay the
  // goal reward differently: hallway.POMDP pays 1 on entering a goal state (56-59), whatever the
  // action, while Hallway.pomdpx pays R(a1, s) = the probability that a1 enters one, only at
  // the four states next to the goal. The expected rewards R(s, a) agree, so the two are the
  // same decision problem, but R(s, a, s', o) does not.
  const LoadedModel x = read_model_file(data("pomdpx/Hallway.pomdpx"));
  const LoadedModel p = read_model_file(data("pomdp/hallway.POMDP"));
  expect_same_numbers(x.model, p.model, 1e-12);
  const State near_goal{34}, goal{58};
  const Action forward{1};
  EXPECT_DOUBLE_EQ(x.model.expected_reward(near_goal, forward), 0.8);
  EXPECT_FALSE(x.model.reward_depends_on_outcome(near_goal, forward));
  EXPECT_TRUE(p.model.reward_depends_on_outcome(near_goal, forward));
  EXPECT_DOUBLE_EQ(p.model.reward(near_goal, forward, goal, Observation{20}), 1.0);
  EXPECT_DOUBLE_EQ(x.model.reward(near_goal, forward, goal, Observation{20}), 0.8);
}

// ---- errors ----------------------------------------------------------------------------

TEST(PomdpxErrors, MalformedXml) {
  const std::string text = edit(two_vars(), "<Discount>0.9</Discount>", "<Discount>0.9</Discont>");
  EXPECT_TRUE(fails_at(text, "Discont>", AllOf(HasSubstr("malformed XML"), HasSubstr("mismatch"))));
  EXPECT_TRUE(fails_at("<pomdpx>\n<Variable a=1>\n", "1>", HasSubstr("malformed XML")));
  EXPECT_TRUE(fails_at("", "", HasSubstr("malformed XML")));
}

TEST(PomdpxErrors, WrongRootAndMissingSections) {
  EXPECT_TRUE(fails_at("<?xml version=\"1.0\"?>\n<pomdp></pomdp>", "<pomdp>",
                       HasSubstr("expected <pomdpx>")));
  Parts p;
  p.head = edit(p.head, "<Discount>0.9</Discount>\n", "");
  EXPECT_TRUE(fails_at(p.text(), "<pomdpx", HasSubstr("missing <Discount>")));
  p = Parts();
  p.transitions.clear();
  EXPECT_TRUE(fails_at(p.text(), "<pomdpx", HasSubstr("missing <StateTransitionFunction>")));
  p = Parts();
  p.belief.clear();
  EXPECT_TRUE(fails_at(p.text(), "<pomdpx", HasSubstr("missing <InitialStateBelief>")));
  p = Parts();
  p.observations.clear();
  EXPECT_TRUE(fails_at(p.text(), "<pomdpx", HasSubstr("missing <ObsFunction>")));
  p = Parts();
  p.rewards.clear();
  EXPECT_TRUE(fails_at(p.text(), "<pomdpx", HasSubstr("missing <RewardFunction>")));
  // A section without the table of one of its variables.
  p = Parts();
  p.transitions = p.transitions.substr(0, p.transitions.find("<CondProb><Var>y1")) +
                  "</StateTransitionFunction>\n";
  EXPECT_TRUE(fails_at(p.text(), "<StateTransitionFunction>",
                       AllOf(HasSubstr("missing <CondProb> for y1"))));
  // And one with two.
  p = Parts();
  p.observations = edit(p.observations, "</ObsFunction>",
                        "<CondProb><Var>o</Var><Parent>null</Parent><Parameter><Entry>"
                        "<Instance>-</Instance><ProbTable>uniform</ProbTable></Entry></Parameter>"
                        "</CondProb>\n</ObsFunction>");
  EXPECT_TRUE(fails_at(p.text(), "<CondProb><Var>o</Var><Parent>null",
                       HasSubstr("a second <CondProb> for o")));
}

TEST(PomdpxErrors, Discount) {
  for (const std::string bad : {"1.5", "0", "-0.1", "abc", "0.9 0.8", "nan"}) {
    const std::string text = edit(two_vars(), "<Discount>0.9<", "<Discount>" + bad + "<");
    EXPECT_TRUE(fails_at(text, "<Discount>", HasSubstr("(0, 1]"))) << bad;
  }
}

TEST(PomdpxErrors, Variables) {
  const std::string text = two_vars();
  EXPECT_TRUE(fails_at(edit(text, "<ObsVar vname=\"o\">", "<ObsVar vname=\"x0\">"), "<ObsVar",
                       HasSubstr("'x0' is declared twice")));
  EXPECT_TRUE(fails_at(edit(text, "<RewardVar vname=\"r\"/>", "<Reward vname=\"r\"/>"), "<Reward ",
                       HasSubstr("unknown element <Reward>")));
  EXPECT_TRUE(fails_at(edit(text, "<NumValues>3</NumValues>", "<NumValues>0</NumValues>"),
                       "<NumValues>", HasSubstr("at least 1")));
  EXPECT_TRUE(fails_at(edit(text, "<ValueEnum>a b</ValueEnum>", "<ValueEnum>a b a</ValueEnum>"),
                       "<ValueEnum>a b", HasSubstr("lists 'a' twice")));
  EXPECT_TRUE(fails_at(edit(text, " vnameCurr=\"x1\"", ""), "<StateVar vnamePrev=\"x0\"",
                       HasSubstr("needs the attribute vnameCurr")));
  EXPECT_TRUE(fails_at(edit(text, "fullyObs=\"false\"", "fullyObs=\"maybe\""),
                       "<StateVar vnamePrev=\"x0\"", HasSubstr("fullyObs must be true or false")));
}

TEST(PomdpxErrors, UnknownVariableNames) {
  const std::string text = two_vars();
  EXPECT_TRUE(fails_at(edit(text, "<Parent>act x0</Parent>", "<Parent>act z0</Parent>"),
                       "<Parent>act z0", HasSubstr("unknown variable 'z0' in <Parent>")));
  EXPECT_TRUE(fails_at(edit(text, "<Var>x1</Var>", "<Var>q1</Var>"), "<Var>q1",
                       HasSubstr("unknown variable 'q1' in <Var>")));
  // A transition gives the next value's name.
  EXPECT_TRUE(fails_at(
      edit(text, "<Var>x1</Var><Parent>act x0</Parent>", "<Var>x0</Var><Parent>act x0</Parent>"),
      "<Var>x0</Var><Parent>act", HasSubstr("vnameCurr")));
  // An observation cannot depend on the state before the step.
  EXPECT_TRUE(
      fails_at(edit(text, "<Var>o</Var><Parent>x1</Parent>", "<Var>o</Var><Parent>x0</Parent>"),
               "<Parent>x0</Parent>", HasSubstr("after the step")));
  EXPECT_TRUE(fails_at(edit(text, "<Parent>act x0</Parent>", "<Parent>act x0 act</Parent>"),
                       "<Parent>act x0 act", HasSubstr("lists 'act' twice")));
}

TEST(PomdpxErrors, InstanceValues) {
  const std::string text = two_vars();
  EXPECT_TRUE(fails_at(edit(text, "<Instance>move - -</Instance>", "<Instance>move c -</Instance>"),
                       "<Instance>move c",
                       AllOf(HasSubstr("'c' is not a value of x0"), HasSubstr("a, b"))));
  EXPECT_TRUE(
      fails_at(edit(text, "<Instance>move s0 -</Instance>", "<Instance>move s3 -</Instance>"),
               "<Instance>move s3", HasSubstr("'s3' is not a value of y0")));
  EXPECT_TRUE(fails_at(edit(text, "<Instance>stay - -</Instance>", "<Instance>stay -</Instance>"),
                       "<Instance>stay -<",
                       HasSubstr("has 2 values for the 3 variables (act x0 x1)")));
}

TEST(PomdpxErrors, TableSizesAndNumbers) {
  const std::string text = two_vars();
  const std::string_view numbers = "0.1 0.9 0.8 0.2";
  const auto with = [&](std::string_view replacement) { return edit(text, numbers, replacement); };
  EXPECT_TRUE(fails_at(with("0.1 0.9 0.8"), "<ProbTable>0.1 0.9 0.8<",
                       HasSubstr("has 3 numbers, expected 4 (one per value of x0 (2) x x1 (2))")));
  EXPECT_TRUE(fails_at(with("0.1 0.9 1.5 -0.5"), "<ProbTable>0.1 0.9 1.5",
                       HasSubstr("number 3 ('1.5') is not a probability in [0, 1]")));
  EXPECT_TRUE(fails_at(with("0.1 0.9 0.8 -0.2"), "<ProbTable>0.1 0.9 0.8 -0.2",
                       HasSubstr("number 4 ('-0.2') is not a probability")));
  EXPECT_TRUE(fails_at(with("nan 0.9 0.8 0.2"), "<ProbTable>nan",
                       HasSubstr("number 1 ('nan') is not a finite number")));
  EXPECT_TRUE(fails_at(with("0.1 0.9 inf 0.2"), "<ProbTable>0.1 0.9 inf",
                       HasSubstr("('inf') is not a finite number")));
  EXPECT_TRUE(fails_at(with("0.1 0.9 0.8 x"), "<ProbTable>0.1 0.9 0.8 x",
                       HasSubstr("number 4 ('x') is not a number")));
  EXPECT_TRUE(fails_at(with("0.1 0.9 0.8 uniform"), "<ProbTable>0.1 0.9 0.8 uniform",
                       HasSubstr("a keyword must be the table's only word")));
  EXPECT_TRUE(fails_at(edit(text, "<ValueTable>0 -1<", "<ValueTable>0 nan<"), "<ValueTable>0 nan",
                       HasSubstr("('nan') is not a finite number")));
  EXPECT_TRUE(fails_at(edit(text, "<ValueTable>10<", "<ValueTable>uniform<"), "<ValueTable>uniform",
                       HasSubstr("<ValueTable> holds numbers")));
  EXPECT_TRUE(fails_at(edit(text, "<Instance>stay - -</Instance><ProbTable>identity",
                            "<Instance>stay a -</Instance><ProbTable>identity"),
                       "<ProbTable>identity", HasSubstr("'identity' needs '-' for the child")));
}

TEST(PomdpxErrors, DistributionsThatDoNotSumToOne) {
  const std::string text = two_vars();
  EXPECT_TRUE(fails_at(edit(text, "0.1 0.9 0.8 0.2", "0.1 0.8 0.8 0.2"),
                       "<Entry><Instance>move - -",
                       AllOf(HasSubstr("P(x1 | act=move, x0=a) sums to 0.9"), HasSubstr("not 1"))));
  EXPECT_TRUE(fails_at(edit(text, "0.25 0.75", "0.25 0.7"),
                       "<Entry><Instance>-</Instance><ProbTable>0.25",
                       HasSubstr("P(x0) sums to 0.95")));
  // A distribution no entry sets is reported at its table.
  EXPECT_TRUE(fails_at(
      edit(text, "<Entry><Instance>* - -</Instance><ProbTable>identity</ProbTable></Entry>\n", ""),
      "<CondProb><Var>y1",
      AllOf(HasSubstr("P(y1 | act=stay, y0=s0) sums to 0"), HasSubstr("no <Entry> sets it"))));
}

TEST(PomdpxErrors, OnlyTablesAreRead) {
  const std::string text =
      edit(two_vars(), "<Var>x1</Var><Parent>act x0</Parent><Parameter type=\"TBL\">",
           "<Var>x1</Var><Parent>act x0</Parent><Parameter type=\"DD\">");
  EXPECT_TRUE(fails_at(text, "<Parameter type=\"DD\">",
                       AllOf(HasSubstr("type=\"DD\""), HasSubstr("only type=\"TBL\""))));
}

TEST(PomdpxErrors, CyclicNextStateDependencies) {
  Parts p;
  p.transitions = edit(p.transitions, "<Var>x1</Var><Parent>act x0</Parent>",
                       "<Var>x1</Var><Parent>act x0 y1</Parent>");
  p.transitions =
      edit(p.transitions, "<Instance>stay - -</Instance>", "<Instance>stay - * -</Instance>");
  p.transitions =
      edit(p.transitions, "<Instance>move - -</Instance>", "<Instance>move - * -</Instance>");
  p.transitions = edit(p.transitions, "<Var>y1</Var><Parent>act y0</Parent>",
                       "<Var>y1</Var><Parent>act y0 x1</Parent>");
  p.transitions = edit(p.transitions, "<Instance>* - -</Instance>", "<Instance>* - * -</Instance>");
  p.transitions =
      edit(p.transitions, "<Instance>move s0 -</Instance>", "<Instance>move s0 * -</Instance>");
  EXPECT_TRUE(fails_at(p.text(), "<CondProb><Var>x1", HasSubstr("in a cycle: x1 <- y1 <- x1")));
}

TEST(PomdpxErrors, ModelErrorsAreLocated) {
  // Names that collide only once joined: (a_b, c) and (a, b_c) are both "a_b_c". The model
  // rejects them; the reader reports it at <Variable>.
  Parts p;
  p.variables = edit(p.variables, "<ValueEnum>a b</ValueEnum>", "<ValueEnum>a_b a</ValueEnum>");
  p.variables = edit(p.variables, "<NumValues>3</NumValues>", "<ValueEnum>c b_c s2</ValueEnum>");
  p.transitions =
      edit(p.transitions, "<Instance>move s0 -</Instance>", "<Instance>move c -</Instance>");
  p.rewards = edit(p.rewards, "<Instance>b *</Instance>", "<Instance>a *</Instance>");
  p.observations = edit(p.observations, "<Instance>a -</Instance>", "<Instance>a_b -</Instance>");
  p.observations = edit(p.observations, "<Instance>b *</Instance>", "<Instance>a *</Instance>");
  EXPECT_TRUE(fails_at(p.text(), "<Variable>", HasSubstr("share the name 'a_b_c'")));
}

TEST(PomdpxErrors, StateSpaceLimitIsCheckedBeforeAllocating) {
  ReadOptions options;
  options.limits.max_states = 5;
  EXPECT_TRUE(fails_at(two_vars(), "<Variable>",
                       AllOf(HasSubstr("state space has 6 elements (x1: 2 x y1: 3)"),
                             HasSubstr("the limit of 5 (ReadLimits::max_states)")),
                       options));
  // 1000^10 states cannot be allocated, so failing quickly shows the check comes first; the
  // product does not fit in 64 bits either.
  std::string text = "<pomdpx>\n<Discount>0.9</Discount>\n<Variable>\n";
  for (int i = 0; i < 10; ++i) {
    const std::string k = std::to_string(i);
    text += "<StateVar vnamePrev=\"p" + k + "\" vnameCurr=\"c" + k +
            "\"><NumValues>1000</NumValues></StateVar>\n";
  }
  text +=
      "<ActionVar vname=\"a\"><NumValues>2</NumValues></ActionVar>\n<RewardVar "
      "vname=\"r\"/>\n</Variable>\n</pomdpx>\n";
  EXPECT_TRUE(fails_at(
      text, "<Variable>",
      AllOf(HasSubstr("more than 18446744073709551615 elements"), HasSubstr("c0: 1000 x c1: 1000"),
            HasSubstr("the limit of 16777216 (ReadLimits::max_states)"))));
  // One variable alone above the limit fails before its value names are made.
  options.limits.max_states = 2;
  EXPECT_TRUE(fails_at(
      two_vars(), "<NumValues>3",
      HasSubstr("y1' has 3 values, more than the limit of 2 (ReadLimits::max_states)"), options));
}

TEST(PomdpxErrors, RowAndEntryLimits) {
  ReadOptions options;
  options.limits.max_rows = 10;
  EXPECT_TRUE(fails_at(
      two_vars(), "<Variable>",
      AllOf(HasSubstr("|A| x |S| = 2 x 6"), HasSubstr("limit of 10 (ReadLimits::max_rows)")),
      options));
  options = ReadOptions();
  // The dense tables hold 2 + 3 + 8 + 18 entries by y1's; 20 is too few.
  options.limits.max_entries = 20;
  EXPECT_TRUE(
      fails_at(two_vars(), "<CondProb><Var>y1", HasSubstr("ReadLimits::max_entries"), options));
}

}  // namespace
}  // namespace abt::pomdp_file
