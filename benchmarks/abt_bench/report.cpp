#include "abt_bench/report.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <limits>
#include <vector>

#include "abt/support/format.hpp"
#include "abt/support/json_lines.hpp"
#include "abt_bench/version.hpp"

#if defined(__unix__) || defined(__APPLE__)
#include <sys/resource.h>
#endif

namespace abt::bench {

using support::Align;
using support::format_bytes;
using support::format_count;
using support::format_fixed;
using support::format_mean_se;
using support::format_number;
using support::format_rate;
using support::Table;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double ratio(double numerator, double denominator) {
  return denominator > 0.0 ? numerator / denominator : kNaN;
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm parts{};
#if defined(_WIN32)
  gmtime_s(&parts, &now);
#else
  gmtime_r(&now, &parts);
#endif
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &parts);
  return buffer;
}

std::string describe_ends(const std::array<std::size_t, 4>& ends) {
  static constexpr const char* kNames[] = {"terminal", "step limit", "depleted", "no action"};
  std::string out;
  for (std::size_t i = 0; i < ends.size(); ++i) {
    if (ends[i] == 0) continue;
    out += (out.empty() ? "" : ", ") + format_count(ends[i]) + " " + kNames[i];
  }
  return out.empty() ? "none" : out;
}

/// The median of `values` (NaN when empty); sorts them.
double median_of(std::vector<double>& values) {
  if (values.empty()) return kNaN;
  std::ranges::sort(values);
  const std::size_t mid = values.size() / 2;
  return values.size() % 2 == 1 ? values[mid] : 0.5 * (values[mid - 1] + values[mid]);
}

/// A mean of counts: whole values with thousands separators, others as rates.
std::string format_mean_count(double value) {
  if (std::isfinite(value) && value >= 0.0 && value == std::floor(value) && value < 1e18) {
    return format_count(static_cast<std::uint64_t>(value));
  }
  return format_rate(value);
}

std::string plural(std::size_t n, const char* one, const char* many) {
  return format_count(n) + " " + (n == 1 ? one : many);
}

nlohmann::json change_record_json(const ChangeRecord& c) {
  const ChangeResult& r = c.result;
  return nlohmann::json{
      {"step", c.step},
      {"wall_seconds", c.wall_seconds},
      {"cpu_seconds", c.cpu_seconds},
      {"states_affected", r.states_affected},
      {"entries_affected", r.entries_affected},
      {"episodes_repaired", r.episodes_repaired},
      {"episodes_rerouted", r.episodes_rerouted},
      {"episodes_kept", r.episodes_kept},
      {"episodes_removed", r.episodes_removed},
      {"particles_resampled", r.particles_resampled},
      {"episodes_rerun", r.episodes_rerun},
      {"model_steps", r.model_steps},
      {"root_particles", r.root_particles},
      {"true_state_moved", c.true_state_moved},
  };
}

}  // namespace

RunFigures figures_of(const EpisodeResult& result, std::size_t run, std::uint64_t seed) {
  RunFigures f;
  f.run = run;
  f.seed = seed;
  f.discounted_return = result.discounted_return;
  f.undiscounted_return = result.undiscounted_return;
  f.steps = result.steps;
  f.end = result.end;
  for (const StepRecord& r : result.records) {
    f.episodes += r.episodes;
    f.model_steps += r.model_steps;
    f.plan_cpu_seconds += r.plan_cpu_seconds;
    f.plan_wall_seconds += r.plan_wall_seconds;
    f.cpu_seconds += r.cpu_seconds;
    f.wall_seconds += r.wall_seconds;
    f.peak_belief_nodes = std::max(f.peak_belief_nodes, r.tree.belief_nodes);
    f.peak_history_entries = std::max(f.peak_history_entries, r.tree.history_entries);
    f.peak_tree_bytes = std::max(f.peak_tree_bytes, r.tree.bytes);
    if (r.update == UpdateStatus::unseen_observation) ++f.unseen_observations;
    if (r.update == UpdateStatus::replenished) ++f.replenished;
    if (r.update == UpdateStatus::short_of_particles) ++f.short_of_particles;
  }
  f.changes = result.changes;
  return f;
}

double seconds_on(const RunFigures& figures, Clock clock) {
  return clock == Clock::cpu ? figures.plan_cpu_seconds : figures.plan_wall_seconds;
}

