#include "abt_bench/report.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "abt/support/json_lines.hpp"

namespace {

using namespace abt::bench;

abt::StepRecord record(std::size_t episodes, std::size_t steps, double cpu, double wall,
                       std::size_t nodes, std::size_t entries,
                       abt::UpdateStatus update = abt::UpdateStatus::ok) {
  abt::StepRecord r;
  r.episodes = episodes;
  r.model_steps = steps;
  // Planning takes nine tenths of each step, the update the rest.
  r.plan_cpu_seconds = 0.9 * cpu;
  r.plan_wall_seconds = 0.9 * wall;
  r.cpu_seconds = cpu;
  r.wall_seconds = wall;
  r.tree.belief_nodes = nodes;
  r.tree.history_entries = entries;
  r.tree.bytes = entries * 10;
  r.update = update;
  return r;
}

abt::EpisodeResult episode() {
  abt::EpisodeResult e;
  e.discounted_return = 4.5;
  e.undiscounted_return = 6.0;
  e.steps = 3;
  e.end = abt::EpisodeEnd::terminal;
  e.records = {record(100, 400, 0.10, 0.11, 50, 500),
               record(200, 900, 0.20, 0.22, 80, 700, abt::UpdateStatus::replenished),
               record(300, 1100, 0.30, 0.33, 60, 900, abt::UpdateStatus::unseen_observation)};
  return e;
}

TEST(BenchReport, FiguresOfAnEpisodeSumTheStepsAndKeepThePeaks) {
  const RunFigures f = figures_of(episode(), 4, 99);
  EXPECT_EQ(f.run, 4u);
  EXPECT_EQ(f.seed, 99u);
  EXPECT_EQ(f.steps, 3u);
  EXPECT_EQ(f.end, abt::EpisodeEnd::terminal);
  EXPECT_EQ(f.episodes, 600u);
  EXPECT_EQ(f.model_steps, 2400u);
  EXPECT_NEAR(f.cpu_seconds, 0.6, 1e-12);
  EXPECT_NEAR(f.wall_seconds, 0.66, 1e-12);
  EXPECT_EQ(f.peak_belief_nodes, 80u);
  EXPECT_EQ(f.peak_history_entries, 900u);
  EXPECT_EQ(f.peak_tree_bytes, 9000u);
  EXPECT_EQ(f.replenished, 1u);
  EXPECT_EQ(f.unseen_observations, 1u);
  EXPECT_NEAR(f.plan_cpu_seconds, 0.54, 1e-12);
  EXPECT_EQ(seconds_on(f, Clock::wall), f.plan_wall_seconds);
  EXPECT_EQ(seconds_on(f, Clock::cpu), f.plan_cpu_seconds);
}

TEST(BenchReport, CountsUpdatesLeftShortOfParticles) {
  abt::EpisodeResult e = episode();
  e.records.push_back(record(10, 20, 0.01, 0.01, 5, 50, abt::UpdateStatus::short_of_particles));
  const RunFigures f = figures_of(e, 0, 1);
  EXPECT_EQ(f.short_of_particles, 1u);
  EXPECT_EQ(f.replenished, 1u);
  const std::vector<RunFigures> runs{f, f};
  EXPECT_EQ(summarize_runs(runs, Clock::cpu).short_of_particles, 2u);
}

TEST(BenchReport, SummaryPoolsTimesAndCountsEnds) {
  RunFigures a = figures_of(episode(), 0, 1);
  RunFigures b = a;
  b.run = 1;
  b.discounted_return = 6.5;
  b.end = abt::EpisodeEnd::depleted;
  b.max_rss_bytes = 1 << 20;
  const std::vector<RunFigures> runs{a, b};

  const BenchSummary s = summarize_runs(runs, Clock::cpu);
  EXPECT_EQ(s.runs, 2u);
  EXPECT_DOUBLE_EQ(s.discounted_return.mean, 5.5);
  EXPECT_DOUBLE_EQ(s.discounted_return.standard_error, 1.0);  // sd sqrt(2), n 2
  EXPECT_DOUBLE_EQ(s.undiscounted_return.mean, 6.0);
  EXPECT_NEAR(s.cpu_ms_per_step, 200.0, 1e-9);   // 1.2 s over 6 steps
  EXPECT_NEAR(s.wall_ms_per_step, 220.0, 1e-9);
  EXPECT_NEAR(s.episodes_per_step, 200.0, 1e-9);
  EXPECT_NEAR(s.plan_cpu_ms_per_step, 180.0, 1e-9);
  // Rates count planning time only: 1200 episodes over 1.08 CPU seconds.
  EXPECT_NEAR(s.episodes_per_second, 1200.0 / 1.08, 1e-9);
  EXPECT_NEAR(s.model_steps_per_second, 4800.0 / 1.08, 1e-9);
  EXPECT_EQ(s.peak_history_entries, 900u);
  EXPECT_EQ(s.max_rss_bytes, 1u << 20);
  EXPECT_EQ(s.ends[static_cast<std::size_t>(abt::EpisodeEnd::terminal)], 1u);
  EXPECT_EQ(s.ends[static_cast<std::size_t>(abt::EpisodeEnd::depleted)], 1u);

  const BenchSummary wall = summarize_runs(runs, Clock::wall);
  EXPECT_NEAR(wall.episodes_per_second, 1200.0 / (0.9 * 1.32), 1e-9);

  ReportHeader header;
  header.problem = "grid(7,8)";
  header.settings = "exploration 5";
  header.budget = "100 episodes per step";
  header.reference = "V = 1";
  const std::string text = render_summary(header, s);
  EXPECT_NE(text.find("grid(7,8)"), std::string::npos) << text;
  EXPECT_NE(text.find("5.50 ± 1.00"), std::string::npos) << text;
  EXPECT_NE(text.find("200 ms CPU (counted), 220 ms wall"), std::string::npos) << text;
  EXPECT_NE(text.find("1 terminal, 1 depleted"), std::string::npos) << text;
  EXPECT_NE(text.find("1.00 MiB"), std::string::npos) << text;
  EXPECT_NE(text.find("V = 1"), std::string::npos) << text;
  EXPECT_EQ(text.find("file "), std::string::npos) << text;  // only with --file

  header.problem = "file Tiger.pomdp (|S| 2, |A| 3, |O| 2, discount 0.95)";
  header.file = "data/Tiger.pomdp";
  const std::string with_file = render_summary(header, s);
  EXPECT_NE(with_file.find("problem                file Tiger.pomdp (|S| 2"), std::string::npos)
      << with_file;
  EXPECT_NE(with_file.find("\nfile                   data/Tiger.pomdp\n"), std::string::npos)
      << with_file;

  const std::string rows = render_runs(runs, Clock::cpu);
  EXPECT_NE(rows.find("depleted"), std::string::npos) << rows;
  EXPECT_NE(rows.find("cpu ms/step"), std::string::npos) << rows;
}

TEST(BenchReport, SummaryOfZeroStepsHasNoRates) {
  abt::EpisodeResult e;
  const std::vector<RunFigures> runs{figures_of(e, 0, 0)};
  const BenchSummary s = summarize_runs(runs, Clock::cpu);
  EXPECT_TRUE(std::isnan(s.cpu_ms_per_step));
  EXPECT_TRUE(std::isnan(s.episodes_per_second));
  EXPECT_TRUE(std::isnan(s.discounted_return.standard_error));
}

TEST(BenchReport, JsonRecordHoldsSeedOptionsVersionAndFigures) {
  BenchConfig config;
  config.problem = "grid";
  config.size = Size{7, 8};
  config.runs = 2;
  config.episodes = 100;
  config.seed = 5;
  ProblemDefaults defaults;
  const Settings settings = resolve_settings(config, defaults);
  RunFigures f = figures_of(episode(), 1, 12345678901234567890ULL);
  f.max_rss_bytes = 4096;

  const nlohmann::json j = run_record(config, settings, f);
  EXPECT_FALSE(j.at("abt_version").get<std::string>().empty());
  EXPECT_EQ(j.at("problem"), "grid");
  EXPECT_EQ(j.at("size"), nlohmann::json::array({7, 8}));
  EXPECT_EQ(j.at("run"), 1);
  EXPECT_EQ(j.at("seed").get<std::uint64_t>(), 12345678901234567890ULL);
  const auto& o = j.at("options");
  EXPECT_EQ(o.at("base_seed"), 5);
  EXPECT_EQ(o.at("episodes"), 100);
  EXPECT_TRUE(o.at("time_ms").is_null());
  EXPECT_EQ(o.at("clock"), "cpu");
  EXPECT_EQ(o.at("exploration"), settings.solver.exploration);
  EXPECT_EQ(o.at("min_particles"), settings.solver.min_particles);
  EXPECT_EQ(o.at("leaf"), "auto");
  const auto& r = j.at("result");
  EXPECT_EQ(r.at("discounted_return"), 4.5);
  EXPECT_EQ(r.at("end"), "terminal");
  EXPECT_EQ(r.at("episodes"), 600);
  EXPECT_EQ(r.at("model_steps"), 2400);
  EXPECT_NEAR(r.at("episodes_per_second").get<double>(), 600.0 / 0.54, 1e-9);
  EXPECT_EQ(r.at("peak_history_entries"), 900);
  EXPECT_EQ(r.at("max_rss_bytes"), 4096);
  EXPECT_TRUE(j.at("file").is_null());
  EXPECT_TRUE(j.at("model").is_null());

  std::ostringstream line;
  abt::support::JsonLines(line).write(j);
  const std::string text = line.str();
  EXPECT_EQ(text.find('\n'), text.size() - 1);
  EXPECT_EQ(nlohmann::json::parse(text), j);
}

TEST(BenchReport, JsonRecordNamesTheModelFile) {
  BenchConfig config;
  config.problem = "file";
  config.file_path = "data/Tiger.pomdp";
  config.episodes = 100;
  const Settings settings = resolve_settings(config, ProblemDefaults{});
  const nlohmann::json model = {{"states", 2}, {"discount", 0.95}};
  const nlohmann::json j = run_record(config, settings, figures_of(episode(), 0, 1), model);
  EXPECT_EQ(j.at("problem"), "file");
  EXPECT_EQ(j.at("file"), "data/Tiger.pomdp");
  EXPECT_TRUE(j.at("size").is_null());
  EXPECT_EQ(j.at("model"), model);
}

TEST(BenchReport, UnwritableJsonFileIsAUsageError) {
  try {
    (void)open_json_file("/nonexistent-abt-dir/out.jsonl");
    FAIL() << "no exception";
  } catch (const UsageError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(
                  "--json '/nonexistent-abt-dir/out.jsonl' cannot be opened for appending: ", 0),
              0u)
        << e.what();
  }
}

TEST(BenchReport, PeakResidentMemoryIsKnownOnLinux) {
#if defined(__linux__)
  EXPECT_GT(peak_rss_bytes(), 1024u);
#else
  GTEST_SKIP() << "ru_maxrss is checked on Linux only";
#endif
}

}  // namespace
