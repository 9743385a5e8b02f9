#pragma once
/// The figures of a benchmark: per run (from abt::EpisodeResult), over all runs
/// (`BenchSummary`), as a printed table and as one JSON record per run.
///
/// Times come from abt::StepRecord, which times planning and the belief update
/// together; "planning time" below means both. Rates divide totals by totals
/// (all episodes of all steps over all their time), on the clock --clock names.

#include <array>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "abt/simulate.hpp"
#include "abt_bench/changes.hpp"
#include "abt_bench/options.hpp"
#include "abt_bench/stats.hpp"

namespace abt::bench {

/// The figures of one run.
struct RunFigures {
  std::size_t run = 0;      ///< index i of the run
  std::uint64_t seed = 0;   ///< derive_seed(base seed, i)
  double discounted_return = 0.0;
  double undiscounted_return = 0.0;
  std::size_t steps = 0;
  EpisodeEnd end = EpisodeEnd::max_steps;
  std::uint64_t episodes = 0;     ///< planning episodes, all steps
  std::uint64_t model_steps = 0;  ///< model steps inside the solver's episodes, all steps
  double plan_cpu_seconds = 0.0;  ///< planning alone (improve), all steps
  double plan_wall_seconds = 0.0;
  double cpu_seconds = 0.0;       ///< planning and update, all steps
  double wall_seconds = 0.0;
  std::size_t peak_belief_nodes = 0;     ///< largest tree over the steps
  std::size_t peak_history_entries = 0;
  std::size_t peak_tree_bytes = 0;
  std::size_t unseen_observations = 0;   ///< updates that found no child
  std::size_t replenished = 0;           ///< updates that added particles
  std::size_t short_of_particles = 0;    ///< updates that ended below min_particles
  std::uint64_t max_rss_bytes = 0;       ///< peak resident memory of the process so far
  std::vector<ChangeRecord> changes;     ///< one per change step the run reached (--changes)
};

/// The figures of `result`; `max_rss_bytes` is left for the caller to fill in.
[[nodiscard]] RunFigures figures_of(const EpisodeResult& result, std::size_t run,
                                    std::uint64_t seed);

/// Seconds of planning (improve alone) of a run on `clock`.
[[nodiscard]] double seconds_on(const RunFigures& figures, Clock clock);

/// The figures over all runs.
struct BenchSummary {
  std::size_t runs = 0;
  SampleSummary discounted_return;
  SampleSummary undiscounted_return;
  SampleSummary steps;
  double plan_cpu_ms_per_step = 0.0;  ///< planning CPU time / total steps
  double plan_wall_ms_per_step = 0.0;
  double cpu_ms_per_step = 0.0;   ///< planning and update CPU time / total steps
  double wall_ms_per_step = 0.0;
  double episodes_per_step = 0.0;
  double episodes_per_second = 0.0;     ///< on the counted clock
  double model_steps_per_second = 0.0;  ///< on the counted clock
  std::size_t peak_belief_nodes = 0;
  std::size_t peak_history_entries = 0;
  std::size_t peak_tree_bytes = 0;
  std::uint64_t max_rss_bytes = 0;
  std::array<std::size_t, 4> ends{};  ///< runs by EpisodeEnd
  std::size_t unseen_observations = 0;
  std::size_t replenished = 0;
  std::size_t short_of_particles = 0;
};

[[nodiscard]] BenchSummary summarize_runs(std::span<const RunFigures> runs, Clock clock);

/// The lines of the printed report that describe the setup.
struct ReportHeader {
  std::string problem;   ///< e.g. "rocksample(7,8)"
  std::string file;      ///< the model file as given (--file), or empty
  std::string settings;  ///< e.g. "exploration 5, max depth 90 from the current belief, ..."
  std::string budget;    ///< e.g. "100 ms of CPU time per step (std::clock)"
  std::uint64_t seed = 0;
  Clock clock = Clock::cpu;
  std::string reference;  ///< a known value to compare the return with, or empty
  std::string changes;    ///< with --changes: describe_changes(...); empty otherwise
};

/// Describes the solver and run settings in one line.
[[nodiscard]] std::string describe_settings(const Settings& settings);
/// Describes the budget per step and the step limit.
[[nodiscard]] std::string describe_budget(const BenchConfig& config, const Settings& settings);

/// The model changes in one line: "tag-mid-wall.json, 2 change steps (5, 10),
/// repaired (ABT's history repair)" or "..., rebuilt from scratch".
[[nodiscard]] std::string describe_changes(const std::string& path,
                                           std::span<const ChangeStep> steps, ChangeHandling how);

/// What the changes of one scheduled step cost, over the runs that reached it.
/// Means are over those runs; NaN when none did.
struct ChangeStepSummary {
  std::size_t step = 0;
  std::size_t changes = 0;       ///< entries of the change file at this step
  std::size_t runs = 0;          ///< runs of the benchmark
  std::size_t runs_reached = 0;  ///< runs that applied them (the others ended before)
  double median_cpu_ms = 0.0;    ///< apply_changes, process CPU time
  double mean_cpu_ms = 0.0;
  double median_wall_ms = 0.0;  ///< apply_changes, wall clock
  double mean_wall_ms = 0.0;
  double states_affected = 0.0;  ///< the means of ChangeResult's counts
  double entries_affected = 0.0;
  double episodes_repaired = 0.0;
  double episodes_rerouted = 0.0;
  double episodes_kept = 0.0;
  double episodes_removed = 0.0;
  double episodes_rerun = 0.0;
  double particles_resampled = 0.0;
  double model_steps = 0.0;
  double root_particles = 0.0;
  /// Episodes kept over the episodes stored before the change (kept plus
  /// repaired, or the removed ones of a rebuild), all runs pooled.
  double kept_share = 0.0;
  std::size_t true_state_moved = 0;  ///< runs whose world state the changes deleted
};

/// One summary per scheduled step, in step order.
[[nodiscard]] std::vector<ChangeStepSummary> summarize_changes(std::span<const RunFigures> runs,
                                                               std::span<const ChangeStep> steps);

/// The per-step report: a title line, then a few aligned lines per step.
[[nodiscard]] std::string render_changes(std::span<const ChangeStepSummary> steps, Clock clock);

/// The summary: one aligned "figure  value" line per figure.
[[nodiscard]] std::string render_summary(const ReportHeader& header, const BenchSummary& summary);

/// One row per run; with `with_changes`, a last column with the time of each
/// change step's apply_changes on `clock` ("5: 12.3 ms, 10: 4.56 ms").
[[nodiscard]] std::string render_runs(std::span<const RunFigures> runs, Clock clock,
                                      bool with_changes = false);

/// The JSON record of one run: version, build, seed, every option and setting,
/// and the run's figures. With --changes, the options also name the change
/// file and the handling, and the result lists the run's change records.
/// "file" is the model file's path (null without --file) and "model" is
/// `model`: what the problem tells of its model (the file row: its sizes,
/// discount and reward range), null when it tells nothing.
[[nodiscard]] nlohmann::json run_record(const BenchConfig& config, const Settings& settings,
                                        const RunFigures& figures,
                                        const nlohmann::json& model = nullptr);

/// Opens the --json file `path` for appending (created when missing); throws
/// UsageError naming the option, the file and the reason when it cannot be
/// written. The records go in with abt::support::JsonLines, one a line.
[[nodiscard]] std::ofstream open_json_file(const std::string& path);

/// The peak resident set size of this process so far (getrusage ru_maxrss), in
/// bytes; 0 where the platform does not report it.
[[nodiscard]] std::uint64_t peak_rss_bytes();

}  // namespace abt::bench
