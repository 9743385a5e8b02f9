#pragma once
/// The problem table of abt-bench: one row per problem, each with its name,
/// its sizes, its default solver and run settings, and how to build the model
/// and run one episode of it. Adding a problem is adding a row.
///
/// A benchmark builds its model once (`Problem::load`), then resolves the
/// settings from the defaults the loaded model gives (the row's own, or, for
/// the file row, ones computed from the file), then prepares the runner.

#include <cstdint>
#include <functional>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "abt/model.hpp"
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

/// Which model a benchmark asks for.
struct ModelRequest {
  std::optional<Size> size;  ///< set exactly when the row has sizes
  std::string file;          ///< set exactly when the row reads a file (info.takes_file)
};

/// A problem's model, built once for a benchmark and shared by its runs, and
/// what follows from it.
struct BenchModel {
  /// The defaults the settings are resolved from: the row's, or for the file
  /// row those computed from the file (file_defaults).
  ProblemDefaults defaults;
  /// Said after the problem's label in the report, e.g. "|S| 2, |A| 3, |O| 2,
  /// discount 0.95"; empty when the label says it all.
  std::string details;
  /// The JSON records' "model" (see run_record); null when there is nothing to say.
  nlohmann::json facts;
  /// What the user should know about the model's source, one line each
  /// (printed on stderr as "abt-bench: warning: ...").
  std::vector<std::string> warnings;
  /// The runner of the model with the resolved settings.
  std::function<EpisodeRunner(const Settings& settings)> prepare;
  /// For a changeable model (info.supports_changes), empty otherwise: turns
  /// the entries into the model's changes and checks them by applying the
  /// whole schedule, in step order, to a copy of the model; then every run
  /// follows the schedule (abt::run_episode with a schedule). Throws
  /// UsageError naming the entry (its `where`) for an unknown kind, a bad
  /// field, or a change the model rejects, before any run.
  std::function<EpisodeRunner(const Settings& settings, const ChangeRequest& request)>
      prepare_with_changes;
};

struct Problem {
  ProblemInfo info;
  /// Builds the model `request` asks for. The file row reads the file: it
  /// throws abt::pomdp_file::ParseError (an abt::InvalidArgument, "file:line:
  /// column: message") for a file it cannot read or accept, and UsageError
  /// without a file; a size a row does not have is abt::InvalidArgument.
  std::function<BenchModel(const ModelRequest& request)> load;
};

/// The table (tiger, tag, rocksample, and sar and file when built).
[[nodiscard]] std::span<const Problem> problems();

/// The rows' ProblemInfo, for the command-line parser.
[[nodiscard]] std::vector<ProblemInfo> problem_infos();

/// The row named `name`, or nullptr.
[[nodiscard]] const Problem* find_problem(std::string_view name);

/// The planning depth and step limit for a discount: the smallest d with
/// discount^d <= 0.01, at most 1000; 100 for discount 1 (see problems.cpp).
[[nodiscard]] std::size_t depth_for_discount(double discount);

/// The defaults of the file row for a model with `discount` and `rewards`:
/// UCB constant the span of the rewards (1 if 0), depth and steps
/// depth_for_discount, counted from the start for discount 1; 1000
/// particles; leaves valued automatically (the model's heuristic).
[[nodiscard]] ProblemDefaults file_defaults(double discount, RewardRange rewards);

/// Runs the benchmark `config` describes: the runs one after another, a
/// progress bar on `err` when config.progress (the caller clears it when stderr
/// is not a terminal), a JSON line per run when asked, then the report on `out`
/// (with --changes, also the cost of the changes per step). The model's
/// warnings go to `err` first. Returns the exit status. Throws UsageError for
/// an unwritable JSON file or a bad change file, abt::pomdp_file::ParseError
/// for a model file it cannot accept, and the library's exceptions for
/// invalid settings.
int run_benchmark(const BenchConfig& config, std::ostream& out, std::ostream& err);

}  // namespace abt::bench
