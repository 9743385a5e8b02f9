// The .pomdp reader on the copied corpus (tests/data/pomdp; provenance in
// SOURCES.tsv): every file in pomdp/ and edge/ loads with the counts and
// discount FILES.tsv gives, or, for the three illegal edge files, fails where
// it should; both folders hold exactly the files listed here; and a few
// values computed by hand from the files' text.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "abt/pomdp_file/read.hpp"
#include "abt/pomdp_file/tabular_model.hpp"
#include "pomdp_file/corpus.hpp"

namespace abt::pomdp_file {
namespace {

using ::testing::HasSubstr;

using test::data_path;

/// A file that loads.
struct LegalFile {
  std::string name;  ///< in its folder
  std::size_t states;
  std::size_t actions;
  std::size_t observations;
  double discount;
  /// The line of its start spec when the start vector is renormalised
  /// (sums to 1 within 1e-5 but not within 1e-12).
  std::optional<std::size_t> renormalised_start_line;
};

/// A file that does not.
struct IllegalFile {
  std::string name;
  std::size_t line;
  std::size_t column;
  std::string message;  ///< a phrase of the ParseError's message
};

// FILES.tsv, pomdp/ rows.
const std::vector<LegalFile>& pomdp_files() {
  static const std::vector<LegalFile> files = {
      {"tiger.95.POMDP", 2, 3, 2, 0.95, std::nullopt},
      {"tiger.aaai.POMDP", 2, 3, 2, 0.75, std::nullopt},
      {"Tiger.pomdp", 2, 3, 2, 0.95, std::nullopt},
      {"1d.POMDP", 4, 2, 2, 0.75, std::nullopt},
      {"4x3.95.POMDP", 11, 4, 6, 0.95, std::nullopt},
      {"cheese.95.POMDP", 11, 4, 7, 0.95, std::nullopt},
      {"shuttle.95.POMDP", 8, 3, 5, 0.95, std::nullopt},
      {"paint.95.POMDP", 4, 4, 2, 0.95, std::nullopt},
      {"mini-hall2.POMDP", 13, 3, 9, 0.95, std::nullopt},
      {"parr95.95.POMDP", 7, 3, 6, 0.95, std::nullopt},
      {"network.POMDP", 7, 4, 2, 0.95, std::nullopt},
      {"hallway.POMDP", 60, 5, 21, 0.95, std::nullopt},
      {"tiger-grid.POMDP", 36, 5, 17, 0.95, std::nullopt},
      {"RockSample_4_4.pomdp", 257, 9, 2, 0.95, std::nullopt},
      {"concert.POMDP", 2, 3, 2, 1.0, std::nullopt},
      {"bridge-repair.POMDP", 5, 12, 5, 1.0, std::nullopt},
      {"learning.c2.POMDP", 12, 8, 3, 1.0, std::nullopt},
      {"aloha.10.POMDP", 30, 9, 3, 0.999, std::nullopt},
  };
  return files;
}

// FILES.tsv, edge/ rows that parse. The three start vectors that sum to
// 0.3333333333 + 2 * 0.33333333333 = 0.99999999996 are renormalised.
const std::vector<LegalFile>& legal_edge_files() {
  static const std::vector<LegalFile> files = {
      {"ejs1.POMDP", 3, 4, 2, 1.0, std::nullopt},
      {"ejs2.POMDP", 2, 2, 2, 1.0, std::nullopt},
      {"ejs3.POMDP", 2, 2, 2, 1.0, std::nullopt},
      {"term3.pomdp", 4, 4, 4, 0.9, 28},
      {"term3_strict.pomdp", 4, 4, 4, 0.9, 25},
      {"three_state.pomdp", 3, 4, 3, 0.9, 28},
      {"tiger.numeric.pomdp", 2, 3, 2, 0.95, std::nullopt},
      {"manuel-hartman.2013-09-19.POMDP", 2, 2, 2, 1.0, std::nullopt},
      {"uav-search.raissa-bravo.orig.POMDP", 8, 8, 2, 0.95, std::nullopt},
  };
  return files;
}

// The first error reading top to bottom is `values: rewards` on line 3 (the
// missing discount would be noticed only where the preamble ends).
const std::vector<IllegalFile>& illegal_edge_files() {
  static const std::vector<IllegalFile> files = {
      {"ejs4.POMDP", 3, 9, "expected 'reward' or 'cost'"},
      {"ejs5.POMDP", 3, 9, "expected 'reward' or 'cost'"},
      {"ejs6.POMDP", 3, 9, "expected 'reward' or 'cost'"},
  };
  return files;
}

/// A test name from a file name: letters and digits kept, the rest '_'.
std::string test_name(const std::string& file) {
  std::string out;
  for (const char c : file) {
    out += std::isalnum(static_cast<unsigned char>(c)) != 0 ? c : '_';
  }
  return out;
}

std::vector<std::string> files_in(const std::string& folder) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(data_path(folder))) {
    if (entry.is_regular_file()) names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

template <class File>
void add_names(const std::vector<File>& files, std::vector<std::string>& names) {
  for (const File& f : files) names.push_back(f.name);
}

void expect_counts(const LoadedModel& r, const LegalFile& f) {
  EXPECT_EQ(r.model.state_count(), f.states);
  EXPECT_EQ(r.model.action_count(), f.actions);
  EXPECT_EQ(r.model.observation_count(), f.observations);
  EXPECT_DOUBLE_EQ(r.model.discount(), f.discount);
  double sum = 0.0;
  for (const double p : r.model.start_belief()) sum += p;
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_EQ(r.model.start_renormalised(), f.renormalised_start_line.has_value());
  if (f.renormalised_start_line) {
    const bool named = std::any_of(r.warnings.begin(), r.warnings.end(), [&](const Warning& w) {
      return w.line == *f.renormalised_start_line;
    });
    EXPECT_TRUE(named) << "no warning on line " << *f.renormalised_start_line;
  }
}

// ---- every file --------------------------------------------------------------------

class PomdpCorpusFile : public ::testing::TestWithParam<LegalFile> {};

TEST_P(PomdpCorpusFile, Loads) {
  const LoadedModel r = read_model_file(data_path("pomdp/" + GetParam().name));
  expect_counts(r, GetParam());
}

INSTANTIATE_TEST_SUITE_P(Pomdp, PomdpCorpusFile, ::testing::ValuesIn(pomdp_files()),
                         [](const ::testing::TestParamInfo<LegalFile>& p) {
                           return test_name(p.param.name);
                         });

class PomdpCorpusEdgeFile : public ::testing::TestWithParam<LegalFile> {};

TEST_P(PomdpCorpusEdgeFile, Loads) {
  const LoadedModel r = read_model_file(data_path("edge/" + GetParam().name));
  expect_counts(r, GetParam());
}

INSTANTIATE_TEST_SUITE_P(Edge, PomdpCorpusEdgeFile, ::testing::ValuesIn(legal_edge_files()),
                         [](const ::testing::TestParamInfo<LegalFile>& p) {
                           return test_name(p.param.name);
                         });

class PomdpCorpusIllegalEdgeFile : public ::testing::TestWithParam<IllegalFile> {};

TEST_P(PomdpCorpusIllegalEdgeFile, FailsAtTheFirstError) {
  const IllegalFile& f = GetParam();
  const std::string path = data_path("edge/" + f.name);
  try {
    read_model_file(path);
    FAIL() << "parsed without an error";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), f.line) << e.what();
    EXPECT_EQ(e.column(), f.column) << e.what();
    EXPECT_THAT(e.message(), HasSubstr(f.message));
  }
}

