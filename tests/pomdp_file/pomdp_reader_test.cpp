// The .pomdp reader (abt::pomdp_file::parse_pomdp) on hand-written snippets:
// one for each form and edge case of the grammar in docs/POMDP_FILES.md,
// and every error with the line and column of the token that is wrong.
//
// Most snippets are a body appended to a fixed five-line preamble (see
// `pomdp3`), so their first line is line 6 of the text the reader sees.
// Columns count from 1.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <exception>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "abt/pomdp_file/read.hpp"
#include "abt/pomdp_file/tabular_model.hpp"

namespace abt::pomdp_file {
namespace {

using ::testing::AllOf;
using ::testing::AnyOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr std::string_view kSource = "snippet.pomdp";

LoadedModel load(std::string_view text) { return parse_pomdp(text, kSource); }

/// Lines 1-5 of most snippets: three named states, two actions, two
/// observations. The body given is appended, so it starts on line 6.
std::string pomdp3(std::string_view body) {
  std::string text =
      "discount: 0.9\n"
      "values: reward\n"
      "states: s0 s1 s2\n"
      "actions: a0 a1\n"
      "observations: o0 o1\n";
  text += body;
  return text;
}

/// The same preamble, then `start` on line 6, then complete T and O tables
/// on lines 7 and 8.
std::string with_start(std::string_view start) {
  std::string body(start);
  body += "\nT: * identity\nO: * uniform\n";
  return pomdp3(body);
}

/// The ParseError that parsing `text` throws, if it throws one.
std::optional<ParseError> error_of(std::string_view text) {
  try {
    load(text);
  } catch (const ParseError& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw an exception that is not a ParseError: " << e.what();
    return std::nullopt;
  }
  ADD_FAILURE() << "parsed without an error";
  return std::nullopt;
}

/// Whether parsing `text` throws a ParseError located at (line, column) in
/// kSource whose message() matches `message`.
::testing::AssertionResult fails_at(std::string_view text, std::size_t line, std::size_t column,
                                    const ::testing::Matcher<const std::string&>& message) {
  try {
    load(text);
  } catch (const ParseError& e) {
    if (e.file() == kSource && e.line() == line && e.column() == column &&
        message.Matches(e.message())) {
      return ::testing::AssertionSuccess();
    }
    std::ostringstream want;
    message.DescribeTo(&want);
    return ::testing::AssertionFailure()
           << "got \"" << e.what() << "\"; want " << kSource << ":" << line << ":" << column
           << ": and a message that " << want.str();
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure()
           << "threw an exception that is not a ParseError: " << e.what();
  }
  return ::testing::AssertionFailure() << "parsed without an error";
}

/// T(. | s, a) as a dense row.
std::vector<double> t_row(const TabularModel& m, std::uint32_t a, std::uint32_t s) {
  std::vector<double> row;
  for (std::uint32_t next = 0; next < m.state_count(); ++next) {
    row.push_back(m.transition_probability(State{s}, Action{a}, State{next}));
  }
  return row;
}

/// O(. | s', a) as a dense row.
std::vector<double> o_row(const TabularModel& m, std::uint32_t a, std::uint32_t next) {
  std::vector<double> row;
  for (std::uint32_t o = 0; o < m.observation_count(); ++o) {
    row.push_back(m.observation_probability(Action{a}, State{next}, Observation{o}));
  }
  return row;
}

std::vector<double> start_of(const TabularModel& m) {
  const std::span<const double> b = m.start_belief();
  return {b.begin(), b.end()};
}

std::vector<std::string> list(std::span<const std::string> names) {
  return {names.begin(), names.end()};
}

double expected(const TabularModel& m, std::uint32_t s, std::uint32_t a) {
  return m.expected_reward(State{s}, Action{a});
}

double reward(const TabularModel& m, std::uint32_t s, std::uint32_t a, std::uint32_t next,
              std::uint32_t o) {
  return m.reward(State{s}, Action{a}, State{next}, Observation{o});
}

/// Equal to `want` entry by entry within 1e-12.
::testing::Matcher<const std::vector<double>&> near(std::vector<double> want) {
  return ::testing::Pointwise(::testing::DoubleNear(1e-12), want);
}

constexpr double kThird = 1.0 / 3.0;

// ---- 1. Lexical level ------------------------------------------------------------

TEST(PomdpReaderLexical, CommentsAnywhere) {
  const LoadedModel r = load(
      R"(# A first comment, with reserved words and bad characters: start T O R , ; = .5
discount: 0.9 # after a value
values: # between a keyword and its value
reward
states: s0 # inside a name list
s1
actions: a0
observations: o0 o1
T: a0 # between the parts of a spec
: s0
1.0 # inside a row
0.0
T: a0 : s1 0 1
O: a0
0.25 # inside a matrix
0.75
# a line of its own inside a matrix
0.5 0.5
R: a0 : s0 : * : * 2.5#no space before the comment
R: a0 : s1 : * : * -1 # the last line has no newline)");
  const TabularModel& m = r.model;
  EXPECT_THAT(list(m.state_names()), ElementsAre("s0", "s1"));
  EXPECT_THAT(list(m.action_names()), ElementsAre("a0"));
  EXPECT_THAT(list(m.observation_names()), ElementsAre("o0", "o1"));
  EXPECT_DOUBLE_EQ(m.discount(), 0.9);
  EXPECT_THAT(t_row(m, 0, 0), near({1, 0}));
  EXPECT_THAT(t_row(m, 0, 1), near({0, 1}));
  EXPECT_THAT(o_row(m, 0, 0), near({0.25, 0.75}));
  EXPECT_THAT(o_row(m, 0, 1), near({0.5, 0.5}));
  EXPECT_DOUBLE_EQ(expected(m, 0, 0), 2.5);
  EXPECT_DOUBLE_EQ(expected(m, 1, 0), -1.0);
  EXPECT_TRUE(r.warnings.empty());
}

TEST(PomdpReaderLexical, CarriageReturnsAreWhitespace) {
  const LoadedModel r = load(
      "discount: 0.9\r\nvalues: reward\r\nstates: s0 s1\r\nactions: a0\r\n"
      "observations: o0 o1\r\n# a comment\r\nT: a0\r\n0 1\r\n1 0\r\nO: a0 uniform\r\n"
      "R: a0 : s1 : * : * 1.5\r\n");
  EXPECT_EQ(r.model.state_count(), 2u);
  EXPECT_EQ(r.model.observation_count(), 2u);
  EXPECT_THAT(list(r.model.state_names()), ElementsAre("s0", "s1"));
  EXPECT_THAT(t_row(r.model, 0, 0), near({0, 1}));
  EXPECT_THAT(t_row(r.model, 0, 1), near({1, 0}));
  EXPECT_DOUBLE_EQ(expected(r.model, 1, 0), 1.5);
  // A CR is not a line break: the error is on line 3, where the file's
  // editor shows it.
  EXPECT_TRUE(fails_at("discount: 0.9\r\nvalues: reward\r\nstates: s0 s0\r\n", 3, 12,
                       HasSubstr("declared twice")));
}

TEST(PomdpReaderLexical, NumberForms) {
  // `1.` and integers as probabilities, exponents with and without a sign
  // or a fraction, in either case.
  const LoadedModel r = load(
      R"(discount: 9.5e-1
values: reward
states: s0 s1 s2
actions: a0
observations: o0 o1
start: 1. 0 0
T: a0 : s0 1.0e-3 0.999 0
T: a0 : s1 0 1 0
T: a0 : s2 0 0 1.
O: a0 : * 5e-1 0.5E0
R: a0 : s0 : * : * 3e2
R: a0 : s1 : * : * -2E5
R: a0 : s2 : * : * 1.5e+1
)");
  const TabularModel& m = r.model;
  EXPECT_DOUBLE_EQ(m.discount(), 0.95);
  EXPECT_THAT(start_of(m), near({1, 0, 0}));
  EXPECT_THAT(t_row(m, 0, 0), near({0.001, 0.999, 0}));
  EXPECT_THAT(t_row(m, 0, 1), near({0, 1, 0}));
  EXPECT_THAT(t_row(m, 0, 2), near({0, 0, 1}));
  EXPECT_THAT(o_row(m, 0, 1), near({0.5, 0.5}));
  EXPECT_DOUBLE_EQ(expected(m, 0, 0), 300.0);
  EXPECT_DOUBLE_EQ(expected(m, 1, 0), -200000.0);
  EXPECT_DOUBLE_EQ(expected(m, 2, 0), 15.0);
}

TEST(PomdpReaderLexical, IdentifiersTakeDashesAndUnderscores) {
  // `a-1` is one name, not `a`, minus, 1; after `*` a `-` is a sign.
  const LoadedModel r = load(
      R"(discount: 0.9
values: reward
states: a a-1 s_2 S0_x-y
actions: go-left go_right
observations: o-1 o_2
T: * identity
O: * uniform
R: go-left : a-1 : * : * 7
R: go_right : S0_x-y : * : * -3
R: go_right : a : * : *-1
)");
  const TabularModel& m = r.model;
  EXPECT_THAT(list(m.state_names()), ElementsAre("a", "a-1", "s_2", "S0_x-y"));
  EXPECT_THAT(list(m.action_names()), ElementsAre("go-left", "go_right"));
  EXPECT_THAT(list(m.observation_names()), ElementsAre("o-1", "o_2"));
  EXPECT_DOUBLE_EQ(expected(m, 1, 0), 7.0);
  EXPECT_DOUBLE_EQ(expected(m, 0, 0), 0.0);
  EXPECT_DOUBLE_EQ(expected(m, 3, 1), -3.0);
  EXPECT_DOUBLE_EQ(expected(m, 0, 1), -1.0);
}

TEST(PomdpReaderLexical, ReservedWordsAreCaseSensitive) {
  const LoadedModel r = load(
      R"(discount: 0.9
values: reward
states: t Reset Start UNIFORM startup
actions: Identity rewards
observations: o r
T: * identity
O: * uniform
R: rewards : Reset : * : * 4
)");
  const TabularModel& m = r.model;
  EXPECT_THAT(list(m.state_names()), ElementsAre("t", "Reset", "Start", "UNIFORM", "startup"));
  EXPECT_THAT(list(m.action_names()), ElementsAre("Identity", "rewards"));
  EXPECT_THAT(list(m.observation_names()), ElementsAre("o", "r"));
  EXPECT_DOUBLE_EQ(expected(m, 1, 1), 4.0);
  EXPECT_DOUBLE_EQ(expected(m, 0, 1), 0.0);
}

TEST(PomdpReaderLexical, ReservedWordsAreNotNames) {
  EXPECT_TRUE(fails_at(R"(discount: 0.9
values: reward
states: start s1
actions: a0
observations: o0
)",
                       3, 9, HasSubstr("expected")));
  EXPECT_TRUE(fails_at(R"(discount: 0.9
values: reward
states: s0 s1
actions: T
observations: o0
)",
                       4, 10, HasSubstr("expected")));
  EXPECT_TRUE(fails_at(R"(discount: 0.9
values: reward
states: s0 s1
actions: a0
observations: O o1
)",
                       5, 15, HasSubstr("expected")));
}

