#include "abt_bench/problems.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "abt/errors.hpp"
#include "abt/random.hpp"

namespace {

using namespace abt::bench;

const ProblemInfo& info(std::string_view name) {
  const Problem* p = find_problem(name);
  EXPECT_NE(p, nullptr) << name;
  return p->info;
}

TEST(BenchProblems, TableHasTheClassicProblems) {
  const auto infos = problem_infos();
  ASSERT_EQ(infos.size(), problems().size());
  for (const char* name : {"tiger", "tag", "rocksample"}) {
    EXPECT_NE(find_problem(name), nullptr) << name;
    EXPECT_NE(abt::bench::find_problem(infos, name), nullptr) << name;
  }
  EXPECT_EQ(find_problem("lasertag"), nullptr);
}

TEST(BenchProblems, TagRunsWithTapirsSettings) {
  const ProblemDefaults& d = info("tag").defaults;
  EXPECT_EQ(d.exploration, 10.0);
  EXPECT_EQ(d.max_depth, 90u);
  EXPECT_TRUE(d.horizon_from_start);
  EXPECT_EQ(d.min_particles, 5000u);
  EXPECT_EQ(d.leaf, abt::LeafValuation::automatic);
  EXPECT_EQ(d.max_steps, 90u);
  EXPECT_TRUE(info("tag").sizes.empty());
}

TEST(BenchProblems, RockSampleRunsWithTapirsSettings) {
  const ProblemInfo& rs = info("rocksample");
  EXPECT_EQ(rs.defaults.exploration, 5.0);
  EXPECT_EQ(rs.defaults.max_depth, 90u);
  EXPECT_FALSE(rs.defaults.horizon_from_start);
  EXPECT_EQ(rs.defaults.min_particles, 1000u);
  EXPECT_EQ(rs.defaults.max_steps, 150u);
  ASSERT_EQ(rs.sizes.size(), 3u);
  EXPECT_EQ(rs.sizes[0], (Size{7, 8}));  // the default
  EXPECT_EQ(rs.sizes[1], (Size{11, 11}));
  EXPECT_EQ(rs.sizes[2], (Size{15, 15}));
}

TEST(BenchProblems, TigerIsTheInfiniteHorizonVersion) {
  const ProblemInfo& t = info("tiger");
  EXPECT_EQ(t.defaults.max_steps, 100u);
  EXPECT_FALSE(t.defaults.horizon_from_start);
  EXPECT_TRUE(t.sizes.empty());
}

TEST(BenchProblems, EverySupportedSizeBuilds) {
  const Problem* rs = find_problem("rocksample");
  BenchConfig c;
  c.problem = "rocksample";
  c.episodes = 10;
  for (const Size& size : rs->info.sizes) {
    const BenchModel model = rs->load(ModelRequest{size, {}});
    EXPECT_EQ(model.defaults.exploration, rs->info.defaults.exploration);
    EXPECT_TRUE(model.facts.is_null());
    EXPECT_TRUE(model.warnings.empty());
    EXPECT_NO_THROW((void)model.prepare(resolve_settings(c, model.defaults))) << to_string(size);
  }
  EXPECT_THROW((void)rs->load(ModelRequest{Size{9, 9}, {}}), abt::InvalidArgument);
}

TEST(BenchProblems, SameSeedSameRun) {
  for (const char* name : {"tiger", "tag", "rocksample"}) {
    const Problem* p = find_problem(name);
    BenchConfig c;
    c.problem = name;
    c.episodes = 50;
    c.max_steps = 15;
    c.min_particles = 200;
    ModelRequest request;
    if (!p->info.sizes.empty()) request.size = p->info.sizes.front();
    const BenchModel model = p->load(request);
    const EpisodeRunner runner = model.prepare(resolve_settings(c, model.defaults));
    const auto a = runner.run(abt::derive_seed(3, 0));
    const auto b = runner.run(abt::derive_seed(3, 0));
    EXPECT_EQ(a.discounted_return, b.discounted_return) << name;
    EXPECT_EQ(a.steps, b.steps) << name;
    EXPECT_LE(a.steps, 15u) << name;
    ASSERT_FALSE(a.records.empty()) << name;
    EXPECT_EQ(a.records.front().episodes, 50u) << name;
  }
}

TEST(BenchProblems, TigerHasAReferenceValue) {
  const Problem* p = find_problem("tiger");
  BenchConfig c;
  c.problem = "tiger";
  c.episodes = 10;
  const BenchModel model = p->load(ModelRequest{});
  EXPECT_TRUE(model.details.empty());
  const EpisodeRunner runner = model.prepare(resolve_settings(c, model.defaults));
  EXPECT_NE(runner.reference.find("V*(b0) = 19.3"), std::string::npos) << runner.reference;
}

TEST(BenchRun, TigerBenchmarkPrintsTheTableAndWritesJson) {
  const std::string path = ::testing::TempDir() + "abt_bench_run_test.jsonl";
  std::remove(path.c_str());
  BenchConfig c;
  c.problem = "tiger";
  c.runs = 2;
  c.episodes = 20;
  c.max_steps = 10;
  c.progress = false;
  c.per_run = true;
  c.json_path = path;
  std::ostringstream out, err;
  EXPECT_EQ(run_benchmark(c, out, err), 0);
  EXPECT_TRUE(err.str().empty()) << err.str();
  const std::string text = out.str();
  for (const char* expected : {"tiger", "discounted return", " ± ", "episodes", "peak tree",
                               "peak resident memory", "2 step limit", "V*(b0)"}) {
    EXPECT_NE(text.find(expected), std::string::npos) << expected << "\n" << text;
  }
  std::ifstream in(path);
  std::size_t lines = 0;
  for (std::string line; std::getline(in, line);) {
    const auto j = nlohmann::json::parse(line);
    EXPECT_EQ(j.at("run"), lines);
    EXPECT_EQ(j.at("seed").get<std::uint64_t>(), abt::derive_seed(0, lines));
    ++lines;
  }
  EXPECT_EQ(lines, 2u);
  std::remove(path.c_str());
}

TEST(BenchRun, UnknownProblemIsAUsageError) {
  BenchConfig c;
  c.problem = "nope";
  c.episodes = 1;
  std::ostringstream out, err;
  EXPECT_THROW((void)run_benchmark(c, out, err), UsageError);
}

// ---- the file row ------------------------------------------------------------------------

TEST(BenchFileDefaults, DepthAndStepsFollowTheDiscount) {
  EXPECT_EQ(depth_for_discount(0.95), 90u);  // 0.95^89 = 1.04%, 0.95^90 = 0.99%
  EXPECT_EQ(depth_for_discount(0.75), 17u);  // 0.75^16 = 1.002%
  EXPECT_EQ(depth_for_discount(0.5), 7u);
  EXPECT_EQ(depth_for_discount(0.1), 2u);  // 0.1^2 is 1% exactly, not 1% and a rounding error
  EXPECT_EQ(depth_for_discount(0.01), 1u);
  EXPECT_EQ(depth_for_discount(0.001), 1u);
  EXPECT_EQ(depth_for_discount(0.999), 1000u);  // 4603 without the cap
  EXPECT_EQ(depth_for_discount(1.0), 100u);
}

TEST(BenchFileDefaults, ExplorationIsTheRewardSpan) {
  const ProblemDefaults d = file_defaults(0.95, abt::RewardRange{-100.0, 10.0});
  EXPECT_EQ(d.exploration, 110.0);
  EXPECT_EQ(d.max_depth, 90u);
  EXPECT_EQ(d.max_steps, 90u);
  EXPECT_FALSE(d.horizon_from_start);
  EXPECT_EQ(d.min_particles, 1000u);
  EXPECT_EQ(d.leaf, abt::LeafValuation::automatic);

  const ProblemDefaults flat = file_defaults(1.0, abt::RewardRange{3.0, 3.0});
  EXPECT_EQ(flat.exploration, 1.0);
  EXPECT_EQ(flat.max_depth, 100u);
  EXPECT_EQ(flat.max_steps, 100u);
  EXPECT_TRUE(flat.horizon_from_start);  // a 100-step problem: plan only what is left
}

/// The file row, or nullptr (and the test skipped) when abt::pomdp_file is not built.
const Problem* file_row() { return find_problem("file"); }

std::string data_file(const std::string& name) {
  return std::string(ABT_BENCH_POMDP_DATA_DIR) + "/" + name;
}

TEST(BenchFileRow, NeedsAFileAndTakesNoChanges) {
  const Problem* p = file_row();
  if (p == nullptr) GTEST_SKIP() << "built without abt::pomdp_file";
  EXPECT_TRUE(p->info.takes_file);
  EXPECT_FALSE(p->info.supports_changes);
  EXPECT_TRUE(p->info.sizes.empty());
  EXPECT_NE(p->info.model_defaults.find("discount^d <= 0.01"), std::string::npos);
  EXPECT_THROW((void)p->load(ModelRequest{}), UsageError);
  for (const char* name : {"tiger", "tag", "rocksample"}) EXPECT_FALSE(info(name).takes_file);
}

TEST(BenchFileRow, ReadsACassandraFileAndTakesItsDefaults) {
  const Problem* p = file_row();
  if (p == nullptr) GTEST_SKIP() << "built without abt::pomdp_file";
  const BenchModel model = p->load(ModelRequest{{}, data_file("pomdp/tiger.95.POMDP")});
  EXPECT_EQ(model.details, "|S| 2, |A| 3, |O| 2, discount 0.95");
  EXPECT_TRUE(model.warnings.empty());
  EXPECT_EQ(model.defaults.exploration, 110.0);  // rewards from -100 to +10
  EXPECT_EQ(model.defaults.max_depth, 90u);
  EXPECT_EQ(model.defaults.max_steps, 90u);
  EXPECT_EQ(model.facts.at("states"), 2);
  EXPECT_EQ(model.facts.at("actions"), 3);
  EXPECT_EQ(model.facts.at("observations"), 2);
  EXPECT_EQ(model.facts.at("discount"), 0.95);
  EXPECT_EQ(model.facts.at("reward_min"), -100.0);
  EXPECT_EQ(model.facts.at("reward_max"), 10.0);
  EXPECT_FALSE(model.prepare_with_changes);

  BenchConfig c;
  c.problem = "file";
  c.file_path = data_file("pomdp/tiger.95.POMDP");
  c.episodes = 50;
  c.max_steps = 15;
  const EpisodeRunner runner = model.prepare(resolve_settings(c, model.defaults));
  // Opening the right door every step: 10 / (1 - 0.95).
  EXPECT_NE(runner.reference.find("V_MDP(b0) = 200.00"), std::string::npos) << runner.reference;
  const auto a = runner.run(abt::derive_seed(3, 0));
  const auto b = runner.run(abt::derive_seed(3, 0));
  EXPECT_EQ(a.discounted_return, b.discounted_return);
  EXPECT_EQ(a.steps, 15u);  // Tiger never ends
}

TEST(BenchFileRow, ReadsAPomdpxFile) {
  const Problem* p = file_row();
  if (p == nullptr) GTEST_SKIP() << "built without abt::pomdp_file";
  const BenchModel model = p->load(ModelRequest{{}, data_file("pomdpx/Tiger.pomdpx")});
  EXPECT_EQ(model.details, "|S| 2, |A| 3, |O| 2, discount 0.95");
  EXPECT_EQ(model.defaults.exploration, 110.0);
  EXPECT_EQ(model.defaults.max_depth, 90u);
}

TEST(BenchFileRow, AMalformedFileIsAParseErrorWithItsPlace) {
  const Problem* p = file_row();
  if (p == nullptr) GTEST_SKIP() << "built without abt::pomdp_file";
  try {
    (void)p->load(ModelRequest{{}, data_file("edge/ejs4.POMDP")});
    FAIL() << "ejs4.POMDP (values: rewards) was accepted";
  } catch (const abt::InvalidArgument& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("ejs4.POMDP:3:"), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST(BenchFileRow, BenchmarkNamesTheFileAndWritesItToJson) {
  if (file_row() == nullptr) GTEST_SKIP() << "built without abt::pomdp_file";
  const std::string path = ::testing::TempDir() + "abt_bench_file_test.jsonl";
  std::remove(path.c_str());
  BenchConfig c;
  c.problem = "file";
  c.file_path = data_file("pomdp/tiger.95.POMDP");
  c.runs = 2;
  c.episodes = 20;
  c.max_steps = 10;
  c.exploration = 50.0;  // the user's settings win over the file's
  c.progress = false;
  c.json_path = path;
  std::ostringstream out, err;
  EXPECT_EQ(run_benchmark(c, out, err), 0);
  EXPECT_TRUE(err.str().empty()) << err.str();
  const std::string text = out.str();
  for (const std::string& expected :
       {std::string("file tiger.95.POMDP (|S| 2, |A| 3, |O| 2, discount 0.95)"), c.file_path,
        std::string("exploration 50, max depth 90 from the current belief"),
        std::string("at most 10 steps"), std::string("V_MDP(b0) = 200.00")}) {
    EXPECT_NE(text.find(expected), std::string::npos) << expected << "\n" << text;
  }
  std::ifstream in(path);
  std::size_t lines = 0;
  for (std::string line; std::getline(in, line); ++lines) {
    const auto j = nlohmann::json::parse(line);
    EXPECT_EQ(j.at("problem"), "file");
    EXPECT_EQ(j.at("file"), c.file_path);
    EXPECT_EQ(j.at("model").at("states"), 2);
    EXPECT_EQ(j.at("options").at("exploration"), 50.0);
    EXPECT_EQ(j.at("options").at("max_depth"), 90);
  }
  EXPECT_EQ(lines, 2u);
  std::remove(path.c_str());
}

TEST(BenchFileRow, WarningsGoToStderrBeforeTheRuns) {
  if (file_row() == nullptr) GTEST_SKIP() << "built without abt::pomdp_file";
  BenchConfig c;
  c.problem = "file";
  c.file_path = data_file("pomdp/bridge-repair.POMDP");  // values: cost
  c.runs = 1;
  c.episodes = 20;
  c.max_steps = 3;
  c.progress = false;
  std::ostringstream out, err;
  EXPECT_EQ(run_benchmark(c, out, err), 0);
  EXPECT_EQ(err.str().rfind("abt-bench: warning: " + c.file_path + ":", 0), 0u) << err.str();
  EXPECT_EQ(err.str().back(), '\n');
  // Undiscounted: 100 steps, the solver planning those that are left.
  EXPECT_NE(out.str().find("max depth 100 from the initial belief"), std::string::npos)
      << out.str();
  EXPECT_NE(out.str().find("V_MDP(b0) = "), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("the fully observed value of 100 steps"), std::string::npos)
      << out.str();
}

TEST(BenchFileRow, FileAndProblemMustAgree) {
  BenchConfig c;
  c.episodes = 1;
  std::ostringstream out, err;
  c.problem = "tiger";
  c.file_path = "x.pomdp";
  EXPECT_THROW((void)run_benchmark(c, out, err), UsageError);
  if (file_row() == nullptr) return;
  c.problem = "file";
  c.file_path.clear();
  EXPECT_THROW((void)run_benchmark(c, out, err), UsageError);
  c.file_path = data_file("pomdp/tiger.95.POMDP");
  c.changes_path = "changes.json";
  EXPECT_THROW((void)run_benchmark(c, out, err), UsageError);
}

}  // namespace