INSTANTIATE_TEST_SUITE_P(Edge, PomdpCorpusIllegalEdgeFile,
                         ::testing::ValuesIn(illegal_edge_files()),
                         [](const ::testing::TestParamInfo<IllegalFile>& p) {
                           return test_name(p.param.name);
                         });

TEST(PomdpCorpus, FoldersHoldExactlyTheListedFiles) {
  std::vector<std::string> pomdp;
  add_names(pomdp_files(), pomdp);
  std::sort(pomdp.begin(), pomdp.end());
  EXPECT_EQ(files_in("pomdp"), pomdp);
  std::vector<std::string> edge;
  add_names(legal_edge_files(), edge);
  add_names(illegal_edge_files(), edge);
  std::sort(edge.begin(), edge.end());
  EXPECT_EQ(files_in("edge"), edge);
}

// ---- values read by hand from the files ------------------------------------------

State state(const TabularModel& m, const char* name) {
  const std::optional<State> s = m.find_state(name);
  EXPECT_TRUE(s.has_value()) << "no state " << name;
  return s.value_or(State{0});
}

Action action(const TabularModel& m, const char* name) {
  const std::optional<Action> a = m.find_action(name);
  EXPECT_TRUE(a.has_value()) << "no action " << name;
  return a.value_or(Action{0});
}