BenchSummary summarize_runs(std::span<const RunFigures> runs, Clock clock) {
  BenchSummary s;
  s.runs = runs.size();
  std::vector<double> discounted, undiscounted, steps;
  double plan_cpu = 0.0, plan_wall = 0.0, cpu = 0.0, wall = 0.0, counted = 0.0, episodes = 0.0, model_steps = 0.0, total_steps = 0.0;
  for (const RunFigures& f : runs) {
    discounted.push_back(f.discounted_return);
    undiscounted.push_back(f.undiscounted_return);
    steps.push_back(static_cast<double>(f.steps));
    plan_cpu += f.plan_cpu_seconds;
    plan_wall += f.plan_wall_seconds;
    cpu += f.cpu_seconds;
    wall += f.wall_seconds;
    counted += seconds_on(f, clock);
    episodes += static_cast<double>(f.episodes);
    model_steps += static_cast<double>(f.model_steps);
    total_steps += static_cast<double>(f.steps);
    s.peak_belief_nodes = std::max(s.peak_belief_nodes, f.peak_belief_nodes);
    s.peak_history_entries = std::max(s.peak_history_entries, f.peak_history_entries);
    s.peak_tree_bytes = std::max(s.peak_tree_bytes, f.peak_tree_bytes);
    s.max_rss_bytes = std::max(s.max_rss_bytes, f.max_rss_bytes);
    ++s.ends.at(static_cast<std::size_t>(f.end));
    s.unseen_observations += f.unseen_observations;
    s.replenished += f.replenished;
    s.short_of_particles += f.short_of_particles;
  }
  s.discounted_return = summarize(discounted);
  s.undiscounted_return = summarize(undiscounted);
  s.steps = summarize(steps);
  s.plan_cpu_ms_per_step = 1e3 * ratio(plan_cpu, total_steps);
  s.plan_wall_ms_per_step = 1e3 * ratio(plan_wall, total_steps);
  s.cpu_ms_per_step = 1e3 * ratio(cpu, total_steps);
  s.wall_ms_per_step = 1e3 * ratio(wall, total_steps);
  s.episodes_per_step = ratio(episodes, total_steps);
  s.episodes_per_second = ratio(episodes, counted);
  s.model_steps_per_second = ratio(model_steps, counted);
  return s;
}

std::string describe_settings(const Settings& settings) {
  const SolverOptions& o = settings.solver;
  return "exploration " + format_number(o.exploration) + ", max depth " + std::to_string(o.max_depth) +
         (settings.run.horizon_from_start ? " from the initial belief" : " from the current belief") +
         ", min particles " + format_count(o.min_particles) + ", leaf " +
         std::string(name_of(o.leaf));
}

std::string describe_budget(const BenchConfig& config, const Settings& settings) {
  std::string budget;
  if (config.episodes) {
    budget = format_count(*config.episodes) + " episodes per step";
  } else {
    budget = format_number(config.time_ms.value_or(0.0)) + " ms of " +
             (config.clock == Clock::cpu ? "CPU time (std::clock)" : "wall time (steady_clock)") +
             " per step";
  }
  return budget + ", at most " + std::to_string(settings.run.max_steps) + " steps";
}

std::string describe_changes(const std::string& path, std::span<const ChangeStep> steps,
                             ChangeHandling how) {
  std::string listed;
  for (const ChangeStep& s : steps) listed += (listed.empty() ? "" : ", ") + std::to_string(s.step);
  std::string handling;
  switch (how) {
    case ChangeHandling::repair:
      handling = "repaired (ABT's history repair)";
      break;
    case ChangeHandling::replay:
      handling = "replayed (every episode checked)";
      break;
    case ChangeHandling::rebuild:
      handling = "rebuilt from scratch (--rebuild-on-changes)";
      break;
  }
  return path + ", " + plural(steps.size(), "change step", "change steps") + " (" +
         (steps.size() == 1 ? "step " : "steps ") + listed + "), " + handling;
}

