// write_pomdp then parse_pomdp gives back the same model: for every file of
// the corpus that loads, for models whose names cannot be written, for
// rewards that depend on the outcome, and for an MDP.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>
#include <vector>

#include "abt/pomdp_file/read.hpp"
#include "abt/pomdp_file/write.hpp"
#include "pomdp_file/corpus.hpp"

namespace abt::pomdp_file {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

/// Every file of the corpus but the three illegal ones (`values: rewards`,
/// no discount), whose messages pomdp_corpus_test checks.
std::vector<std::string> corpus_files() {
  const std::vector<std::string> illegal = {"edge/ejs4.POMDP", "edge/ejs5.POMDP",
                                            "edge/ejs6.POMDP"};
  std::vector<std::string> files;
  for (const char* folder : {"pomdp", "pomdpx", "edge"}) {
    for (const auto& entry : std::filesystem::directory_iterator(test::data_path(folder))) {
      const std::string file = std::string(folder) + "/" + entry.path().filename().string();
      if (std::find(illegal.begin(), illegal.end(), file) == illegal.end()) files.push_back(file);
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

class RoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(RoundTrip, WritingAndReadingGivesTheSameModel) {
  const std::string path = test::data_path(GetParam());
  const LoadedModel loaded = read_model_file(path);
  const std::string text = to_pomdp_text(loaded.model);
  const LoadedModel again = parse_pomdp(text, GetParam() + " (written)");
  EXPECT_TRUE(again.model == loaded.model);
  // A written model needs no repair when read: nothing to warn about.
  EXPECT_TRUE(again.warnings.empty()) << again.warnings.front().to_string();
  // And writing is stable.
  EXPECT_EQ(to_pomdp_text(again.model), text);
}

std::string test_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string name;
  for (const char c : info.param) {
    name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(Corpus, RoundTrip, ::testing::ValuesIn(corpus_files()), test_name);

TEST(RoundTripDetails, NamesThatAreNotIdentifiersAreWrittenAsCounts) {
  TabularDefinition d;
  d.state_names = {"s 0", "start"};  // a space; a reserved word
  d.action_names = {"go"};
  d.observation_names = {"1st", "2nd"};  // not starting with a letter
  d.discount = 0.5;
  d.start = {1.0, 0.0};
  d.transitions = {{{1, 1.0}}, {{0, 0.5}, {1, 0.5}}};
  d.observations = {{{0, 1.0}}, {{1, 1.0}}};
  d.reward = [](std::uint32_t, std::uint32_t s, std::uint32_t, std::uint32_t) {
    return s == 0 ? -2.5 : 1e-7;
  };
  const TabularModel model(d);
  const std::string text = to_pomdp_text(model);
  EXPECT_THAT(text, HasSubstr("states: 2\n"));
  EXPECT_THAT(text, HasSubstr("actions: go\n"));
  EXPECT_THAT(text, HasSubstr("observations: 2\n"));
  const TabularModel again = parse_pomdp(text, "written").model;
  // The same tables under the count's names.
  d.state_names = {"0", "1"};
  d.observation_names = {"0", "1"};
  EXPECT_TRUE(again == TabularModel(d));
  EXPECT_EQ(again.expected_reward(State{1}, Action{0}), 1e-7);
}

TEST(RoundTripDetails, RewardsOfEachOutcomeAreWrittenWhereTheyCanBePaid) {
  const std::string source = R"(
discount: 0.9
values: reward
states: a b
actions: x
observations: u v
T: x : a : a 0.5
T: x : a : b 0.5
T: x : b : b 1
O: x : * : u 0.25
O: x : * : v 0.75
R: x : * : * : * 1
R: x : a : b : v 3.5
R: x : b : a : u 99
)";
  const TabularModel model = parse_pomdp(source, "snippet").model;
  ASSERT_TRUE(model.reward_depends_on_outcome(State{0}, Action{0}));
  // R(b, x, a, u) = 99 can never be paid (T(a | b, x) = 0): it is not kept.
  EXPECT_FALSE(model.reward_depends_on_outcome(State{1}, Action{0}));
  const std::string text = to_pomdp_text(model);
  EXPECT_THAT(text, HasSubstr("R: x : a : b : v 3.5\n"));
  EXPECT_THAT(text, Not(HasSubstr("99")));
  EXPECT_TRUE(parse_pomdp(text, "written").model == model);
}

TEST(RoundTripDetails, AnMdpIsWrittenAsTheFullyObservedPomdpItWasReadAs) {
  const std::string source = R"(
discount: 0.8
values: cost
states: 3
actions: left right
start: 1
T: left identity
T: right : * : 2 1
R: right : * : 2 4
)";
  const LoadedModel loaded = parse_pomdp(source, "mdp");
  EXPECT_EQ(loaded.model.observation_count(), 3u);
  EXPECT_EQ(loaded.model.start_belief()[1], 1.0);
  EXPECT_EQ(loaded.model.expected_reward(State{0}, Action{1}), -4.0);
  const std::string text = to_pomdp_text(loaded.model);
  EXPECT_THAT(text, HasSubstr("observations: 3\n"));
  EXPECT_TRUE(parse_pomdp(text, "written").model == loaded.model);
}

}  // namespace
}  // namespace abt::pomdp_file