Observation observation(const TabularModel& m, const char* name) {
  const std::optional<Observation> o = m.find_observation(name);
  EXPECT_TRUE(o.has_value()) << "no observation " << name;
  return o.value_or(Observation{0});
}

std::vector<double> start_of(const TabularModel& m) {
  const std::span<const double> b = m.start_belief();
  return {b.begin(), b.end()};
}

TEST(PomdpCorpusValues, Tiger) {
  const TabularModel m = read_model_file(data_path("pomdp/Tiger.pomdp")).model;
  const State left = state(m, "tiger-left");
  const State right = state(m, "tiger-right");
  const Action listen = action(m, "listen");
  const Action open_left = action(m, "open-left");
  // T: listen identity; T: open-left uniform.
  EXPECT_DOUBLE_EQ(m.transition_probability(left, listen, left), 1.0);
  EXPECT_DOUBLE_EQ(m.transition_probability(left, listen, right), 0.0);
  EXPECT_DOUBLE_EQ(m.transition_probability(right, listen, right), 1.0);
  EXPECT_DOUBLE_EQ(m.transition_probability(right, open_left, left), 0.5);
  // O: listen 0.85 0.15 / 0.15 0.85.
  EXPECT_DOUBLE_EQ(m.observation_probability(listen, left, observation(m, "obs-left")), 0.85);
  EXPECT_DOUBLE_EQ(m.observation_probability(listen, right, observation(m, "obs-left")), 0.15);
  EXPECT_DOUBLE_EQ(m.observation_probability(open_left, right, observation(m, "obs-right")), 0.5);
  EXPECT_DOUBLE_EQ(m.expected_reward(left, listen), -1.0);
  EXPECT_DOUBLE_EQ(m.expected_reward(left, open_left), -100.0);
  EXPECT_DOUBLE_EQ(m.expected_reward(right, open_left), 10.0);
  EXPECT_DOUBLE_EQ(m.expected_reward(left, action(m, "open-right")), 10.0);
  EXPECT_THAT(start_of(m), ::testing::ElementsAre(0.5, 0.5));
}

TEST(PomdpCorpusValues, OneDRewardDependsOnTheNextState) {
  // R: * : * : goal : goal 1.0, paid on entering goal.
  const TabularModel m = read_model_file(data_path("pomdp/1d.POMDP")).model;
  const Action w0 = action(m, "w0");
  const Action e0 = action(m, "e0");
  const State goal = state(m, "goal");
  EXPECT_DOUBLE_EQ(m.expected_reward(state(m, "right"), w0), 1.0);
  EXPECT_DOUBLE_EQ(m.expected_reward(state(m, "middle"), e0), 1.0);
  EXPECT_DOUBLE_EQ(m.expected_reward(state(m, "left"), w0), 0.0);
  EXPECT_DOUBLE_EQ(m.expected_reward(state(m, "middle"), w0), 0.0);
  EXPECT_DOUBLE_EQ(m.expected_reward(goal, e0), 0.0);
  EXPECT_DOUBLE_EQ(m.reward(state(m, "right"), w0, goal, observation(m, "goal")), 1.0);
  // The goal rows are 0.333333 x 3, renormalised: T(w0) and T(e0).
  EXPECT_NEAR(m.transition_probability(goal, w0, state(m, "left")), 1.0 / 3.0, 1e-12);
  EXPECT_EQ(m.renormalised_rows(), 2u);
}