std::vector<ChangeStepSummary> summarize_changes(std::span<const RunFigures> runs,
                                                 std::span<const ChangeStep> steps) {
  std::vector<ChangeStepSummary> out;
  for (const ChangeStep& step : steps) {
    ChangeStepSummary s;
    s.step = step.step;
    s.changes = step.changes;
    s.runs = runs.size();
    std::vector<double> cpu_ms, wall_ms;
    double kept = 0.0, before = 0.0;
    auto add = [](double& total, std::size_t value) { total += static_cast<double>(value); };
    for (const RunFigures& f : runs) {
      for (const ChangeRecord& c : f.changes) {
        if (c.step != step.step) continue;
        ++s.runs_reached;
        cpu_ms.push_back(1e3 * c.cpu_seconds);
        wall_ms.push_back(1e3 * c.wall_seconds);
        const ChangeResult& r = c.result;
        add(s.states_affected, r.states_affected);
        add(s.entries_affected, r.entries_affected);
        add(s.episodes_repaired, r.episodes_repaired);
        add(s.episodes_rerouted, r.episodes_rerouted);
        add(s.episodes_kept, r.episodes_kept);
        add(s.episodes_removed, r.episodes_removed);
        add(s.episodes_rerun, r.episodes_rerun);
        add(s.particles_resampled, r.particles_resampled);
        add(s.model_steps, r.model_steps);
        add(s.root_particles, r.root_particles);
        // A repair counts its removed episodes among the repaired ones; a
        // rebuild removes every episode and repairs none.
        add(kept, r.episodes_kept);
        add(before, r.episodes_kept + std::max(r.episodes_repaired, r.episodes_removed));
        if (c.true_state_moved) ++s.true_state_moved;
      }
    }
    const auto n = static_cast<double>(s.runs_reached);
    for (double* total :
         {&s.states_affected, &s.entries_affected, &s.episodes_repaired, &s.episodes_rerouted,
          &s.episodes_kept, &s.episodes_removed, &s.episodes_rerun, &s.particles_resampled,
          &s.model_steps, &s.root_particles}) {
      *total = ratio(*total, n);
    }
    s.mean_cpu_ms = mean(cpu_ms);
    s.mean_wall_ms = mean(wall_ms);
    s.median_cpu_ms = median_of(cpu_ms);
    s.median_wall_ms = median_of(wall_ms);
    s.kept_share = ratio(kept, before);
    out.push_back(s);
  }
  return out;
}

std::string render_changes(std::span<const ChangeStepSummary> steps, Clock clock) {
  const bool cpu = clock == Clock::cpu;
  auto times = [cpu](double cpu_ms, double wall_ms) {
    const std::string c = format_rate(cpu_ms) + " ms CPU";
    const std::string w = format_rate(wall_ms) + " ms wall";
    return cpu ? c + " (counted), " + w : w + " (counted), " + c;
  };
  Table t({{""}, {""}});
  for (const ChangeStepSummary& s : steps) {
    t.add_row({"step " + std::to_string(s.step),
               plural(s.changes, "change", "changes") + ", reached by " +
                   format_count(s.runs_reached) + " of " + plural(s.runs, "run", "runs")});
    if (s.runs_reached == 0) continue;
    t.add_row({"  apply_changes", "median " + times(s.median_cpu_ms, s.median_wall_ms)});
    t.add_row({"", "mean " + times(s.mean_cpu_ms, s.mean_wall_ms)});
    t.add_row({"  affected", format_mean_count(s.states_affected) + " states, " +
                                 format_mean_count(s.entries_affected) + " history entries"});
    t.add_row({"  episodes", format_mean_count(s.episodes_repaired) + " repaired (" +
                                 format_mean_count(s.episodes_rerouted) + " rerouted), " +
                                 format_mean_count(s.episodes_kept) + " kept (" +
                                 format_fixed(100.0 * s.kept_share, 1) + "%), " +
                                 format_mean_count(s.episodes_removed) + " removed, " +
                                 format_mean_count(s.episodes_rerun) + " rerun"});
    t.add_row({"  particles", format_mean_count(s.particles_resampled) + " resampled, " +
                                  format_mean_count(s.root_particles) + " at the root after"});
    t.add_row({"  model steps", format_mean_count(s.model_steps) + " in apply_changes"});
    t.add_row({"  true state moved", "in " + format_count(s.true_state_moved) + " of " +
                                         plural(s.runs_reached, "run", "runs")});
  }
  return "model changes per step (means over the runs that reached the step):\n" + t.render();
}

