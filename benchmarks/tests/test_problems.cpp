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
  const Settings s = resolve_settings(c, rs->info.defaults);
  for (const Size& size : rs->info.sizes) {
    EXPECT_NO_THROW((void)rs->prepare(size, s)) << to_string(size);
  }
  EXPECT_THROW((void)rs->prepare(Size{9, 9}, s), abt::InvalidArgument);
}

TEST(BenchProblems, SameSeedSameRun) {
  for (const char* name : {"tiger", "tag", "rocksample"}) {
    const Problem* p = find_problem(name);
    BenchConfig c;
    c.problem = name;
    c.episodes = 50;
    c.max_steps = 15;
    c.min_particles = 200;
    const Settings s = resolve_settings(c, p->info.defaults);
    const auto size = p->info.sizes.empty() ? std::optional<Size>{} : p->info.sizes.front();
    const EpisodeRunner runner = p->prepare(size, s);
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
  const EpisodeRunner runner = p->prepare(std::nullopt, resolve_settings(c, p->info.defaults));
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

}  // namespace