TEST(PomdpReaderLexical, UnexpectedCharacters) {
  // A leading dot is not a number.
  EXPECT_TRUE(fails_at(pomdp3("T: a0 : s0 .5 .5 0\n"), 6, 12,
                       AllOf(HasSubstr("unexpected character"), HasSubstr("'.'"))));
  EXPECT_TRUE(fails_at(R"(discount: 0.9
values: reward
states: s0, s1
)",
                       3, 11, AllOf(HasSubstr("unexpected character"), HasSubstr("','"))));
  EXPECT_TRUE(fails_at("discount: 0.9;\nvalues: reward\n", 1, 14,
                       AllOf(HasSubstr("unexpected character"), HasSubstr("';'"))));
  EXPECT_TRUE(fails_at("discount: 0.9\nvalues= reward\n", 2, 7,
                       AllOf(HasSubstr("unexpected character"), HasSubstr("'='"))));
  // A name cannot start with '_'.
  EXPECT_TRUE(fails_at("discount: 0.9\nvalues: reward\nstates: _s s1\n", 3, 9,
                       AllOf(HasSubstr("unexpected character"), HasSubstr("'_'"))));
}

TEST(PomdpReaderLexical, ProbabilitiesHaveNoSign) {
  EXPECT_TRUE(fails_at(pomdp3("start: +1 0 0\n"), 6, 8, HasSubstr("probabilities have no sign")));
  EXPECT_TRUE(
      fails_at(pomdp3("T: a0 : s0 : s1 -0.0\n"), 6, 17, HasSubstr("probabilities have no sign")));
  EXPECT_TRUE(
      fails_at(pomdp3("O: a0 : s0 0.5 -0.5\n"), 6, 16, HasSubstr("probabilities have no sign")));
  EXPECT_TRUE(fails_at(pomdp3("T: a0\n1 0 0\n0 +1 0\n0 0 1\n"), 8, 3,
                       HasSubstr("probabilities have no sign")));
}

TEST(PomdpReaderLexical, SignedNumbersWhereTheGrammarHasANumber) {
  // The discount and rewards take a sign, which is a token of its own.
  const LoadedModel r = load(
      R"(discount: +0.9
values: reward
states: s0 s1
actions: a0
observations: o0 o1
T: a0 identity
O: a0 uniform
R: a0 : s0 : * : * +3
R: a0 : s1 : * : * - 2
)");
  EXPECT_DOUBLE_EQ(r.model.discount(), 0.9);
  EXPECT_DOUBLE_EQ(expected(r.model, 0, 0), 3.0);
  EXPECT_DOUBLE_EQ(expected(r.model, 1, 0), -2.0);
}

TEST(PomdpReaderLexical, ProbabilityAboveOne) {
  EXPECT_TRUE(fails_at(pomdp3("T: a0 : s0 : s1 1.5\n"), 6, 17, HasSubstr("not in [0, 1]")));
  // An integer above 1 too.
  EXPECT_TRUE(fails_at(pomdp3("T: a0 : s0 0 2 0\n"), 6, 14, HasSubstr("not in [0, 1]")));
  EXPECT_TRUE(fails_at(pomdp3("O: a0 : s0 : o0 1.25\n"), 6, 17, HasSubstr("not in [0, 1]")));
}

// ---- 2. Preamble -----------------------------------------------------------------

TEST(PomdpReaderPreamble, ItemsInAnyOrder) {
  const LoadedModel r = load(
      R"(observations: o0 o1 o2
values: reward
states: 2
actions: a0 a1 a2 a3
discount: 0.5
T: * identity
O: * uniform
)");
  const TabularModel& m = r.model;
  EXPECT_EQ(m.state_count(), 2u);
  EXPECT_EQ(m.action_count(), 4u);
  EXPECT_EQ(m.observation_count(), 3u);
  EXPECT_DOUBLE_EQ(m.discount(), 0.5);
  EXPECT_THAT(list(m.state_names()), ElementsAre("0", "1"));
  EXPECT_THAT(o_row(m, 3, 1), near({kThird, kThird, kThird}));
}

TEST(PomdpReaderPreamble, CountsNameElementsByIndex) {
  const LoadedModel r = load(
      R"(discount: 0.9
values: reward
states: 3
actions: 2
observations: 2
T: * identity
T: 1 : 2 : 2 0
T: 1 : 2 : 0 1.0
O: * uniform
R: 1 : 2 : * : * 6
)");
  const TabularModel& m = r.model;
  EXPECT_THAT(list(m.state_names()), ElementsAre("0", "1", "2"));
  EXPECT_THAT(list(m.action_names()), ElementsAre("0", "1"));
  EXPECT_THAT(list(m.observation_names()), ElementsAre("0", "1"));
  EXPECT_EQ(m.find_state("2"), State{2});
  EXPECT_THAT(t_row(m, 1, 2), near({1, 0, 0}));
  EXPECT_THAT(t_row(m, 0, 2), near({0, 0, 1}));
  EXPECT_DOUBLE_EQ(expected(m, 2, 1), 6.0);
  EXPECT_DOUBLE_EQ(expected(m, 2, 0), 0.0);
}