std::string render_summary(const ReportHeader& header, const BenchSummary& s) {
  const bool cpu = header.clock == Clock::cpu;
  auto times = [cpu](double cpu_ms, double wall_ms) {
    const std::string c = format_rate(cpu_ms) + " ms CPU";
    const std::string w = format_rate(wall_ms) + " ms wall";
    return cpu ? c + " (counted), " + w : w + " (counted), " + c;
  };
  const char* per_clock = cpu ? " per CPU second" : " per wall second";

  Table t({{""}, {""}});
  t.add_row({"problem", header.problem});
  if (!header.file.empty()) t.add_row({"file", header.file});
  t.add_row({"settings", header.settings});
  t.add_row({"budget", header.budget});
  if (!header.changes.empty()) t.add_row({"model changes", header.changes});
  t.add_row({"runs", format_count(s.runs) + " (seed " + std::to_string(header.seed) +
                         ", run i uses derive_seed(seed, i))"});
  t.add_row({"discounted return", format_mean_se(s.discounted_return.mean,
                                                 s.discounted_return.standard_error, 2) +
                                      "  (mean ± standard error)"});
  if (!header.reference.empty()) t.add_row({"reference", header.reference});
  t.add_row({"undiscounted return", format_fixed(s.undiscounted_return.mean, 2) + "  (mean)"});
  t.add_row({"steps", format_fixed(s.steps.mean, 2) + "  (mean)"});
  t.add_row({"planning per step", times(s.plan_cpu_ms_per_step, s.plan_wall_ms_per_step)});
  t.add_row({"with the update", times(s.cpu_ms_per_step, s.wall_ms_per_step)});
  t.add_row({"episodes", format_rate(s.episodes_per_second) + per_clock + " of planning, " +
                             format_rate(s.episodes_per_step) + " per step"});
  t.add_row({"model steps in solver", format_rate(s.model_steps_per_second) + per_clock +
                                          " of planning"});
  t.add_row({"peak tree", format_count(s.peak_belief_nodes) + " belief nodes, " +
                              format_count(s.peak_history_entries) + " history entries, " +
                              format_bytes(s.peak_tree_bytes)});
  t.add_row({"peak resident memory", s.max_rss_bytes > 0 ? format_bytes(s.max_rss_bytes) : "n/a"});
  t.add_row({"runs ended", describe_ends(s.ends)});
  if (s.unseen_observations > 0 || s.replenished > 0 || s.short_of_particles > 0) {
    t.add_row({"belief updates", format_count(s.replenished) + " replenished, " +
                                     format_count(s.short_of_particles) +
                                     " short of particles, " +
                                     format_count(s.unseen_observations) +
                                     " from an unseen observation"});
  }
  return t.render();
}

std::string render_runs(std::span<const RunFigures> runs, Clock clock, bool with_changes) {
  const std::string ms = clock == Clock::cpu ? "cpu ms/step" : "wall ms/step";
  std::vector<Table::Column> columns = {
      {"run", Align::right},        {"seed", Align::right},        {"disc. return", Align::right},
      {"return", Align::right},     {"steps", Align::right},       {"end"},
      {ms, Align::right},           {"episodes/s", Align::right},  {"model steps/s", Align::right},
      {"peak nodes", Align::right}, {"peak entries", Align::right}};
  if (with_changes) {
    columns.push_back({clock == Clock::cpu ? "changes (step: cpu ms)" : "changes (step: wall ms)"});
  }
  Table t(std::move(columns));
  for (const RunFigures& f : runs) {
    const double seconds = seconds_on(f, clock);
    std::vector<std::string> row = {std::to_string(f.run),
                                    std::to_string(f.seed),
                                    format_fixed(f.discounted_return, 2),
                                    format_fixed(f.undiscounted_return, 2),
                                    std::to_string(f.steps),
                                    std::string(abt::to_string(f.end)),
                                    format_rate(1e3 * ratio(seconds, static_cast<double>(f.steps))),
                                    format_rate(ratio(static_cast<double>(f.episodes), seconds)),
                                    format_rate(ratio(static_cast<double>(f.model_steps), seconds)),
                                    format_count(f.peak_belief_nodes),
                                    format_count(f.peak_history_entries)};
    if (with_changes) {
      std::string times;
      for (const ChangeRecord& c : f.changes) {
        const double change_seconds = clock == Clock::cpu ? c.cpu_seconds : c.wall_seconds;
        times += (times.empty() ? "" : ", ") + std::to_string(c.step) + ": " +
                 format_rate(1e3 * change_seconds);
      }
      row.push_back(times.empty() ? "none reached" : times);
    }
    t.add_row(std::move(row));
  }
  return t.render();
}

