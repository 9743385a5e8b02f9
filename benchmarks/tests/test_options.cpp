#include "abt_bench/options.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <vector>

namespace {

using namespace abt::bench;

/// A catalogue of its own, so that these tests do not depend on the real table.
std::vector<ProblemInfo> catalogue() {
  ProblemDefaults grid;
  grid.exploration = 5.0;
  grid.max_depth = 90;
  grid.min_particles = 1000;
  grid.max_steps = 150;
  ProblemDefaults chase;
  chase.exploration = 10.0;
  chase.horizon_from_start = true;
  chase.min_particles = 5000;
  chase.max_steps = 90;
  return {ProblemInfo{"chase", "no size", {}, chase},
          ProblemInfo{"grid", "sized", {{7, 8}, {11, 11}}, grid}};
}

ParseOutcome parse(std::vector<std::string> args) {
  const auto problems = catalogue();
  return parse_command_line(args, problems);
}

/// The error of a command line that must fail (and fail with status 2).
std::string error_of(std::vector<std::string> args) {
  const ParseOutcome out = parse(std::move(args));
  EXPECT_FALSE(out.config.has_value());
  EXPECT_NE(out.exit_code, 0);
  EXPECT_EQ(out.error.find('\n'), std::string::npos) << out.error;
  return out.error;
}

TEST(BenchOptions, MinimalCommandLineTakesTheDefaults) {
  const ParseOutcome out = parse({"--problem", "chase", "--episodes", "200"});
  ASSERT_TRUE(out.config) << out.error;
  const BenchConfig& c = *out.config;
  EXPECT_EQ(c.problem, "chase");
  EXPECT_EQ(c.runs, 10u);
  EXPECT_EQ(c.episodes, 200u);
  EXPECT_FALSE(c.time_ms);
  EXPECT_EQ(c.clock, Clock::cpu);
  EXPECT_EQ(c.seed, 0u);
  EXPECT_FALSE(c.size);
  EXPECT_FALSE(c.exploration);
  EXPECT_TRUE(c.json_path.empty());
}

TEST(BenchOptions, SizedProblemGetsItsFirstSizeByDefault) {
  const ParseOutcome out = parse({"--problem", "grid", "--time-ms", "100"});
  ASSERT_TRUE(out.config) << out.error;
  EXPECT_EQ(out.config->size, (Size{7, 8}));
  EXPECT_EQ(out.config->time_ms, 100.0);
  EXPECT_EQ(problem_label(*out.config), "grid(7,8)");
}

TEST(BenchOptions, EveryOptionIsRead) {
  const ParseOutcome out =
      parse({"--problem=grid", "--size", "11, 11", "--runs", "3", "--time-ms", "2.5", "--clock",
             "wall", "--seed", "18446744073709551615", "--max-steps", "40", "--json", "out.jsonl",
             "--exploration", "0.5", "--min-particles", "200", "--max-depth", "30", "--leaf",
             "rollout", "--per-run", "--no-progress"});
  ASSERT_TRUE(out.config) << out.error;
  const BenchConfig& c = *out.config;
  EXPECT_EQ(c.size, (Size{11, 11}));
  EXPECT_EQ(c.runs, 3u);
  EXPECT_EQ(c.time_ms, 2.5);
  EXPECT_EQ(c.clock, Clock::wall);
  EXPECT_EQ(c.seed, 18446744073709551615ULL);
  EXPECT_EQ(c.max_steps, 40u);
  EXPECT_EQ(c.json_path, "out.jsonl");
  EXPECT_EQ(c.exploration, 0.5);
  EXPECT_EQ(c.min_particles, 200u);
  EXPECT_EQ(c.max_depth, 30u);
  EXPECT_EQ(c.leaf, abt::LeafValuation::rollout);
  EXPECT_TRUE(c.per_run);
  EXPECT_FALSE(c.progress);
}

TEST(BenchOptions, BadValuesAreNamedInOneLine) {
  EXPECT_EQ(error_of({"--episodes", "10"}), "--problem is required: one of chase, grid");
  EXPECT_EQ(error_of({"--problem", "tigr", "--episodes", "10"}),
            "--problem 'tigr' is not a known problem; known: chase, grid");
  EXPECT_EQ(error_of({"--problem", "grid", "--size", "7x8", "--episodes", "10"}),
            "--size '7x8' is not of the form n,k (for example 7,8)");
  EXPECT_EQ(error_of({"--problem", "grid", "--size", "9,9", "--episodes", "10"}),
            "--size 9,9 is not supported by grid; supported: 7,8 11,11");
  EXPECT_EQ(error_of({"--problem", "chase", "--size", "7,8", "--episodes", "10"}),
            "--size '7,8' given, but chase has no size");
  EXPECT_EQ(error_of({"--problem", "chase", "--episodes", "10", "--time-ms", "5"}),
            "--episodes 10 and --time-ms 5 are both given; give exactly one planning budget per "
            "step");
  EXPECT_EQ(error_of({"--problem", "chase"}),
            "no planning budget: give --episodes E or --time-ms T (per step)");
  EXPECT_EQ(error_of({"--problem", "chase", "--runs", "0", "--episodes", "10"}),
            "--runs 0 is too small; it must be at least 1");
  EXPECT_EQ(error_of({"--problem", "chase", "--runs", "-3", "--episodes", "10"}),
            "--runs '-3' is not a whole number >= 1");
  EXPECT_EQ(error_of({"--problem", "chase", "--episodes", "0"}),
            "--episodes 0 is too small; it must be at least 1");
  EXPECT_EQ(error_of({"--problem", "chase", "--time-ms", "-5"}),
            "--time-ms -5 is out of range; it must be > 0");
  EXPECT_EQ(error_of({"--problem", "chase", "--time-ms", "soon"}), "--time-ms 'soon' is not a number");
  EXPECT_EQ(error_of({"--problem", "chase", "--episodes", "5", "--exploration", "-1"}),
            "--exploration -1 is out of range; it must be >= 0");
  EXPECT_EQ(error_of({"--problem", "chase", "--episodes", "5", "--min-particles", "0"}),
            "--min-particles 0 is too small; it must be at least 1");
  EXPECT_EQ(error_of({"--problem", "chase", "--episodes", "5", "--max-depth", "-2"}),
            "--max-depth '-2' is not a whole number >= 1");
  EXPECT_EQ(error_of({"--problem", "chase", "--episodes", "5", "--leaf", "best"}),
            "--leaf 'best' is not one of auto, heuristic, rollout");
  EXPECT_EQ(error_of({"--problem", "chase", "--episodes", "5", "--clock", "gpu"}),
            "--clock 'gpu' is not one of cpu, wall");
  EXPECT_EQ(error_of({"--problem", "chase", "--episodes", "5", "--seed", "-1"}),
            "--seed '-1' is not a whole number >= 0");
  EXPECT_EQ(error_of({"--problem", "chase", "--episodes", "5", "--json", ""}),
            "--json '' is not a file name");
}

TEST(BenchOptions, UnknownOptionFailsWithAHint) {
  const std::string error = error_of({"--problem", "chase", "--episodes", "5", "--frobnicate"});
  EXPECT_NE(error.find("--frobnicate"), std::string::npos) << error;
  EXPECT_NE(error.find("--help"), std::string::npos) << error;
}

TEST(BenchOptions, HelpAndListSucceedAndSayWhatTheClockIs) {
  const ParseOutcome help = parse({"--help"});
  EXPECT_FALSE(help.config);
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.output.find("std::clock"), std::string::npos);
  EXPECT_NE(help.output.find("--time-ms"), std::string::npos);
  EXPECT_NE(help.output.find("grid"), std::string::npos);

