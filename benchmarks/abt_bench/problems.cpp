#include "abt_bench/problems.hpp"

#include <algorithm>
#include <memory>
#include <utility>

#include "abt/models/classic.hpp"
#if ABT_BENCH_HAVE_SAR
#include "abt/sar/scenario.hpp"
#include "abt/sar/victim_search.hpp"
#endif
#include "abt/random.hpp"
#include "abt_bench/format.hpp"
#include "abt_bench/progress.hpp"
#include "abt_bench/report.hpp"
#include "abt_bench/version.hpp"

namespace abt::bench {

namespace {

/// A row for model type `Model`: `make(size)` builds the model, `reference(model)`
/// describes a value to compare with (or returns "").
template <class Model, class Make, class Reference>
Problem row(ProblemInfo info, Make make, Reference reference) {
  return Problem{std::move(info),
                 [make, reference](const std::optional<Size>& size, const Settings& settings) {
                   // Built once per benchmark and shared by the runs: a model is a
                   // const value, and RockSample's heuristic table is costly to build.
                   auto model = std::make_shared<const Model>(make(size));
                   EpisodeRunner runner;
                   runner.reference = reference(*model);
                   runner.run = [model, settings](std::uint64_t seed) {
                     return run_episode(*model, settings.solver, settings.run, seed);
                   };
                   return runner;
                 }};
}

constexpr auto no_reference = [](const auto&) { return std::string(); };

std::vector<Problem> make_table() {
  std::vector<Problem> table;

  // Tiger, infinite horizon (tiger.95.POMDP): the problem never ends, so a run
  // stops at 100 steps, where 0.95^100 = 0.6% of the value (about 0.1) is
  // left: far below the standard error of 100 runs (about 2).
  // The settings are ours (TAPIR has no Tiger; DESPOT's is another variant).
  // UCB constant 100, about the rewards' span (110): a sweep of 20, 50 and 100
  // at 20,000 episodes per step (40 runs of 100 steps each, seeds
  // derive_seed(7, i)) gave 19.6 +- 3.8, 20.7 +- 3.4 and 22.9 +- 1.8. Depth 90
  // from the current belief (0.95^90 = 1%); leaves take the model's heuristic
  // (200, the value with the tiger revealed for good). Two states need few
  // particles; 1000 is the solver's default.
  table.push_back(row<models::Tiger>(
      ProblemInfo{"tiger", "Tiger, infinite horizon (tiger.95.POMDP)", {},
                  ProblemDefaults{.exploration = 100.0,
                                  .max_depth = 90,
                                  .horizon_from_start = false,
                                  .min_particles = 1000,
                                  .leaf = LeafValuation::automatic,
                                  .max_steps = 100}},
      [](const std::optional<Size>&) { return models::Tiger(); },
      [](const models::Tiger& m) {
        return "V*(b0) = " + format_fixed(m.optimal_initial_value(), 2) +
               " (exact optimum; the mean should approach it)";
      }));

  // Tag, TAPIR's settings: UCB constant 10, depth 90 counted from the initial
  // belief (at step t the solver plans 90 - t ahead), at least 5000 particles,
  // TAPIR's chase heuristic at the leaves, 90 steps.
  table.push_back(row<models::Tag>(
      ProblemInfo{"tag", "Tag, TAPIR's 5 x 10 map (29 free cells)", {},
                  ProblemDefaults{.exploration = 10.0,
                                  .max_depth = 90,
                                  .horizon_from_start = true,
                                  .min_particles = 5000,
                                  .leaf = LeafValuation::automatic,
                                  .max_steps = static_cast<std::size_t>(models::Tag::kMaxSteps)}},
      [](const std::optional<Size>&) { return models::Tag(); }, no_reference));

  // RockSample(n, k), TAPIR's settings: UCB constant 5, depth 90 from the
  // current belief, at least 1000 particles, the fully observed value at the
  // leaves, 150 steps. (TAPIR also prunes every step on (11,11); our solver
  // always frees the unreachable tree after each update.)
  table.push_back(row<models::RockSample>(
      ProblemInfo{"rocksample", "RockSample(n,k), TAPIR's layouts",
                  {{7, 8}, {11, 11}, {15, 15}},
                  ProblemDefaults{.exploration = 5.0,
                                  .max_depth = 90,
                                  .horizon_from_start = false,
                                  .min_particles = 1000,
                                  .leaf = LeafValuation::automatic,
                                  .max_steps =
                                      static_cast<std::size_t>(models::RockSample::kMaxSteps)}},
      [](const std::optional<Size>& size) {
        const Size s = size.value_or(Size{7, 8});
        return models::RockSample(static_cast<int>(s.n), static_cast<int>(s.k));
      },
      no_reference));

#if ABT_BENCH_HAVE_SAR
  // The UAV victim search of Sandino et al. 2022 on the paper's field trial
  // (the built-in scenario, models/sar/scenarios/paper_field_trial.yaml), the
  // victim prior over the whole area as in offboard mode. A run ends at
  // confirmation, a crash, or t_max (600 s = 150 steps of 4 s). UCB constant
  // 150, of the order of the root values (a few hundred: a found victim pays
  // 25 to 50 a step): at 100 ms a step it found the victim sooner than 50 in a
  // short sweep (docs/BENCHMARKS.md, SAR). Depth 90 from the current
  // belief (0.95^90 = 1%); leaves take the model's heuristic. The footprint
  // map is the model's own (nothing seen before the run): the mission
  // simulator, not this benchmark, marks what the camera has seen.
  table.push_back(row<sar::VictimSearchModel>(
      ProblemInfo{"sar", "UAV victim search, the paper's SERF field trial", {},
                  ProblemDefaults{.exploration = 150.0,
                                  .max_depth = 90,
                                  .horizon_from_start = false,
                                  .min_particles = 1000,
                                  .leaf = LeafValuation::automatic,
                                  .max_steps = 150}},
      [](const std::optional<Size>&) {
        return sar::VictimSearchModel(sar::make_problem(sar::default_scenario()));
      },
      no_reference));
#endif

  return table;
}

}  // namespace

std::span<const Problem> problems() {
  static const std::vector<Problem> table = make_table();
  return table;
}

std::vector<ProblemInfo> problem_infos() {
  std::vector<ProblemInfo> infos;
  for (const Problem& p : problems()) infos.push_back(p.info);
  return infos;
}

const Problem* find_problem(std::string_view name) {
  const auto table = problems();
  const auto it = std::ranges::find(table, name, [](const Problem& p) { return p.info.name; });
  return it == table.end() ? nullptr : &*it;
}

int run_benchmark(const BenchConfig& config, std::ostream& out, std::ostream& err) {
  const Problem* problem = find_problem(config.problem);
  if (problem == nullptr) throw UsageError("--problem '" + config.problem + "' is not a known problem");
  const Settings settings = resolve_settings(config, problem->info.defaults);

  std::ofstream json;
  if (!config.json_path.empty()) json = open_for_append(config.json_path);

  const EpisodeRunner runner = problem->prepare(config.size, settings);

  std::vector<RunFigures> runs;
  runs.reserve(config.runs);
  {
    ProgressBar progress(err, config.runs, config.progress);
    for (std::size_t i = 0; i < config.runs; ++i) {
      const std::uint64_t seed = derive_seed(config.seed, i);
      RunFigures figures = figures_of(runner.run(seed), i, seed);
      figures.max_rss_bytes = peak_rss_bytes();
      if (json.is_open()) write_json_line(json, run_record(config, settings, figures));
      runs.push_back(figures);
      progress.update(i + 1);
    }
  }

  out << "abt-bench " << abt_version() << " (" << build_type() << " build)\n\n";
  if (config.per_run) out << render_runs(runs, config.clock) << '\n';
  ReportHeader header;
  header.problem = problem_label(config);
  header.settings = describe_settings(settings);
  header.budget = describe_budget(config, settings);
  header.seed = config.seed;
  header.clock = config.clock;
  header.reference = runner.reference;
  out << render_summary(header, summarize_runs(runs, config.clock));
  if (json.is_open()) {
    out << "\n" << runs.size() << (runs.size() == 1 ? " JSON line" : " JSON lines")
        << " appended to " << config.json_path << '\n';
  }
  return 0;
}

}  // namespace abt::bench