nlohmann::json run_record(const BenchConfig& config, const Settings& settings,
                          const RunFigures& f, const nlohmann::json& model) {
  using nlohmann::json;
  const SolverOptions& o = settings.solver;
  json options = {
      {"runs", config.runs},
      {"base_seed", config.seed},
      {"episodes", config.episodes ? json(*config.episodes) : json(nullptr)},
      {"time_ms", config.time_ms ? json(*config.time_ms) : json(nullptr)},
      {"clock", name_of(config.clock)},
      {"max_steps", settings.run.max_steps},
      {"exploration", o.exploration},
      {"max_depth", o.max_depth},
      {"horizon_from_start", settings.run.horizon_from_start},
      {"min_particles", o.min_particles},
      {"initial_particles", o.initial_particles},
      {"leaf", name_of(o.leaf)},
      {"rollout_depth", o.rollout_depth},
      {"discount_cutoff", o.discount_cutoff},
      {"replenish_attempts_per_particle", o.replenish_attempts_per_particle},
  };
  if (!config.changes_path.empty()) {
    options["changes_file"] = config.changes_path;
    options["change_handling"] = abt::to_string(config.change_handling);
  }
  const double seconds = seconds_on(f, config.clock);
  const auto steps = static_cast<double>(f.steps);
  json result = {
      {"discounted_return", f.discounted_return},
      {"undiscounted_return", f.undiscounted_return},
      {"steps", f.steps},
      {"end", abt::to_string(f.end)},
      {"episodes", f.episodes},
      {"model_steps", f.model_steps},
      {"plan_cpu_seconds", f.plan_cpu_seconds},
      {"plan_wall_seconds", f.plan_wall_seconds},
      {"cpu_seconds", f.cpu_seconds},
      {"wall_seconds", f.wall_seconds},
      {"cpu_ms_per_step", 1e3 * ratio(f.cpu_seconds, steps)},
      {"wall_ms_per_step", 1e3 * ratio(f.wall_seconds, steps)},
      {"episodes_per_second", ratio(static_cast<double>(f.episodes), seconds)},
      {"model_steps_per_second", ratio(static_cast<double>(f.model_steps), seconds)},
      {"peak_belief_nodes", f.peak_belief_nodes},
      {"peak_history_entries", f.peak_history_entries},
      {"peak_tree_bytes", f.peak_tree_bytes},
      {"unseen_observations", f.unseen_observations},
      {"replenished", f.replenished},
      {"short_of_particles", f.short_of_particles},
      {"max_rss_bytes", f.max_rss_bytes},
  };
  if (!config.changes_path.empty()) {
    json changes = json::array();
    for (const ChangeRecord& c : f.changes) changes.push_back(change_record_json(c));
    result["changes"] = std::move(changes);
  }
  return json{
      {"abt_version", abt_version()},
      {"build_type", build_type()},
      {"compiler", compiler()},
      {"time", utc_now()},
      {"problem", config.problem},
      {"size", config.size ? json::array({config.size->n, config.size->k}) : json(nullptr)},
      {"file", config.file_path.empty() ? json(nullptr) : json(config.file_path)},
      {"model", model},
      {"run", f.run},
      {"seed", f.seed},
      {"options", std::move(options)},
      {"result", std::move(result)},
  };
}

std::ofstream open_json_file(const std::string& path) {
  try {
    return support::open_for_append(path);
  } catch (const support::OutputError& e) {
    throw UsageError("--json " + std::string(e.what()));
  }
}

std::uint64_t peak_rss_bytes() {
#if defined(__unix__) || defined(__APPLE__)
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0;
#if defined(__APPLE__)
  return static_cast<std::uint64_t>(usage.ru_maxrss);  // bytes on macOS
#else
  return static_cast<std::uint64_t>(usage.ru_maxrss) * 1024U;  // KiB on Linux and the BSDs
#endif
#else
  return 0;
#endif
}

}  // namespace abt::bench