  const ParseOutcome list = parse({"--list"});
  EXPECT_EQ(list.exit_code, 0);
  EXPECT_NE(list.output.find("chase"), std::string::npos);
  EXPECT_NE(list.output.find("7,8 11,11"), std::string::npos);

  const ParseOutcome version = parse({"--version"});
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_EQ(version.output.rfind("abt-bench ", 0), 0u);
}

/// The catalogue with a row that reads its model from --file.
std::vector<ProblemInfo> catalogue_with_reader() {
  std::vector<ProblemInfo> problems = catalogue();
  ProblemInfo reader{"reader", "reads a file", {}, ProblemDefaults{}};
  reader.takes_file = true;
  reader.model_defaults = "exploration = the rewards' span";
  problems.push_back(reader);
  return problems;
}

ParseOutcome parse_with_reader(std::vector<std::string> args) {
  const auto problems = catalogue_with_reader();
  return parse_command_line(args, problems);
}

std::string reader_error_of(std::vector<std::string> args) {
  const ParseOutcome out = parse_with_reader(std::move(args));
  EXPECT_FALSE(out.config.has_value());
  EXPECT_EQ(out.exit_code, 2);
  EXPECT_EQ(out.error.find('\n'), std::string::npos) << out.error;
  return out.error;
}

TEST(BenchFileOption, FileIsReadAndNamesTheProblem) {
  ParseOutcome out =
      parse_with_reader({"--problem", "reader", "--file", "Tiger.pomdp", "--episodes", "5"});
  ASSERT_TRUE(out.config) << out.error;
  EXPECT_EQ(out.config->file_path, "Tiger.pomdp");
  EXPECT_FALSE(out.config->size);
  EXPECT_EQ(problem_label(*out.config), "reader Tiger.pomdp");

  // The label names the file without its folder; the path is kept as given.
  out = parse_with_reader(
      {"--problem", "reader", "--file=data/pomdpx/Tiger.pomdpx.gz", "--episodes", "5"});
  ASSERT_TRUE(out.config) << out.error;
  EXPECT_EQ(out.config->file_path, "data/pomdpx/Tiger.pomdpx.gz");
  EXPECT_EQ(problem_label(*out.config), "reader Tiger.pomdpx.gz");

  // Other problems have no file.
  out = parse_with_reader({"--problem", "chase", "--episodes", "5"});
  ASSERT_TRUE(out.config) << out.error;
  EXPECT_TRUE(out.config->file_path.empty());
  EXPECT_EQ(problem_label(*out.config), "chase");
}