TEST(PomdpCorpusValues, BridgeRepairCostsAreNegated) {
  const TabularModel m = read_model_file(data_path("pomdp/bridge-repair.POMDP")).model;
  const Action none = action(m, "no-repair-and-no-inspect");
  EXPECT_DOUBLE_EQ(m.expected_reward(state(m, "failed"), none), -2000.0);
  EXPECT_DOUBLE_EQ(m.expected_reward(state(m, "more-25"), none), -300.0);
  EXPECT_DOUBLE_EQ(m.expected_reward(state(m, "less-5"), none), 0.0);
  EXPECT_DOUBLE_EQ(
      m.expected_reward(state(m, "between-5-15"), action(m, "paint-strengthen-and-visual-inspect")),
      -84.0);
  EXPECT_DOUBLE_EQ(
      m.expected_reward(state(m, "failed"), action(m, "structural-repair-and-no-inspect")),
      -4000.0);
  // observations: 5, a count.
  EXPECT_EQ(m.find_observation("4"), Observation{4});
  EXPECT_DOUBLE_EQ(m.transition_probability(state(m, "less-5"), none, state(m, "failed")), 0.05);
}

TEST(PomdpCorpusValues, Parr95StartInclude) {
  // start include: I, the first state.
  const TabularModel m = read_model_file(data_path("pomdp/parr95.95.POMDP")).model;
  EXPECT_THAT(start_of(m), ::testing::ElementsAre(1, 0, 0, 0, 0, 0, 0));
  const State i = state(m, "I");
  EXPECT_DOUBLE_EQ(m.transition_probability(i, action(m, "b"), state(m, "hi-A")), 0.5);
  EXPECT_DOUBLE_EQ(m.expected_reward(state(m, "plus1"), action(m, "c")), 2.0);
}

TEST(PomdpCorpusValues, LearningStartIncludesThreeStates) {
  const TabularModel m = read_model_file(data_path("pomdp/learning.c2.POMDP")).model;
  const std::vector<double> b = start_of(m);
  for (std::size_t s = 0; s < b.size(); ++s) {
    EXPECT_NEAR(b[s], s == 0 || s == 4 || s == 8 ? 1.0 / 3.0 : 0.0, 1e-12) << "state " << s;
  }
  EXPECT_EQ(m.find_state("Tactile-0-0"), State{4});
}

TEST(PomdpCorpusValues, ConcertNumericReference) {
  // R: radio : 1 : *: * -4, state 1 being `bored`.
  const TabularModel m = read_model_file(data_path("pomdp/concert.POMDP")).model;
  const Action radio = action(m, "radio");
  EXPECT_DOUBLE_EQ(m.expected_reward(state(m, "bored"), radio), -4.0);
  EXPECT_DOUBLE_EQ(m.expected_reward(state(m, "interested"), radio), 0.0);
  EXPECT_DOUBLE_EQ(m.expected_reward(state(m, "interested"), action(m, "tv")), -10.0);
  EXPECT_DOUBLE_EQ(
      m.transition_probability(state(m, "interested"), action(m, "tv"), state(m, "bored")), 0.1);
  EXPECT_DOUBLE_EQ(m.discount(), 1.0);
}

TEST(PomdpCorpusValues, PaintValuesOnTheirOwnLines) {
  const TabularModel m = read_model_file(data_path("pomdp/paint.95.POMDP")).model;
  const Action ship = action(m, "ship");
  EXPECT_DOUBLE_EQ(m.expected_reward(state(m, "NFL-NBL-PA"), ship), 1.0);
  EXPECT_DOUBLE_EQ(m.expected_reward(state(m, "FL-BL-NPA"), ship), -1.0);
  EXPECT_DOUBLE_EQ(
      m.transition_probability(state(m, "NFL-NBL-NPA"), action(m, "paint"), state(m, "NFL-NBL-PA")),
      0.9);
  EXPECT_DOUBLE_EQ(
      m.observation_probability(action(m, "inspect"), state(m, "FL-BL-NPA"), observation(m, "BL")),
      0.75);
  EXPECT_THAT(start_of(m), ::testing::ElementsAre(0.5, 0, 0, 0.5));
}

