#include "abt_bench/problems.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <memory>
#include <numeric>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "abt/models/classic.hpp"
#if ABT_BENCH_HAVE_POMDP_FILE
#include "abt/pomdp_file/read.hpp"
#include "abt/pomdp_file/tabular_model.hpp"
#endif
#if ABT_BENCH_HAVE_SAR
#include "abt/sar/flight/scenario.hpp"
#include "abt/sar/victim_search.hpp"
#endif
#include "abt/random.hpp"
#include "abt/support/format.hpp"
#include "abt/support/json_lines.hpp"
#include "abt/support/progress.hpp"
#include "abt_bench/report.hpp"
#include "abt_bench/version.hpp"

namespace abt::bench {

using support::format_count;
using support::format_fixed;
using support::format_number;

namespace {

/// The runner of `model` (shared by the runs: a model is a const value, and
/// RockSample's heuristic table is costly to build) with the given settings.
template <class Model>
std::function<EpisodeRunner(const Settings&)> runner_of(std::shared_ptr<const Model> model,
                                                        std::string reference) {
  return [model, reference](const Settings& settings) {
    EpisodeRunner runner;
    runner.reference = reference;
    runner.run = [model, settings](std::uint64_t seed) {
      return run_episode(*model, settings.solver, settings.run, seed);
    };
    return runner;
  };
}

/// A row for model type `Model`: `make(size)` builds the model, `reference(model)`
/// describes a value to compare with (or returns ""); the defaults are the row's.
template <class Model, class Make, class Reference>
Problem row(ProblemInfo info, Make make, Reference reference) {
  Problem problem{std::move(info), {}};
  problem.load = [make, reference, defaults = problem.info.defaults](const ModelRequest& request) {
    auto model = std::make_shared<const Model>(make(request.size));
    BenchModel built;
    built.defaults = defaults;
    built.prepare = runner_of(model, reference(*model));
    return built;
  };
  return problem;
}

constexpr auto no_reference = [](const auto&) { return std::string(); };

// ---- model changes: from the change file's entries to the model's changes -----

[[noreturn]] void unknown_kind(const ChangeEntry& entry, std::string_view problem,
                               std::initializer_list<std::string_view> kinds) {
  std::string known;
  for (const std::string_view k : kinds) known += (known.empty() ? "" : ", ") + std::string(k);
  throw UsageError(entry.where + ": unknown kind of change \"" + entry.kind + "\" for " +
                   std::string(problem) + " (its kinds: " + known + ")");
}

/// The schedule of `entries` for `model`: each converted by `convert(model so
/// far, entry)` and applied, in step order (the file's order within a step),
/// to a copy of the model, so that a change the model rejects is reported
/// with its entry before any run starts. run_episode applies them in the same
/// order, so it cannot fail where this did not.
template <class Model, class Convert>
std::vector<ScheduledChange<typename Model::Change>> build_schedule(
    const Model& model, std::span<const ChangeEntry> entries, Convert convert) {
  std::vector<std::size_t> order(entries.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::ranges::stable_sort(order, {}, [&](std::size_t i) { return entries[i].step; });
  Model check = model;
  std::vector<ScheduledChange<typename Model::Change>> schedule;
  for (const std::size_t i : order) {
    const ChangeEntry& entry = entries[i];
    typename Model::Change change = convert(std::as_const(check), entry);
    try {
      check.apply_change(change);
    } catch (const InvalidArgument& e) {
      throw UsageError(entry.where + ": " + e.what());
    }
    if (schedule.empty() || schedule.back().step != entry.step) {
      schedule.push_back({entry.step, {}});
    }
    schedule.back().changes.push_back(std::move(change));
  }
  return schedule;
}

/// The runner of `model` following the changes of a request, each converted
/// by `convert` (build_schedule), with the given settings.
template <class Model, class Convert>
std::function<EpisodeRunner(const Settings&, const ChangeRequest&)> change_runner_of(
    std::shared_ptr<const Model> model, Convert convert) {
  return [model, convert](const Settings& settings, const ChangeRequest& request) {
    using Change = typename Model::Change;
    auto schedule = std::make_shared<const std::vector<ScheduledChange<Change>>>(
        build_schedule(*model, request.entries, convert));
    EpisodeRunner runner;  // no reference: it would be the unchanged model's
    runner.run = [model, settings, schedule, how = request.how](std::uint64_t seed) {
      return run_episode(*model, settings.solver, settings.run, seed,
                         std::span<const ScheduledChange<Change>>(*schedule), how);
    };
    return runner;
  };
}

/// A row for a changeable model: `row`, and `convert(model, entry)` turns a
/// change file's entry into a `Model::Change` (UsageError naming the entry).
template <class Model, class Make, class Reference, class Convert>
Problem changeable_row(ProblemInfo info, Make make, Reference reference, Convert convert) {
  static_assert(check_changeable_model<Model>());
  info.supports_changes = true;
  Problem problem{std::move(info), {}};
  problem.load = [make, reference, convert,
                  defaults = problem.info.defaults](const ModelRequest& request) {
    auto model = std::make_shared<const Model>(make(request.size));
    BenchModel built;
    built.defaults = defaults;
    built.prepare = runner_of(model, reference(*model));
    built.prepare_with_changes = change_runner_of(model, convert);
    return built;
  };
  return problem;
}

/// Tag: "add_obstacles" / "remove_obstacles", {"from": [row, col], "to": [row,
/// col]}, the inclusive rectangle of models::TagChange.
models::TagChange tag_change(const models::Tag&, const ChangeEntry& entry) {
  using Kind = models::TagChange::Kind;
  Kind kind = Kind::add_obstacles;
  if (entry.kind == "add_obstacles") {
    kind = Kind::add_obstacles;
  } else if (entry.kind == "remove_obstacles") {
    kind = Kind::remove_obstacles;
  } else {
    unknown_kind(entry, "tag", {"add_obstacles", "remove_obstacles"});
  }
  entry.expect_fields({"from", "to"});
  auto cell = [&](std::string_view name) {
    const auto [row, col] = entry.cell(name);
    // TagCell holds int8: anything beyond is outside the map, as the model
    // would say for a cell it can hold.
    constexpr int lo = std::numeric_limits<std::int8_t>::min();
    constexpr int hi = std::numeric_limits<std::int8_t>::max();
    if (row < lo || row > hi || col < lo || col > hi) {
      entry.fail(name, "cell (" + std::to_string(row) + ", " + std::to_string(col) +
                           ") is outside the " + std::to_string(models::Tag::kRows) + " x " +
                           std::to_string(models::Tag::kCols) + " map");
    }
    return models::TagCell{static_cast<std::int8_t>(row), static_cast<std::int8_t>(col)};
  };
  return models::TagChange{kind, cell("from"), cell("to")};
}

/// RockSample: "rock_value" {"rock", "value"}, "move_rock" {"rock", "to"},
/// "forbid_cells" / "allow_cells" {"from", "to"} (models::RockSampleChange).
models::RockSampleChange rocksample_change(const models::RockSample&, const ChangeEntry& entry) {
  using models::RockSampleChange;
  auto cell = [&](std::string_view name) {
    const auto [row, col] = entry.cell(name);
    return models::RockSampleCell{row, col};
  };
  if (entry.kind == "rock_value") {
    entry.expect_fields({"rock", "value"});
    return RockSampleChange::rock_value(entry.integer("rock"), entry.number("value"));
  }
  if (entry.kind == "move_rock") {
    entry.expect_fields({"rock", "to"});
    return RockSampleChange::move_rock(entry.integer("rock"), cell("to"));
  }
  if (entry.kind == "forbid_cells" || entry.kind == "allow_cells") {
    entry.expect_fields({"from", "to"});
    return entry.kind == "forbid_cells" ? RockSampleChange::forbid_cells(cell("from"), cell("to"))
                                        : RockSampleChange::allow_cells(cell("from"), cell("to"));
  }
  unknown_kind(entry, "rocksample", {"rock_value", "move_rock", "forbid_cells", "allow_cells"});
}

#if ABT_BENCH_HAVE_SAR
/// SAR: "obstacle_found" {"min": [x, y, z], "max": [x, y, z]}, a box in the
/// local frame (m) added to the occupancy map (sar::ObstacleFound);
/// "ground_seen" {"uav": [x, y, z]}, the camera's footprint from that UAV
/// position marked on the seen map (sar::GroundSeen of the model's
/// footprint_at).
sar::SearchChange sar_change(const sar::VictimSearchModel& model, const ChangeEntry& entry) {
  auto point = [&](std::string_view name) {
    const auto [x, y, z] = entry.vector3(name);
    return Eigen::Vector3d(x, y, z);
  };
  if (entry.kind == "obstacle_found") {
    entry.expect_fields({"min", "max"});
    sar::Box box;
    box.min = point("min");
    box.max = point("max");
    return sar::ObstacleFound{box};
  }
  if (entry.kind == "ground_seen") {
    entry.expect_fields({"uav"});
    const Eigen::Vector3d uav = point("uav");
    if (!(uav.z() > 0.0)) {
      entry.fail("uav", "the height z must be > 0 (the camera's footprint from there), got " +
                            format_number(uav.z()));
    }
    return sar::GroundSeen{model.footprint_at(uav)};
  }
  unknown_kind(entry, "sar", {"obstacle_found", "ground_seen"});
}
#endif

#if ABT_BENCH_HAVE_POMDP_FILE
/// The file row: reads the file once (plain or gzipped, .pomdp or .pomdpx,
/// told by its content) and takes the defaults from it.
BenchModel load_file(const ModelRequest& request) {
  if (request.file.empty()) throw UsageError("--problem file needs --file PATH");
  pomdp_file::LoadedModel loaded = pomdp_file::read_model_file(request.file);
  auto model = std::make_shared<const pomdp_file::TabularModel>(std::move(loaded.model));
  const RewardRange rewards = model->reward_range();

  BenchModel built;
  built.defaults = file_defaults(model->discount(), rewards);
  built.details = "|S| " + format_count(model->state_count()) + ", |A| " +
                  format_count(model->action_count()) + ", |O| " +
                  format_count(model->observation_count()) + ", discount " +
                  format_number(model->discount());
  built.facts = nlohmann::json{{"states", model->state_count()},
                               {"actions", model->action_count()},
                               {"observations", model->observation_count()},
                               {"discount", model->discount()},
                               {"reward_min", rewards.min},
                               {"reward_max", rewards.max}};
  for (const pomdp_file::Warning& w : loaded.warnings) built.warnings.push_back(w.to_string());

  // The value of the start belief when the state is observed, from the
  // model's heuristic (the fully observed problem's value, what the leaves
  // take): it bounds what a policy can earn from above, so that a mean return
  // well above it (by several standard errors) is a bug. It is not a target:
  // the file's true value is not known to the program.
  double bound = 0.0;
  const auto start = model->start_belief();
  for (std::size_t s = 0; s < start.size(); ++s) {
    if (start[s] > 0.0) {
      bound += start[s] * model->heuristic_value(pomdp_file::State{static_cast<std::uint32_t>(s)});
    }
  }
  const std::string horizon =
      model->discount() < 1.0
          ? ""
          : " of " + std::to_string(pomdp_file::TabularOptions{}.mdp_horizon) + " steps";
  built.prepare =
      runner_of(model, "V_MDP(b0) = " + format_fixed(bound, 2) + " (the fully observed value" +
                           horizon + ": an upper bound, not a target)");
  return built;
}
#endif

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
  // Changes: tag_change (walls that appear or go; benchmarks/changes/).
  table.push_back(changeable_row<models::Tag>(
      ProblemInfo{"tag", "Tag, TAPIR's 5 x 10 map (29 free cells)", {},
                  ProblemDefaults{.exploration = 10.0,
                                  .max_depth = 90,
                                  .horizon_from_start = true,
                                  .min_particles = 5000,
                                  .leaf = LeafValuation::automatic,
                                  .max_steps = static_cast<std::size_t>(models::Tag::kMaxSteps)}},
      [](const std::optional<Size>&) { return models::Tag(); }, no_reference, tag_change));

  // RockSample(n, k), TAPIR's settings: UCB constant 5, depth 90 from the
  // current belief, at least 1000 particles, the fully observed value at the
  // leaves, 150 steps. (TAPIR also prunes every step on (11,11); our solver
  // always frees the unreachable tree after each update.)
  // Changes: rocksample_change (rock values and positions, forbidden cells).
  table.push_back(changeable_row<models::RockSample>(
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
      no_reference, rocksample_change));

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
  // Changes: sar_change (an obstacle found, ground seen).
  table.push_back(changeable_row<sar::VictimSearchModel>(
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
      no_reference, sar_change));
#endif

#if ABT_BENCH_HAVE_POMDP_FILE
  // Any .pomdp or .pomdpx file (--file PATH). No fixed setting fits every
  // file, so the defaults follow the file (file_defaults, from its discount
  // and rewards); the ones here are what --list shows and what does not
  // depend on the file. See file_defaults for why each is what it is.
  {
    ProblemInfo info{"file", "a .pomdp or .pomdpx file, gzipped or not (--file PATH)", {},
                     file_defaults(1.0, RewardRange{0.0, 1.0})};
    info.takes_file = true;
    info.model_defaults =
        "exploration = the span of the file's rewards (max - min; 1 if 0); max depth and max "
        "steps = the smallest d with discount^d <= 0.01 (90 for 0.95, 17 for 0.75), at most "
        "1000, counted from the current belief; for discount 1, 100 counted from the start";
    table.push_back(Problem{std::move(info), load_file});
  }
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

std::size_t depth_for_discount(double discount) {
  // Undiscounted files are finite-horizon problems that give no horizon:
  // 100 steps, the horizon of the model's own fully observed value
  // (TabularOptions::mdp_horizon), so that the leaves' value and the run
  // cover the same steps.
  if (!(discount < 1.0)) return 100;
  // Rewards beyond d steps weigh discount^d: at 1% or less they change the
  // return by less than its noise (Tiger's row: 0.95^90 = 1%). The slack
  // keeps rounding from adding a step where discount^d is 0.01 exactly
  // (0.1 x 0.1 is 0.010000000000000002 in binary).
  // 1000 steps at most: a run costs a planning budget per step, and 0.999
  // would ask 4603; such a file's runs leave 0.999^1000 = 37% unplanned, so
  // give it --max-steps and --max-depth of your own.
  constexpr std::size_t kMaxDepth = 1000;
  double weight = 1.0;
  std::size_t depth = 0;
  while (depth < kMaxDepth && weight > 0.01 * (1.0 + 1e-12)) {
    weight *= discount;
    ++depth;
  }
  return depth;
}

ProblemDefaults file_defaults(double discount, RewardRange rewards) {
  ProblemDefaults d;
  // UCB's exploration term is in units of return; the span of one step's
  // rewards is the scale known before planning (Tiger's row: 100 for a span
  // of 110). A file whose rewards are all equal has nothing to weigh: 1.
  const double span = rewards.max - rewards.min;
  d.exploration = std::isfinite(span) && span > 0.0 ? span : 1.0;
  d.max_depth = depth_for_discount(discount);
  d.max_steps = d.max_depth;
  // Discounted files are infinite-horizon problems: the same depth ahead at
  // every step. An undiscounted run ends after max_steps, so the solver plans
  // only the steps that are left (TAPIR's Tag setting).
  d.horizon_from_start = !(discount < 1.0);
  // The solver's default; the files are small (tens to hundreds of states).
  d.min_particles = 1000;
  // The model's heuristic, the fully observed (MDP) value: an upper bound on
  // every belief's value, computed by the model when it is read.
  d.leaf = LeafValuation::automatic;
  return d;
}

int run_benchmark(const BenchConfig& config, std::ostream& out, std::ostream& err) {
  const Problem* problem = find_problem(config.problem);
  if (problem == nullptr) throw UsageError("--problem '" + config.problem + "' is not a known problem");
  if (!config.changes_path.empty() && !problem->info.supports_changes) {
    throw UsageError("--changes given, but " + problem->info.name +
                     " does not support model changes");
  }
  if (problem->info.takes_file != !config.file_path.empty()) {
    throw UsageError(problem->info.takes_file
                         ? "--problem " + problem->info.name + " needs --file PATH"
                         : "--file given, but " + problem->info.name + " reads no file");
  }

  // The model first (read once, for a file), since its defaults may follow it.
  const BenchModel model = problem->load(ModelRequest{config.size, config.file_path});
  for (const std::string& warning : model.warnings) {
    err << "abt-bench: warning: " << warning << '\n';
  }
  const Settings settings = resolve_settings(config, model.defaults);

  // A change file is read and checked against the model before anything is
  // written or run.
  std::optional<ChangeFile> changes;
  EpisodeRunner runner;
  if (!config.changes_path.empty()) {
    changes = read_change_file(config.changes_path);
    check_change_file_matches(*changes, config);
    runner = model.prepare_with_changes(settings,
                                        ChangeRequest{changes->entries, config.change_handling});
  } else {
    runner = model.prepare(settings);
  }

  std::ofstream json;
  if (!config.json_path.empty()) json = open_json_file(config.json_path);
  support::JsonLines records(json);

  std::vector<RunFigures> runs;
  runs.reserve(config.runs);
  {
    support::ProgressBar progress(err, config.runs, config.progress);
    for (std::size_t i = 0; i < config.runs; ++i) {
      const std::uint64_t seed = derive_seed(config.seed, i);
      RunFigures figures = figures_of(runner.run(seed), i, seed);
      figures.max_rss_bytes = peak_rss_bytes();
      if (json.is_open()) records.write(run_record(config, settings, figures, model.facts));
      runs.push_back(figures);
      progress.update(i + 1);
    }
  }

  out << "abt-bench " << abt_version() << " (" << build_type() << " build)\n\n";
  if (config.per_run) out << render_runs(runs, config.clock, changes.has_value()) << '\n';
  ReportHeader header;
  header.problem =
      problem_label(config) + (model.details.empty() ? "" : " (" + model.details + ")");
  header.file = config.file_path;
  header.settings = describe_settings(settings);
  header.budget = describe_budget(config, settings);
  header.seed = config.seed;
  header.clock = config.clock;
  header.reference = runner.reference;
  std::vector<ChangeStep> steps;
  if (changes) {
    steps = change_steps(changes->entries);
    header.changes = describe_changes(config.changes_path, steps, config.change_handling);
  }
  out << render_summary(header, summarize_runs(runs, config.clock));
  if (changes) out << '\n' << render_changes(summarize_changes(runs, steps), config.clock);
  if (json.is_open()) {
    out << "\n" << records.lines() << (records.lines() == 1 ? " JSON line" : " JSON lines")
        << " appended to " << config.json_path << '\n';
  }
  return 0;
}

}  // namespace abt::bench