TEST(PomdpReaderPreamble, NamedElementsTakeTheirIndexToo) {
  const LoadedModel r = load(
      R"(discount: 0.9
values: reward
states: x y z
actions: go stay
observations: o p
T: stay identity
T: go : 0 0 1 0
T: 0 : y : z 1
T: go : y : 1 0
T: go : 2 uniform
O: * uniform
R: 1 : z : * : 1 5
)");
  const TabularModel& m = r.model;
  EXPECT_THAT(t_row(m, 0, 0), near({0, 1, 0}));
  EXPECT_THAT(t_row(m, 0, 1), near({0, 0, 1}));
  EXPECT_THAT(t_row(m, 0, 2), near({kThird, kThird, kThird}));
  EXPECT_THAT(t_row(m, 1, 1), near({0, 1, 0}));
  // Paid on observation 1 (p), which has probability 1/2.
  EXPECT_DOUBLE_EQ(expected(m, 2, 1), 2.5);
  EXPECT_DOUBLE_EQ(reward(m, 2, 1, 2, 1), 5.0);
  EXPECT_DOUBLE_EQ(reward(m, 2, 1, 2, 0), 0.0);
}

TEST(PomdpReaderPreamble, MixedCountsAndNames) {
  const LoadedModel r = load(
      R"(discount: 0.9
values: reward
states: 3
actions: north south
observations: 2
T: * identity
T: north : 0 0 1 0
O: * : * : 1 1
R: south : 2 : * : 1 -4
)");
  const TabularModel& m = r.model;
  EXPECT_THAT(list(m.state_names()), ElementsAre("0", "1", "2"));
  EXPECT_THAT(list(m.action_names()), ElementsAre("north", "south"));
  EXPECT_THAT(list(m.observation_names()), ElementsAre("0", "1"));
  EXPECT_THAT(t_row(m, 0, 0), near({0, 1, 0}));
  EXPECT_THAT(o_row(m, 1, 2), near({0, 1}));
  EXPECT_DOUBLE_EQ(expected(m, 2, 1), -4.0);
}

TEST(PomdpReaderPreamble, NameListsRunOverLines) {
  const LoadedModel r = load(
      "discount: 0.9\nvalues: reward\nstates:\n\ts0   # the first\n\ts1\n\n\ts2\nactions:\n"
      "# a comment line in the list\n  a0 a1\nobservations: o0\n\to1\nT: * identity\n"
      "O: * uniform\n");
  EXPECT_THAT(list(r.model.state_names()), ElementsAre("s0", "s1", "s2"));
  EXPECT_THAT(list(r.model.action_names()), ElementsAre("a0", "a1"));
  EXPECT_THAT(list(r.model.observation_names()), ElementsAre("o0", "o1"));
}

TEST(PomdpReaderPreamble, ListsHaveSeparateNames) {
  // A name may be a state, an action and an observation at once; the
  // position in a spec says which.
  const LoadedModel r = load(
      R"(discount: 0.9
values: reward
states: left right
actions: left listen
observations: left right
T: * identity
O: left uniform
O: listen
1 0
0 1
R: left : right : right : right 3
)");
  const TabularModel& m = r.model;
  EXPECT_EQ(m.find_state("left"), State{0});
  EXPECT_EQ(m.find_action("left"), Action{0});
  EXPECT_EQ(m.find_observation("right"), Observation{1});
  EXPECT_THAT(o_row(m, 1, 1), near({0, 1}));
  EXPECT_DOUBLE_EQ(expected(m, 1, 0), 1.5);
  EXPECT_DOUBLE_EQ(reward(m, 1, 0, 1, 1), 3.0);
}

TEST(PomdpReaderPreamble, IntegerDiscountOfOne) {
  const LoadedModel r = load(
      "discount: 1\nvalues: reward\nstates: 1\nactions: 1\n"
      "observations: 1\nT: * identity\nO: * uniform\n");
  EXPECT_DOUBLE_EQ(r.model.discount(), 1.0);
}

TEST(PomdpReaderPreamble, DiscountOutOfRange) {
  constexpr std::string_view rest = "values: reward\nstates: 2\nactions: 1\nobservations: 1\n";
  EXPECT_TRUE(fails_at("discount: 1.5\n" + std::string(rest), 1, 11, HasSubstr("discount")));
  // The sign is where the number starts.
  EXPECT_TRUE(fails_at("discount: -0.5\n" + std::string(rest), 1, 11, HasSubstr("discount")));
  // Legal in the format, but the solver needs (0, 1].
  EXPECT_TRUE(fails_at("discount: 0\n" + std::string(rest), 1, 11, HasSubstr("discount")));
  EXPECT_TRUE(fails_at("discount: 0.0\n" + std::string(rest), 1, 11, HasSubstr("discount")));
}

TEST(PomdpReaderPreamble, ValuesAreRewardOrCost) {
  EXPECT_TRUE(fails_at(R"(discount: 0.9
values: rewards
states: 2
actions: 1
observations: 1
)",
                       2, 9, HasSubstr("expected 'reward' or 'cost'")));
}

TEST(PomdpReaderPreamble, MissingItems) {
  // Noticed where the preamble ends: at the first spec, or the end of the
  // file (line 5, column 1, after the last newline).
  EXPECT_TRUE(fails_at(R"(values: reward
states: 2
actions: 2
observations: 2
T: * identity
O: * uniform
)",
                       5, 1, HasSubstr("no discount:")));
  EXPECT_TRUE(fails_at("values: reward\nstates: 2\nactions: 2\nobservations: 2\n", 5, 1,
                       HasSubstr("no discount:")));
  EXPECT_TRUE(fails_at("", 1, 1, HasSubstr("no discount:")));
  EXPECT_TRUE(fails_at(R"(discount: 0.9
states: 2
actions: 2
observations: 2
T: * identity
O: * uniform
)",
                       5, 1, HasSubstr("no values:")));
  EXPECT_TRUE(fails_at(R"(discount: 0.9
values: reward
actions: 2
observations: 2
T: * identity
O: * uniform
)",
                       5, 1, HasSubstr("no states:")));
  EXPECT_TRUE(fails_at(R"(discount: 0.9
values: reward
states: 2
observations: 2
T: * identity
O: * uniform
)",
                       5, 1, HasSubstr("no actions:")));
}

TEST(PomdpReaderPreamble, CountBelowOne) {
  EXPECT_TRUE(
      fails_at("discount: 0.9\nvalues: reward\nstates: 0\nactions: 1\n", 3, 9, HasSubstr("state")));
  EXPECT_TRUE(fails_at("discount: 0.9\nvalues: reward\nstates: 1\nactions: 0\n", 4, 10,
                       HasSubstr("action")));
}

TEST(PomdpReaderPreamble, NameDeclaredTwice) {
  EXPECT_TRUE(fails_at("discount: 0.9\nvalues: reward\nstates: s0 s1 s0\n", 3, 15,
                       HasSubstr("declared twice")));
  EXPECT_TRUE(fails_at("discount: 0.9\nvalues: reward\nstates: 2\nactions: a0 a0\n", 4, 13,
                       HasSubstr("declared twice")));
  EXPECT_TRUE(
      fails_at("discount: 0.9\nvalues: reward\nstates: 2\nactions: 2\n"
               "observations: o0 o1 o1\n",
               5, 21, HasSubstr("declared twice")));
}

TEST(PomdpReaderPreamble, ItemGivenTwice) {
  EXPECT_TRUE(
      fails_at("discount: 0.9\nvalues: reward\ndiscount: 0.95\n", 3, 1, HasSubstr("given twice")));
  EXPECT_TRUE(fails_at(R"(discount: 0.9
values: reward
states: 2
states: s0 s1
)",
                       4, 1, HasSubstr("given twice")));
  EXPECT_TRUE(fails_at(R"(discount: 0.9
values: reward
states: 2
actions: 2
observations: 2
values: cost
)",
                       6, 1, HasSubstr("given twice")));
}

TEST(PomdpReaderPreamble, PreambleComesFirst) {
  EXPECT_TRUE(fails_at(R"(discount: 0.9
values: reward
states: 2
actions: 2
start: uniform
observations: 2
)",
                       6, 1, HasSubstr("must come before")));
  EXPECT_TRUE(fails_at(R"(discount: 0.9
values: reward
states: 2
actions: 2
observations: 2
T: * identity
discount: 0.9
)",
                       7, 1, HasSubstr("must come before")));
  // An MDP: observations may not follow its T.
  EXPECT_TRUE(fails_at(R"(discount: 0.9
values: reward
states: 2
actions: 2
T: * identity
observations: 2
)",
                       6, 1, HasSubstr("must come before")));
}