TEST(PomdpCorpusValues, RockSampleStatesAfterActionsAndObservations) {
  // start: 32 zeros, 16 x 0.0625, then zeros.
  const TabularModel m = read_model_file(data_path("pomdp/RockSample_4_4.pomdp")).model;
  const std::vector<double> b = start_of(m);
  ASSERT_EQ(b.size(), 257u);
  for (std::size_t s = 0; s < b.size(); ++s) {
    EXPECT_DOUBLE_EQ(b[s], s >= 32 && s < 48 ? 0.0625 : 0.0) << "state " << s;
  }
  EXPECT_EQ(m.find_state("st"), State{256});
}

TEST(PomdpCorpusValues, Ejs2LastRewardWins) {
  // R : 0 : 0 : * : * -4, later R : 0 : 0 : * : * 0.
  const TabularModel m = read_model_file(data_path("edge/ejs2.POMDP")).model;
  EXPECT_DOUBLE_EQ(m.expected_reward(State{0}, Action{0}), 0.0);
  EXPECT_DOUBLE_EQ(m.expected_reward(State{1}, Action{0}), 4.0);
  EXPECT_DOUBLE_EQ(m.expected_reward(State{1}, Action{1}), 3.0);
  EXPECT_DOUBLE_EQ(m.expected_reward(State{0}, Action{1}), 0.0);
}

TEST(PomdpCorpusValues, Ejs3CostsAreNegated) {
  const TabularModel m = read_model_file(data_path("edge/ejs3.POMDP")).model;
  EXPECT_DOUBLE_EQ(m.expected_reward(State{0}, Action{0}), -4.0);
  EXPECT_DOUBLE_EQ(m.expected_reward(State{1}, Action{0}), 4.0);
  EXPECT_DOUBLE_EQ(m.expected_reward(State{1}, Action{1}), 3.0);
}

TEST(PomdpCorpusValues, Ejs1RewardDependsOnTheNextState) {
  // R: Manufacture : * : none-bad : * 1.00, one-bad 0.50, two-bad 0.25;
  // from one-bad, T(Manufacture) is 0 0.9 0.1.
  const TabularModel m = read_model_file(data_path("edge/ejs1.POMDP")).model;
  const Action manufacture = action(m, "Manufacture");
  EXPECT_NEAR(m.expected_reward(state(m, "one-bad"), manufacture), 0.9 * 0.5 + 0.1 * 0.25, 1e-12);
  EXPECT_NEAR(m.expected_reward(state(m, "none-bad"), manufacture),
              0.81 * 1.0 + 0.18 * 0.5 + 0.01 * 0.25, 1e-12);
  EXPECT_DOUBLE_EQ(m.expected_reward(state(m, "two-bad"), action(m, "Inspect")), -2.5);
}

TEST(PomdpCorpusValues, UavSearchSharedNamesAndStartState) {
  // `n` is an action and an observation; start: 0 0 0 0 0 0 1 0 is state g.
  const TabularModel m =
      read_model_file(data_path("edge/uav-search.raissa-bravo.orig.POMDP")).model;
  EXPECT_EQ(m.find_action("n"), Action{0});
  EXPECT_EQ(m.find_observation("n"), Observation{1});
  EXPECT_THAT(start_of(m), ::testing::ElementsAre(0, 0, 0, 0, 0, 0, 1, 0));
  // R: * : * : * : y 1.0, and O: * : g : y 0.0625 after any move into g.
  EXPECT_DOUBLE_EQ(m.transition_probability(state(m, "d"), action(m, "s"), state(m, "g")), 1.0);
  EXPECT_DOUBLE_EQ(m.expected_reward(state(m, "d"), action(m, "s")), 0.0625);
}

TEST(PomdpCorpusValues, ThreeStateStartRenormalised) {
  const LoadedModel r = read_model_file(data_path("edge/three_state.pomdp"));
  for (const double p : r.model.start_belief()) EXPECT_NEAR(p, 1.0 / 3.0, 1e-10);
  EXPECT_TRUE(r.model.start_renormalised());
}

}  // namespace
}  // namespace abt::pomdp_file