TEST(BenchFileOption, MisuseIsNamedInOneLine) {
  EXPECT_EQ(reader_error_of({"--problem", "reader", "--episodes", "5"}),
            "--problem reader needs --file PATH: the .pomdp or .pomdpx file to solve");
  EXPECT_EQ(reader_error_of({"--problem", "reader", "--file", "", "--episodes", "5"}),
            "--file '' is not a file name");
  EXPECT_EQ(reader_error_of({"--problem", "chase", "--file", "Tiger.pomdp", "--episodes", "5"}),
            "--file 'Tiger.pomdp' given, but chase reads no file (--file goes with --problem "
            "reader)");
  EXPECT_EQ(reader_error_of({"--problem", "reader", "--file", "a.pomdp", "--size", "7,8",
                             "--episodes", "5"}),
            "--size '7,8' given, but reader has no size");
  // A build without a problem that reads files says so.
  EXPECT_EQ(error_of({"--problem", "chase", "--file", "Tiger.pomdp", "--episodes", "5"}),
            "--file 'Tiger.pomdp' given, but chase reads no file (no problem of this build "
            "does)");
}

TEST(BenchFileOption, ListAndHelpSayHowTheDefaultsFollowTheModel) {
  const ParseOutcome list = parse_with_reader({"--list"});
  EXPECT_EQ(list.exit_code, 0);
  EXPECT_NE(list.output.find("from model"), std::string::npos) << list.output;
  EXPECT_NE(list.output.find("\nreader: exploration = the rewards' span\n"), std::string::npos)
      << list.output;
  // The other rows keep their numbers.
  EXPECT_NE(list.output.find("90 from start"), std::string::npos) << list.output;

  const ParseOutcome help = parse_with_reader({"--help"});
  EXPECT_NE(help.output.find("--file"), std::string::npos) << help.output;
  EXPECT_NE(help.output.find("reader: exploration = the rewards' span"), std::string::npos)
      << help.output;
}