TEST(PomdpReaderPreamble, UnknownNamesAndIndicesOutOfRange) {
  EXPECT_TRUE(fails_at(pomdp3("T: jump : s0 : s1 1\n"), 6, 4, HasSubstr("unknown action 'jump'")));
  EXPECT_TRUE(fails_at(pomdp3("T: a0 : foo : s1 1\n"), 6, 9, HasSubstr("unknown state 'foo'")));
  EXPECT_TRUE(
      fails_at(pomdp3("O: a0 : s1 : ping 1\n"), 6, 14, HasSubstr("unknown observation 'ping'")));
  EXPECT_TRUE(fails_at(pomdp3("T: a0 : s0 : 5 1\n"), 6, 14, HasSubstr("state 5 is out of range")));
  EXPECT_TRUE(fails_at(pomdp3("T: 2 : s0 : s0 1\n"), 6, 4, HasSubstr("action 2 is out of range")));
  EXPECT_TRUE(
      fails_at(pomdp3("O: a0 : s0 : 2 1\n"), 6, 14, HasSubstr("observation 2 is out of range")));
  // Three named states: index 3 is one too many.
  EXPECT_TRUE(
      fails_at(pomdp3("R: a0 : 3 : * : * 1\n"), 6, 9, HasSubstr("state 3 is out of range")));
  // A name of another list is not a state.
  EXPECT_TRUE(fails_at(pomdp3("T: a0 : o0 : s1 1\n"), 6, 9, HasSubstr("unknown state 'o0'")));
}

// ---- 3. Start belief -------------------------------------------------------------

struct StartCase {
  std::string name;
  std::string spec;  ///< line 6 of with_start(spec)
  std::vector<double> belief;
};

class PomdpReaderStartForm : public ::testing::TestWithParam<StartCase> {};

TEST_P(PomdpReaderStartForm, GivesTheBelief) {
  const LoadedModel r = load(with_start(GetParam().spec));
  EXPECT_THAT(start_of(r.model), near(GetParam().belief));
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_FALSE(r.model.start_renormalised());
  EXPECT_EQ(r.model.renormalised_rows(), 0u);
}

INSTANTIATE_TEST_SUITE_P(
    Forms, PomdpReaderStartForm,
    ::testing::Values(
        StartCase{"absent", "", {kThird, kThird, kThird}},
        StartCase{"vector", "start: 0.2 0.3 0.5", {0.2, 0.3, 0.5}},
        // 0.1 + 0.2 + 0.7 is 1 + 2.2e-16: not renormalised, no warning.
        StartCase{"vector_rounded", "start: 0.1 0.2 0.7", {0.1, 0.2, 0.7}},
        StartCase{"vector_over_lines", "start:\n0.25 # a comment\n\n0.75\n0", {0.25, 0.75, 0}},
        StartCase{"vector_of_integers", "start: 0 1 0", {0, 1, 0}},
        StartCase{"uniform", "start: uniform", {kThird, kThird, kThird}},
        StartCase{"state_name", "start: s2", {0, 0, 1}},
        StartCase{"include_name_and_index", "start include: s0 2", {0.5, 0, 0.5}},
        StartCase{"include_twice", "start include: s1 s1 s0", {0.5, 0.5, 0}},
        StartCase{"include_wildcard", "start include: *", {kThird, kThird, kThird}},
        StartCase{"include_over_lines", "start include:\ns2 # a comment\ns1", {0, 0.5, 0.5}},
        StartCase{"exclude_name", "start exclude: s1", {0.5, 0, 0.5}},
        StartCase{"exclude_twice", "start exclude: 0 s2 0", {0, 1, 0}}),
    [](const ::testing::TestParamInfo<StartCase>& p) { return p.param.name; });

TEST(PomdpReaderStart, SingleStateVector) {
  const LoadedModel r = load(
      "discount: 0.9\nvalues: reward\nstates: 1\nactions: 1\n"
      "observations: 1\nstart: 1\nT: * identity\nO: * uniform\n");
  EXPECT_THAT(start_of(r.model), near({1}));
}

TEST(PomdpReaderStart, RenormalisedWithAWarning) {
  // Sums to 0.999994, within 1e-5 of 1.
  const LoadedModel r = load(with_start("start: 0.333331 0.333331 0.333332"));
  EXPECT_THAT(start_of(r.model),
              near({0.333331 / 0.999994, 0.333331 / 0.999994, 0.333332 / 0.999994}));
  EXPECT_TRUE(r.model.start_renormalised());
  EXPECT_EQ(r.model.renormalised_rows(), 1u);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0].file, kSource);
  EXPECT_EQ(r.warnings[0].line, 6u);
}

TEST(PomdpReaderStart, WarningNamesTheLineOfStart) {
  // The numbers are on lines 7 and 8; the spec starts on line 6.
  const LoadedModel r = load(with_start("start:\n0.5 0\n0.499995"));
  EXPECT_THAT(start_of(r.model), near({0.5 / 0.999995, 0, 0.499995 / 0.999995}));
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0].line, 6u);
}

TEST(PomdpReaderStart, ToleranceIsOneInOneHundredThousand) {
  const LoadedModel above = load(with_start("start: 0.500009 0.5 0"));
  EXPECT_THAT(start_of(above.model), near({0.500009 / 1.000009, 0.5 / 1.000009, 0}));
  EXPECT_EQ(above.warnings.size(), 1u);
  const LoadedModel below = load(with_start("start: 0.499991 0.5 0"));
  EXPECT_THAT(start_of(below.model), near({0.499991 / 0.999991, 0.5 / 0.999991, 0}));
  EXPECT_EQ(below.warnings.size(), 1u);
  EXPECT_TRUE(fails_at(with_start("start: 0.500011 0.5 0"), 6, 1,
                       AllOf(HasSubstr("sums to"), HasSubstr("start"))));
  EXPECT_TRUE(fails_at(with_start("start: 0.499989 0.5 0"), 6, 1,
                       AllOf(HasSubstr("sums to"), HasSubstr("start"))));
  EXPECT_TRUE(fails_at(with_start("start: 0.5 0.5 0.5"), 6, 1,
                       AllOf(HasSubstr("sums to"), HasSubstr("start"))));
}

TEST(PomdpReaderStart, WrongNumberOfProbabilities) {
  // Too few: at the token after the numbers (the T on line 7).
  EXPECT_TRUE(fails_at(with_start("start: 0.5 0.5"), 7, 1,
                       AllOf(HasSubstr("expected 3"), HasSubstr("got 2"))));
  // Too many: at the first extra number.
  EXPECT_TRUE(fails_at(with_start("start: 0.2 0.2 0.2 0.4"), 6, 20,
                       AllOf(HasSubstr("expected 3"), HasSubstr("got 4"))));
  // In a POMDP a single integer is a vector of one probability.
  EXPECT_TRUE(
      fails_at(with_start("start: 1"), 7, 1, AllOf(HasSubstr("expected 3"), HasSubstr("got 1"))));
}

TEST(PomdpReaderStart, BadSpecs) {
  // One name only.
  EXPECT_TRUE(fails_at(with_start("start: s0 s1"), 6, 11, HasSubstr("expected")));
  EXPECT_TRUE(fails_at(with_start("start: reset"), 6, 8, HasSubstr("reset")));
  EXPECT_TRUE(fails_at(with_start("start: foo"), 6, 8, HasSubstr("unknown state 'foo'")));
  EXPECT_TRUE(
      fails_at(with_start("start include: s0 bar"), 6, 19, HasSubstr("unknown state 'bar'")));
  EXPECT_TRUE(
      fails_at(with_start("start exclude: 3"), 6, 16, HasSubstr("state 3 is out of range")));
  EXPECT_TRUE(fails_at(with_start("start: 1.5 0 0"), 6, 8, HasSubstr("not in [0, 1]")));
  EXPECT_TRUE(fails_at(with_start("start: 0 2 0"), 6, 10, HasSubstr("not in [0, 1]")));
  EXPECT_TRUE(
      fails_at(with_start("start: 0 -0 1"), 6, 10, HasSubstr("probabilities have no sign")));
  // An empty list: at the token after `include:`.
  EXPECT_TRUE(fails_at(with_start("start include:"), 7, 1, HasSubstr("expected")));
  // Every state excluded: the start of the spec.
  EXPECT_TRUE(fails_at(with_start("start exclude: s0 s1 s2"), 6, 1, HasSubstr("start")));
}

