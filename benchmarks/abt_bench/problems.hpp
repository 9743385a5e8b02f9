#pragma once
/// The problem table of abt-bench: one row per problem, each with its name,
/// its sizes, its default solver and run settings, and how to build the model
/// and run one episode of it. Adding a problem is adding a row.

#include <cstdint>
#include <functional>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "abt/simulate.hpp"
#include "abt_bench/changes.hpp"
#include "abt_bench/options.hpp"

namespace abt::bench {

/// A model built for one benchmark: runs episode after episode with fixed settings.
struct EpisodeRunner {
  /// One run: abt::run_episode of the model with the settings, under `seed`.
  std::function<EpisodeResult(std::uint64_t seed)> run;
  /// A known value to compare the mean discounted return with, or empty.
  std::string reference;
};

/// What --changes asks of a problem: the change file's entries (in the file's
/// order) and how the solver follows them.
struct ChangeRequest {
  std::span<const ChangeEntry> entries;
  ChangeHandling how = ChangeHandling::repair;
};

struct Problem {
  ProblemInfo info;
  /// Builds the model for `size` (set exactly when info.sizes is not empty).
  std::function<EpisodeRunner(const std::optional<Size>& size, const Settings& settings)> prepare;
  /// For a changeable model (info.supports_changes), empty otherwise: builds
  /// the model, turns the entries into the model's changes and checks them by
  /// applying the whole schedule, in step order, to a copy of the model; then
  /// every run follows the schedule (abt::run_episode with a schedule). Throws
  /// UsageError naming the entry (its `where`) for an unknown kind, a bad
  /// field, or a change the model rejects, before any run.
  std::function<EpisodeRunner(const std::optional<Size>& size, const Settings& settings,
                              const ChangeRequest& request)>
      prepare_with_changes;
};

/// The table (tiger, tag, rocksample, and sar when built).
[[nodiscard]] std::span<const Problem> problems();

/// The rows' ProblemInfo, for the command-line parser.
[[nodiscard]] std::vector<ProblemInfo> problem_infos();

/// The row named `name`, or nullptr.
[[nodiscard]] const Problem* find_problem(std::string_view name);

/// Runs the benchmark `config` describes: the runs one after another, a
/// progress bar on `err` when config.progress (the caller clears it when stderr
/// is not a terminal), a JSON line per run when asked, then the report on `out`
/// (with --changes, also the cost of the changes per step). Returns the exit
/// status. Throws UsageError for an unwritable JSON file or a bad change file,
/// and the library's exceptions for invalid settings.
int run_benchmark(const BenchConfig& config, std::ostream& out, std::ostream& err);

}  // namespace abt::bench