TEST(BenchOptions, SmallParsers) {
  EXPECT_EQ(parse_size("7,8"), (Size{7, 8}));
  EXPECT_EQ(parse_size(" 15 , 15 "), (Size{15, 15}));
  for (const char* bad : {"7", "7,", ",8", "a,b", "7,8,9", "-7,8", ""}) {
    EXPECT_THROW((void)parse_size(bad), UsageError) << bad;
  }
  EXPECT_EQ(parse_integer("--runs", "42", 1), 42u);
  EXPECT_THROW((void)parse_integer("--runs", "99999999999999999999999", 0), UsageError);
  EXPECT_THROW((void)parse_integer("--runs", "4.5", 0), UsageError);
  EXPECT_EQ(parse_number("--x", "1e3", true), 1000.0);
  EXPECT_EQ(parse_number("--x", "0", false), 0.0);
  EXPECT_THROW((void)parse_number("--x", "0", true), UsageError);
  EXPECT_THROW((void)parse_number("--x", "nan", false), UsageError);
  EXPECT_THROW((void)parse_number("--x", "inf", false), UsageError);
  EXPECT_THROW((void)parse_number("--x", "", false), UsageError);
}

TEST(BenchSettings, DefaultsOfTheProblem) {
  const auto problems = catalogue();
  BenchConfig c;
  c.problem = "chase";
  c.episodes = 300;
  const Settings s = resolve_settings(c, problems[0].defaults);
  EXPECT_EQ(s.solver.exploration, 10.0);
  EXPECT_EQ(s.solver.max_depth, 90u);
  EXPECT_EQ(s.solver.min_particles, 5000u);
  EXPECT_EQ(s.solver.initial_particles, 5000u);
  EXPECT_EQ(s.solver.leaf, abt::LeafValuation::automatic);
  EXPECT_TRUE(s.run.horizon_from_start);
  EXPECT_EQ(s.run.max_steps, 90u);
  EXPECT_EQ(s.run.budget.max_episodes, 300u);
  EXPECT_EQ(s.run.budget.cpu_time.count(), 0);
  EXPECT_EQ(s.run.budget.wall_time.count(), 0);
}

TEST(BenchSettings, OverridesAndTimeBudgets) {
  const auto problems = catalogue();
  BenchConfig c;
  c.problem = "grid";
  c.time_ms = 100.0;
  c.exploration = 2.0;
  c.max_depth = 20;
  c.min_particles = 50;
  c.max_steps = 7;
  c.leaf = abt::LeafValuation::heuristic;
  Settings s = resolve_settings(c, problems[1].defaults);
  EXPECT_EQ(s.solver.exploration, 2.0);
  EXPECT_EQ(s.solver.max_depth, 20u);
  EXPECT_EQ(s.solver.min_particles, 50u);
  EXPECT_EQ(s.solver.initial_particles, 50u);
  EXPECT_EQ(s.solver.leaf, abt::LeafValuation::heuristic);
  EXPECT_FALSE(s.run.horizon_from_start);
  EXPECT_EQ(s.run.max_steps, 7u);
  EXPECT_EQ(s.run.budget.max_episodes, 0u);
  EXPECT_EQ(s.run.budget.cpu_time, std::chrono::milliseconds(100));
  EXPECT_EQ(s.run.budget.wall_time.count(), 0);

  c.clock = Clock::wall;
  s = resolve_settings(c, problems[1].defaults);
  EXPECT_EQ(s.run.budget.wall_time, std::chrono::milliseconds(100));
  EXPECT_EQ(s.run.budget.cpu_time.count(), 0);
}

TEST(BenchOptions, Names) {
  EXPECT_EQ(name_of(Clock::cpu), "cpu");
  EXPECT_EQ(name_of(abt::LeafValuation::automatic), "auto");
  EXPECT_EQ(to_string(Size{11, 11}), "11,11");
}

}  // namespace