TEST(PomdpReaderStart, OnlyOnceAndBeforeTheTables) {
  EXPECT_TRUE(
      fails_at(pomdp3("T: * identity\nstart: uniform\n"), 7, 1, HasSubstr("must come before")));
  EXPECT_TRUE(fails_at(pomdp3("R: * : * : * : * 1\nstart: 0.5 0.5 0\n"), 7, 1,
                       HasSubstr("must come before")));
  EXPECT_TRUE(fails_at(pomdp3("start: uniform\nstart: s0\n"), 7, 1,
                       AnyOf(HasSubstr("given twice"), HasSubstr("must come before"))));
}

// ---- 4. Transitions --------------------------------------------------------------

TEST(PomdpReaderTransitions, SingleEntries) {
  const LoadedModel r = load(pomdp3(R"(T: a0 : s0 : s1 0.4
T: a0 : s0 : s2 0.6
T: a0 : s1 : s1 1
T: a0 : s2 : s0 1.0
T: a1 identity
O: * uniform
)"));
  EXPECT_THAT(t_row(r.model, 0, 0), near({0, 0.4, 0.6}));
  EXPECT_THAT(t_row(r.model, 0, 1), near({0, 1, 0}));
  EXPECT_THAT(t_row(r.model, 0, 2), near({1, 0, 0}));
  EXPECT_THAT(t_row(r.model, 1, 2), near({0, 0, 1}));
}

TEST(PomdpReaderTransitions, SpecRunsOverLines) {
  const LoadedModel r =
      load(pomdp3("T:\na0\n:\ns0\n:\ns1\n1.0\nT: a0 : s1 : s1 1\n"
                  "T: a0 : s2\n0 0\n1\nT: a1 identity\nO: * uniform\n"));
  EXPECT_THAT(t_row(r.model, 0, 0), near({0, 1, 0}));
  EXPECT_THAT(t_row(r.model, 0, 2), near({0, 0, 1}));
}

TEST(PomdpReaderTransitions, SingleEntryWildcards) {
  const LoadedModel r = load(pomdp3(R"(T: * : * : s0 1
T: a1 : * : s0 0
T: a1 : * : s2 1
T: * : s1 : * 0
T: * : s1 : s1 1
O: * uniform
)"));
  const TabularModel& m = r.model;
  EXPECT_THAT(t_row(m, 0, 0), near({1, 0, 0}));
  EXPECT_THAT(t_row(m, 0, 1), near({0, 1, 0}));
  EXPECT_THAT(t_row(m, 0, 2), near({1, 0, 0}));
  EXPECT_THAT(t_row(m, 1, 0), near({0, 0, 1}));
  EXPECT_THAT(t_row(m, 1, 1), near({0, 1, 0}));
  EXPECT_THAT(t_row(m, 1, 2), near({0, 0, 1}));
}

TEST(PomdpReaderTransitions, Rows) {
  const LoadedModel r = load(pomdp3(R"(T: a0 : s0 0.2 0.3 0.5
T: a0 : s1 uniform
T: * : s2 0 0 1
T: a1 : * 1 0 0
O: * uniform
)"));
  const TabularModel& m = r.model;
  EXPECT_THAT(t_row(m, 0, 0), near({0.2, 0.3, 0.5}));
  EXPECT_THAT(t_row(m, 0, 1), near({kThird, kThird, kThird}));
  EXPECT_THAT(t_row(m, 0, 2), near({0, 0, 1}));
  for (std::uint32_t s = 0; s < 3; ++s) EXPECT_THAT(t_row(m, 1, s), near({1, 0, 0}));
}

TEST(PomdpReaderTransitions, ResetRowIsTheStartBelief) {
  const LoadedModel r = load(pomdp3(R"(start: 0.2 0.3 0.5
T: * identity
T: a0 : s2 reset
T: a1 : * reset
O: * uniform
)"));
  const TabularModel& m = r.model;
  EXPECT_THAT(t_row(m, 0, 0), near({1, 0, 0}));
  EXPECT_THAT(t_row(m, 0, 1), near({0, 1, 0}));
  EXPECT_THAT(t_row(m, 0, 2), near({0.2, 0.3, 0.5}));
  for (std::uint32_t s = 0; s < 3; ++s) EXPECT_THAT(t_row(m, 1, s), near({0.2, 0.3, 0.5}));
}

TEST(PomdpReaderTransitions, ResetUsesTheDefaultAndIncludeStarts) {
  const LoadedModel absent = load(pomdp3("T: * identity\nT: a0 : * reset\nO: * uniform\n"));
  for (std::uint32_t s = 0; s < 3; ++s) {
    EXPECT_THAT(t_row(absent.model, 0, s), near({kThird, kThird, kThird}));
  }
  const LoadedModel include =
      load(pomdp3("start include: s1\nT: * identity\nT: a0 : s0 reset\nO: * uniform\n"));
  EXPECT_THAT(t_row(include.model, 0, 0), near({0, 1, 0}));
  EXPECT_THAT(t_row(include.model, 0, 2), near({0, 0, 1}));
}

TEST(PomdpReaderTransitions, Matrices) {
  // Line breaks mean nothing inside a matrix.
  const LoadedModel r = load(pomdp3(R"(T: a0
0.5 0.5 0 0 1
0 0 0
1
T: a1 uniform
O: * uniform
)"));
  const TabularModel& m = r.model;
  EXPECT_THAT(t_row(m, 0, 0), near({0.5, 0.5, 0}));
  EXPECT_THAT(t_row(m, 0, 1), near({0, 1, 0}));
  EXPECT_THAT(t_row(m, 0, 2), near({0, 0, 1}));
  for (std::uint32_t s = 0; s < 3; ++s) {
    EXPECT_THAT(t_row(m, 1, s), near({kThird, kThird, kThird}));
  }
}

TEST(PomdpReaderTransitions, WildcardMatrices) {
  const LoadedModel identity = load(pomdp3("T: * identity\nO: * uniform\n"));
  const LoadedModel uniform = load(pomdp3("T: * uniform\nO: * uniform\n"));
  for (std::uint32_t a = 0; a < 2; ++a) {
    EXPECT_THAT(t_row(identity.model, a, 0), near({1, 0, 0}));
    EXPECT_THAT(t_row(identity.model, a, 2), near({0, 0, 1}));
    EXPECT_THAT(t_row(uniform.model, a, 1), near({kThird, kThird, kThird}));
  }
}

TEST(PomdpReaderTransitions, FormsOnlyWhereAllowed) {
  // identity only for a whole matrix, reset only for a row.
  EXPECT_TRUE(fails_at(pomdp3("T: a0 : s0 identity\n"), 6, 12, HasSubstr("identity")));
  EXPECT_TRUE(fails_at(pomdp3("T: a0 reset\n"), 6, 7, HasSubstr("reset")));
  EXPECT_TRUE(fails_at(pomdp3("T: * reset\n"), 6, 6, HasSubstr("reset")));
  EXPECT_TRUE(fails_at(pomdp3("T: a0 : s0 : s1 reset\n"), 6, 17, HasSubstr("reset")));
  // A colon before the probability (pomdp-edge/tiger.symbolic.pomdp).
  EXPECT_TRUE(fails_at(pomdp3("T: a0 : s0 : s1 : 1.0\n"), 6, 17, HasSubstr("expected")));
}

TEST(PomdpReaderTransitions, WrongNumberOfProbabilities) {
  // Row, too few: at the next token.
  EXPECT_TRUE(fails_at(pomdp3("T: a0 : s0 0.5 0.5\nT: * identity\n"), 7, 1,
                       AllOf(HasSubstr("expected 3"), HasSubstr("got 2"))));
  // ... or at the end of the file: after the last character (no newline) ...
  EXPECT_TRUE(fails_at(pomdp3("T: * identity\nO: * uniform\nT: a1 : s2 0 1"), 8, 15,
                       AllOf(HasSubstr("expected 3"), HasSubstr("got 2"))));
  // ... or at the start of the line after the last newline.
  EXPECT_TRUE(fails_at(pomdp3("T: * identity\nO: * uniform\nT: a1 : s2 0 1\n"), 9, 1,
                       AllOf(HasSubstr("expected 3"), HasSubstr("got 2"))));
  // Row, too many: at the first extra number.
  EXPECT_TRUE(fails_at(pomdp3("T: a0 : s0 0.5 0.5 0 0\n"), 6, 22,
                       AllOf(HasSubstr("expected 3"), HasSubstr("got 4"))));
  // Matrix.
  EXPECT_TRUE(fails_at(pomdp3("T: a0\n1 0 0\n0 1 0\n0 0\nO: * uniform\n"), 10, 1,
                       AllOf(HasSubstr("expected 9"), HasSubstr("got 8"))));
  EXPECT_TRUE(fails_at(pomdp3("T: a0\n1 0 0\n0 1 0\n0 0 1 0\nO: * uniform\n"), 9, 7,
                       AllOf(HasSubstr("expected 9"), HasSubstr("got 10"))));
}

TEST(PomdpReaderTransitions, RowsMustSumToOne) {
  // At the start of the last spec that wrote to the row.
  EXPECT_TRUE(fails_at(pomdp3("T: * identity\nT: a0 : s1 0.5 0.2 0.2\nO: * uniform\n"), 7, 1,
                       AllOf(HasSubstr("sums to"), HasSubstr("T("))));
  EXPECT_TRUE(fails_at(pomdp3("T: * identity\nT: a0 : s1 0.5 0.5 0\nT: a0 : s1 : s2 0.25\n"
                              "O: * uniform\n"),
                       8, 1, AllOf(HasSubstr("sums to"), HasSubstr("T("))));
  EXPECT_TRUE(fails_at(pomdp3("T: a0 identity\nT: a1\n1 0 0\n0 1 0\n0.5 0 0.4\nO: * uniform\n"), 7,
                       1, AllOf(HasSubstr("sums to"), HasSubstr("T("))));
  EXPECT_TRUE(fails_at(pomdp3("T: * identity\nO: * uniform\nT: * : * : s0 0.5\n"), 8, 1,
                       AllOf(HasSubstr("sums to"), HasSubstr("T("))));
  EXPECT_TRUE(fails_at(pomdp3("T: * identity\nO: * uniform\nT: a1 : s2 0.500011 0.5 0\n"), 8, 1,
                       AllOf(HasSubstr("sums to"), HasSubstr("T("))));
  // A row no spec wrote to (action a1): no location is asserted.
  const std::optional<ParseError> e = error_of(pomdp3("T: a0 identity\nO: * uniform\n"));
  ASSERT_TRUE(e.has_value());
  EXPECT_THAT(e->message(), AllOf(HasSubstr("sums to"), HasSubstr("T(")));
}

TEST(PomdpReaderTransitions, RowsWithinToleranceAreRenormalisedWithOneWarning) {
  const LoadedModel r =
      load(pomdp3("T: * identity\nT: a0 : s0 0.5 0.499991 0\nT: a1 : s2 0 0.500009 0.5\n"
                  "O: * uniform\n"));
  EXPECT_THAT(t_row(r.model, 0, 0), near({0.5 / 0.999991, 0.499991 / 0.999991, 0}));
  EXPECT_THAT(t_row(r.model, 1, 2), near({0, 0.500009 / 1.000009, 0.5 / 1.000009}));
  EXPECT_EQ(r.model.renormalised_rows(), 2u);
  EXPECT_FALSE(r.model.start_renormalised());
  // One warning for the whole file, not one per row.
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0].line, 0u);
  EXPECT_THAT(r.warnings[0].message, HasSubstr("2 T and O rows"));
}

// ---- 5. Observations -------------------------------------------------------------

TEST(PomdpReaderObservations, Forms) {
  const LoadedModel r = load(pomdp3(R"(T: * identity
O: a0 : s0 : o0 0.9
O: a0 : s0 : o1 0.1
O: a0 : s1 0.2 0.8
O: a0 : s2 uniform
O: a1
1 0
0.3 0.7
0 1
)"));
  const TabularModel& m = r.model;
  EXPECT_THAT(o_row(m, 0, 0), near({0.9, 0.1}));
  EXPECT_THAT(o_row(m, 0, 1), near({0.2, 0.8}));
  EXPECT_THAT(o_row(m, 0, 2), near({0.5, 0.5}));
  EXPECT_THAT(o_row(m, 1, 0), near({1, 0}));
  EXPECT_THAT(o_row(m, 1, 1), near({0.3, 0.7}));
  EXPECT_THAT(o_row(m, 1, 2), near({0, 1}));
}

TEST(PomdpReaderObservations, Wildcards) {
  const LoadedModel r = load(pomdp3(R"(T: * identity
O: * : * : o0 1
O: * : * : o1 0
O: a1 : * 0 1
O: * : s2 : * 0.5
)"));
  const TabularModel& m = r.model;
  EXPECT_THAT(o_row(m, 0, 0), near({1, 0}));
  EXPECT_THAT(o_row(m, 0, 1), near({1, 0}));
  EXPECT_THAT(o_row(m, 0, 2), near({0.5, 0.5}));
  EXPECT_THAT(o_row(m, 1, 0), near({0, 1}));
  EXPECT_THAT(o_row(m, 1, 1), near({0, 1}));
  EXPECT_THAT(o_row(m, 1, 2), near({0.5, 0.5}));
}

TEST(PomdpReaderObservations, ConditionedOnTheEndState) {
  // a0 moves s0 to s1, where o1 is certain; a reward paid on o1 shows
  // which row the reader used.
  const LoadedModel r = load(pomdp3(R"(T: a0
0 1 0
0 1 0
0 0 1
T: a1 identity
O: a0
1 0
0 1
1 0
O: a1 uniform
R: a0 : * : * : o1 10
)"));
  EXPECT_DOUBLE_EQ(r.model.observation_probability(Action{0}, State{1}, Observation{1}), 1.0);
  EXPECT_DOUBLE_EQ(expected(r.model, 0, 0), 10.0);
  EXPECT_DOUBLE_EQ(expected(r.model, 1, 0), 10.0);
  EXPECT_DOUBLE_EQ(expected(r.model, 2, 0), 0.0);
  // The reward is for a0 only.
  EXPECT_DOUBLE_EQ(expected(r.model, 0, 1), 0.0);
}

TEST(PomdpReaderObservations, FormsOnlyWhereAllowed) {
  EXPECT_TRUE(fails_at(pomdp3("T: * identity\nO: a0 identity\n"), 7, 7, HasSubstr("identity")));
  EXPECT_TRUE(
      fails_at(pomdp3("T: * identity\nO: a0 : s0 identity\n"), 7, 12, HasSubstr("identity")));
  EXPECT_TRUE(fails_at(pomdp3("T: * identity\nO: a0 : s0 reset\n"), 7, 12, HasSubstr("reset")));
  // [GRAMMAR]'s extra colon before an O row.
  EXPECT_TRUE(fails_at(pomdp3("O: a0 : s0 : 0.5 0.5\n"), 6, 14, HasSubstr("expected")));
}

TEST(PomdpReaderObservations, WrongNumberOfProbabilities) {
  EXPECT_TRUE(fails_at(pomdp3("O: a0 : s0 0.5 0.5 0\n"), 6, 20,
                       AllOf(HasSubstr("expected 2"), HasSubstr("got 3"))));
  EXPECT_TRUE(fails_at(pomdp3("O: a0 : s0 1\nT: * identity\n"), 7, 1,
                       AllOf(HasSubstr("expected 2"), HasSubstr("got 1"))));
  EXPECT_TRUE(fails_at(pomdp3("O: a0\n1 0\n1 0\n1\nT: * identity\n"), 10, 1,
                       AllOf(HasSubstr("expected 6"), HasSubstr("got 5"))));
  EXPECT_TRUE(fails_at(pomdp3("O: a0\n1 0 1 0 1 0 1\n"), 7, 13,
                       AllOf(HasSubstr("expected 6"), HasSubstr("got 7"))));
}

TEST(PomdpReaderObservations, RowsMustSumToOne) {
  EXPECT_TRUE(fails_at(pomdp3("T: * identity\nO: * uniform\nO: a1 : s2 0.5 0.4\n"), 8, 1,
                       AllOf(HasSubstr("sums to"), HasSubstr("O("))));
  EXPECT_TRUE(fails_at(pomdp3("T: * identity\nO: * uniform\nO: a0 : s1 : o1 0.6\n"), 8, 1,
                       AllOf(HasSubstr("sums to"), HasSubstr("O("))));
  const LoadedModel r = load(pomdp3("T: * identity\nO: * uniform\nO: a1 : s2 0.5 0.499995\n"));
  EXPECT_THAT(o_row(r.model, 1, 2), near({0.5 / 0.999995, 0.499995 / 0.999995}));
  EXPECT_EQ(r.model.renormalised_rows(), 1u);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_THAT(r.warnings[0].message, HasSubstr("1 T or O row sums"));
}

// ---- 6. Rewards ------------------------------------------------------------------

TEST(PomdpReaderRewards, DependOnNextStateAndObservation) {
  const LoadedModel r = load(pomdp3(R"(T: a0
0.25 0.75 0
0 1 0
0 0 1
T: a1 identity
O: a0
0.6 0.4
0.1 0.9
1 0
O: a1 uniform
R: a0 : s0 : s0 : o0 4
R: a0 : s0 : s1 : * 2
R: a0 : s0 : s1 : o1 -8
R: a1 : * : * : o1 10
)"));
  const TabularModel& m = r.model;
  EXPECT_DOUBLE_EQ(reward(m, 0, 0, 0, 0), 4.0);
  EXPECT_DOUBLE_EQ(reward(m, 0, 0, 0, 1), 0.0);
  EXPECT_DOUBLE_EQ(reward(m, 0, 0, 1, 0), 2.0);
  EXPECT_DOUBLE_EQ(reward(m, 0, 0, 1, 1), -8.0);
  EXPECT_TRUE(m.reward_depends_on_outcome(State{0}, Action{0}));
  EXPECT_FALSE(m.reward_depends_on_outcome(State{1}, Action{0}));
  // sum T O R = 0.25 (0.6 * 4 + 0.4 * 0) + 0.75 (0.1 * 2 + 0.9 * -8).
  EXPECT_NEAR(expected(m, 0, 0), -4.65, 1e-12);
  EXPECT_DOUBLE_EQ(expected(m, 1, 0), 0.0);
  EXPECT_DOUBLE_EQ(expected(m, 2, 0), 0.0);
  for (std::uint32_t s = 0; s < 3; ++s) {
    EXPECT_DOUBLE_EQ(expected(m, s, 1), 5.0);
    EXPECT_DOUBLE_EQ(reward(m, s, 1, s, 1), 10.0);
    EXPECT_DOUBLE_EQ(reward(m, s, 1, s, 0), 0.0);
  }
}

TEST(PomdpReaderRewards, RowAndMatrixForms) {
  // `R: a : s : s'` takes one number per observation; `R: a : s` takes a
  // matrix with a row per end state and a column per observation.
  const LoadedModel r = load(pomdp3(R"(T: * uniform
O: * uniform
R: a0 : s0 : s1 +3 -1
R: a0 : s0 : s2 : o0 5
R: a1 : s2
1 2
3 4
5 6
)"));
  const TabularModel& m = r.model;
  EXPECT_DOUBLE_EQ(reward(m, 0, 0, 1, 0), 3.0);
  EXPECT_DOUBLE_EQ(reward(m, 0, 0, 1, 1), -1.0);
  EXPECT_DOUBLE_EQ(reward(m, 0, 0, 2, 0), 5.0);
  EXPECT_DOUBLE_EQ(reward(m, 0, 0, 0, 1), 0.0);
  EXPECT_NEAR(expected(m, 0, 0), (3.0 - 1.0 + 5.0) / 6.0, 1e-12);
  EXPECT_DOUBLE_EQ(reward(m, 2, 1, 0, 1), 2.0);
  EXPECT_DOUBLE_EQ(reward(m, 2, 1, 1, 0), 3.0);
  EXPECT_DOUBLE_EQ(reward(m, 2, 1, 2, 1), 6.0);
  EXPECT_NEAR(expected(m, 2, 1), 21.0 / 6.0, 1e-12);
  EXPECT_DOUBLE_EQ(expected(m, 1, 0), 0.0);
  EXPECT_DOUBLE_EQ(expected(m, 1, 1), 0.0);
}

TEST(PomdpReaderRewards, LastMatchingSpecWins) {
  // Wildcard then specific, and specific (a1) then wildcard (s2).
  const LoadedModel r = load(pomdp3(R"(T: * identity
O: * uniform
R: * : * : * : * 1
R: a0 : s0 : * : * 5
R: a1 : * : * : * -2
R: * : s2 : * : * 7
)"));
  const TabularModel& m = r.model;
  EXPECT_DOUBLE_EQ(expected(m, 0, 0), 5.0);
  EXPECT_DOUBLE_EQ(expected(m, 1, 0), 1.0);
  EXPECT_DOUBLE_EQ(expected(m, 2, 0), 7.0);
  EXPECT_DOUBLE_EQ(expected(m, 0, 1), -2.0);
  EXPECT_DOUBLE_EQ(expected(m, 1, 1), -2.0);
  EXPECT_DOUBLE_EQ(expected(m, 2, 1), 7.0);
}

TEST(PomdpReaderRewards, UnspecifiedRewardsAreZero) {
  const LoadedModel r = load(pomdp3("T: * uniform\nO: * uniform\nR: a0 : s1 : * : * 2\n"));
  for (std::uint32_t s = 0; s < 3; ++s) EXPECT_DOUBLE_EQ(expected(r.model, s, 1), 0.0);
  EXPECT_DOUBLE_EQ(expected(r.model, 0, 0), 0.0);
  EXPECT_DOUBLE_EQ(expected(r.model, 1, 0), 2.0);
}

TEST(PomdpReaderRewards, CostsAreNegated) {
  const LoadedModel r = load(
      R"(discount: 0.9
values: cost
states: s0 s1 s2
actions: a0 a1
observations: o0 o1
T: * uniform
O: * uniform
R: a0 : s0 : * : * 4
R: a0 : s1 : s1 -3 5
R: a1 : s2
1 2
3 4
5 6
)");
  const TabularModel& m = r.model;
  EXPECT_DOUBLE_EQ(expected(m, 0, 0), -4.0);
  EXPECT_DOUBLE_EQ(reward(m, 1, 0, 1, 0), 3.0);
  EXPECT_DOUBLE_EQ(reward(m, 1, 0, 1, 1), -5.0);
  EXPECT_NEAR(expected(m, 1, 0), (3.0 - 5.0) / 6.0, 1e-12);
  EXPECT_DOUBLE_EQ(reward(m, 2, 1, 2, 1), -6.0);
  EXPECT_NEAR(expected(m, 2, 1), -21.0 / 6.0, 1e-12);
}

TEST(PomdpReaderRewards, BadSpecs) {
  // No uniform (or identity) form for R.
  EXPECT_TRUE(fails_at(pomdp3("R: a0 : s0 uniform\n"), 6, 12, HasSubstr("expected")));
  // The S x S matrix after `R: a` is for MDPs only.
  EXPECT_TRUE(fails_at(pomdp3("R: a0 1 2\n"), 6, 7, HasSubstr("expected")));
  // A number is missing, or a colon is one too many.
  EXPECT_TRUE(
      fails_at(pomdp3("R: a0 : s0 : s1 : o0\nT: * identity\n"), 7, 1, HasSubstr("expected")));
  EXPECT_TRUE(fails_at(pomdp3("R: a0 : s0 : s1 : o0 : 1\n"), 6, 22, HasSubstr("expected")));
}

TEST(PomdpReaderRewards, WrongNumberOfNumbers) {
  EXPECT_TRUE(fails_at(pomdp3("R: a0 : s0 : s1 1 2 3\n"), 6, 21,
                       AllOf(HasSubstr("expected 2"), HasSubstr("got 3"))));
  EXPECT_TRUE(fails_at(pomdp3("R: a0 : s0 : s1 1\nT: * identity\n"), 7, 1,
                       AllOf(HasSubstr("expected 2"), HasSubstr("got 1"))));
  EXPECT_TRUE(fails_at(pomdp3("R: a0 : s0 1 2 3 4 5\nT: * identity\n"), 7, 1,
                       AllOf(HasSubstr("expected 6"), HasSubstr("got 5"))));
  EXPECT_TRUE(fails_at(pomdp3("R: a0 : s0 1 2 3 4 5 6 7\n"), 6, 24,
                       AllOf(HasSubstr("expected 6"), HasSubstr("got 7"))));
}

// ---- 7. Later specs overwrite earlier ones --------------------------------------

TEST(PomdpReaderOverwrite, WildcardAfterSpecificOverwritesIt) {
  const LoadedModel r =
      load(pomdp3("T: a0 : s0 0 1 0\nT: * uniform\nO: a1 : s2 : o1 1\n"
                  "O: * uniform\n"));
  EXPECT_THAT(t_row(r.model, 0, 0), near({kThird, kThird, kThird}));
  EXPECT_THAT(o_row(r.model, 1, 2), near({0.5, 0.5}));
}

TEST(PomdpReaderOverwrite, SpecificAfterWildcardOverwritesIt) {
  const LoadedModel r =
      load(pomdp3("T: * uniform\nT: a0 : s0 0 1 0\nO: * uniform\n"
                  "O: a1 : s2 : o1 1\nO: a1 : s2 : o0 0\n"));
  EXPECT_THAT(t_row(r.model, 0, 0), near({0, 1, 0}));
  EXPECT_THAT(t_row(r.model, 0, 1), near({kThird, kThird, kThird}));
  EXPECT_THAT(t_row(r.model, 1, 0), near({kThird, kThird, kThird}));
  EXPECT_THAT(o_row(r.model, 1, 2), near({0, 1}));
  EXPECT_THAT(o_row(r.model, 0, 2), near({0.5, 0.5}));
}

TEST(PomdpReaderOverwrite, RowsAndMatricesWriteTheirZeros) {
  // Were the zeros not written, T(s2 | s1, a0), O(o1 | s0, a0) and below
  // T(s2 | s0, a0) and O(o0 | s2, a0) would keep their earlier values and
  // the rows would not sum to 1.
  const LoadedModel r = load(pomdp3(R"(T: a0 : s1 : s2 1
T: a0 identity
T: a1 identity
O: a0 : s0 : o1 0.5
O: a0
1 0
1 0
0 1
O: a1 uniform
)"));
  EXPECT_THAT(t_row(r.model, 0, 1), near({0, 1, 0}));
  EXPECT_THAT(o_row(r.model, 0, 0), near({1, 0}));
  const LoadedModel row =
      load(pomdp3("T: * identity\nT: a0 : s0 : s2 0.5\n"
                  "T: a0 : s0 0.5 0.5 0\nO: * uniform\nO: a0 : s2 : o0 0.5\n"
                  "O: a0 : s2 0 1\n"));
  EXPECT_THAT(t_row(row.model, 0, 0), near({0.5, 0.5, 0}));
  EXPECT_THAT(o_row(row.model, 0, 2), near({0, 1}));
}

TEST(PomdpReaderOverwrite, EntriesAfterARowReplaceOnlyThemselves) {
  const LoadedModel r = load(pomdp3(R"(T: * identity
T: a0 : s0 1 0 0
T: a0 : s0 : s0 0.5
T: a0 : s0 : s1 0.5
O: * uniform
)"));
  EXPECT_THAT(t_row(r.model, 0, 0), near({0.5, 0.5, 0}));
}

// ---- 8. MDP files ----------------------------------------------------------------

TEST(PomdpReaderMdp, ReadAsFullyObserved) {
  const LoadedModel r = load(
      R"(discount: 0.9
values: reward
states: s0 s1 s2
actions: a0 a1
start: 2
T: a0 identity
T: a1
0 1 0
0 0 1
0.5 0 0.5
R: a0 : s0 : s0 5
R: a0 : s0 : s1 7
R: a1 : s2
1 2 3
)");
  const TabularModel& m = r.model;
  EXPECT_EQ(m.observation_count(), 3u);
  EXPECT_THAT(list(m.observation_names()), ElementsAre("s0", "s1", "s2"));
  for (std::uint32_t a = 0; a < 2; ++a) {
    EXPECT_THAT(o_row(m, a, 0), near({1, 0, 0}));
    EXPECT_THAT(o_row(m, a, 1), near({0, 1, 0}));
    EXPECT_THAT(o_row(m, a, 2), near({0, 0, 1}));
  }
  // In an MDP a single integer is the start state.
  EXPECT_THAT(start_of(m), near({0, 0, 1}));
  EXPECT_THAT(t_row(m, 1, 2), near({0.5, 0, 0.5}));
  // R(s0, a0, s1) cannot be paid: a0 keeps s0 where it is.
  EXPECT_DOUBLE_EQ(expected(m, 0, 0), 5.0);
  // The row after `R: a : s` is over end states: 0.5 * 1 + 0.5 * 3.
  EXPECT_DOUBLE_EQ(expected(m, 2, 1), 2.0);
  EXPECT_DOUBLE_EQ(reward(m, 2, 1, 0, 0), 1.0);
  EXPECT_DOUBLE_EQ(reward(m, 2, 1, 2, 2), 3.0);
  EXPECT_DOUBLE_EQ(expected(m, 0, 1), 0.0);
}

TEST(PomdpReaderMdp, RewardMatrixAndStartByName) {
  const LoadedModel r = load(
      R"(discount: 0.9
values: reward
states: s0 s1 s2
actions: a0 a1
start: s1
T: a0 identity
T: a1
0 1 0
0 0 1
0.5 0 0.5
R: a1
1 2 3
4 5 6
7 8 9
)");
  const TabularModel& m = r.model;
  EXPECT_THAT(start_of(m), near({0, 1, 0}));
  EXPECT_DOUBLE_EQ(expected(m, 0, 1), 2.0);
  EXPECT_DOUBLE_EQ(expected(m, 1, 1), 6.0);
  EXPECT_DOUBLE_EQ(expected(m, 2, 1), 8.0);
  EXPECT_DOUBLE_EQ(expected(m, 2, 0), 0.0);
}

TEST(PomdpReaderMdp, DefaultStartIsUniform) {
  const LoadedModel r =
      load("discount: 0.9\nvalues: reward\nstates: 4\nactions: 1\nT: * identity\n");
  EXPECT_THAT(start_of(r.model), near({0.25, 0.25, 0.25, 0.25}));
  EXPECT_THAT(list(r.model.observation_names()), ElementsAre("0", "1", "2", "3"));
}

TEST(PomdpReaderMdp, ObservationSpecsAreErrors) {
  // The message is not specified; the location is the `O` of the spec.
  EXPECT_TRUE(
      fails_at("discount: 0.9\nvalues: reward\nstates: 2\nactions: 1\nT: * identity\n"
               "O: * uniform\n",
               6, 1, ::testing::_));
}

// ---- Hostile input -------------------------------------------------------------

TEST(PomdpReaderRobustness, OverflowsLimitsAndControlCharacters) {
  EXPECT_TRUE(fails_at("discount: 0.9\nvalues: reward\nstates: 99999999999999999999\n", 3, 9,
                       HasSubstr("99999999999999999999")));
  EXPECT_TRUE(fails_at(pomdp3("T: a0 : 99999999999999999999 : s0 1\n"), 6, 9,
                       HasSubstr("99999999999999999999")));
  EXPECT_TRUE(fails_at(pomdp3(std::string("T: * identity\0\n", 15)), 6, 14,
                       HasSubstr("unexpected character")));
  ReadOptions options;
  options.limits.max_states = 10;
  try {
    parse_pomdp("discount: 0.9\nvalues: reward\nstates: 11\nactions: 1\nobservations: 1\n", kSource,
                options);
    ADD_FAILURE() << "parsed without an error";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.line(), 3u);
    EXPECT_EQ(e.column(), 9u);
    EXPECT_THAT(e.message(), HasSubstr("max_states"));
  }
}

// ---- Messages --------------------------------------------------------------------

TEST(PomdpReaderMessages, WhatIsSourceLineColumnAndMessage) {
  try {
    parse_pomdp("discount: 0.9\nvalues: reward\nstates: s0 s1 s0\n", "dir/my file.pomdp");
    FAIL() << "parsed without an error";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.file(), "dir/my file.pomdp");
    EXPECT_EQ(std::string(e.what()), "dir/my file.pomdp:3:15: " + e.message());
    EXPECT_THAT(e.message(), HasSubstr("declared twice"));
  }
}

}  // namespace
}  // namespace abt::pomdp_file
