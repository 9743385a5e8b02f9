#pragma once
/// The command line of abt-bench: what the user asked for (`BenchConfig`), the
/// problems it may name (`ProblemInfo`, one per row of the problem table), and
/// the solver and run settings that result (`Settings`: the problem's defaults
/// with the user's overrides applied).
///
/// Parsing never prints and never exits: it returns what to print and the exit
/// status, so that tests can check every message.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "abt/simulate.hpp"
#include "abt/solver.hpp"

namespace abt::bench {

/// A bad command line: the message names the option and the value.
class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Which clock `--time-ms` counts, and which one the rates are computed with.
enum class Clock {
  cpu,   ///< process CPU time, std::clock (what TAPIR and DESPOT count)
  wall,  ///< std::chrono::steady_clock
};

/// A problem's size, such as RockSample's (n, k): n x n grid, k rocks.
struct Size {
  std::size_t n = 0;
  std::size_t k = 0;
  bool operator==(const Size&) const = default;
};

/// The settings a problem runs with unless the command line overrides them.
struct ProblemDefaults {
  double exploration = 1.0;          ///< UCB constant
  std::size_t max_depth = 90;        ///< episode depth limit
  bool horizon_from_start = false;   ///< depth counted from the initial belief
  std::size_t min_particles = 1000;  ///< particles per belief after update
  LeafValuation leaf = LeafValuation::automatic;
  std::size_t max_steps = 90;        ///< steps per simulated episode
};

/// What the command line needs to know of one problem.
struct ProblemInfo {
  std::string name;            ///< the --problem value
  std::string summary;         ///< one line, for --help and --list
  std::vector<Size> sizes;     ///< accepted --size values, the default first; empty: none
  ProblemDefaults defaults;
  bool supports_changes = false;  ///< the model is changeable: --changes may be given
  /// The model is read from --file PATH (the file row): --file is required
  /// with this problem and rejected with every other.
  bool takes_file = false;
  /// For a row whose defaults follow its model (the file row), how they are
  /// computed, for --list and --help; `defaults` then matters only for what
  /// does not depend on the model. Empty: the defaults are `defaults`.
  std::string model_defaults = {};
};

/// What the user asked for, validated.
struct BenchConfig {
  std::string problem;
  std::optional<Size> size;  ///< the default size filled in when the problem has sizes
  std::size_t runs = 10;
  std::optional<std::size_t> episodes;  ///< exactly one of episodes and time_ms is set
  std::optional<double> time_ms;
  Clock clock = Clock::cpu;
  std::uint64_t seed = 0;
  std::optional<std::size_t> max_steps;
  std::optional<double> exploration;
  std::optional<std::size_t> min_particles;
  std::optional<std::size_t> max_depth;
  std::optional<LeafValuation> leaf;
  std::string json_path;     ///< empty: no JSON output
  bool per_run = false;      ///< print one table row per run
  bool progress = true;      ///< show a progress bar when stderr is a terminal
  std::string changes_path;  ///< --changes FILE; empty: no model changes
  std::string file_path;     ///< --file PATH, the model file of the file row; empty otherwise
  /// How the solver follows the changes: repair, or rebuild with
  /// --rebuild-on-changes.
  ChangeHandling change_handling = ChangeHandling::repair;
};

/// The outcome of parsing: either a configuration to run, or something to
/// print (help, the problem list, the version, or a one-line error) and an exit status.
struct ParseOutcome {
  std::optional<BenchConfig> config;
  int exit_code = 0;
  std::string output;  ///< for stdout
  std::string error;   ///< for stderr: one line, without the trailing newline
};

/// Parses the arguments after the program name.
[[nodiscard]] ParseOutcome parse_command_line(std::span<const std::string> args,
                                              std::span<const ProblemInfo> problems);

/// The row named `name`, or nullptr.
[[nodiscard]] const ProblemInfo* find_problem(std::span<const ProblemInfo> problems,
                                              std::string_view name);

/// The solver and run settings of a configuration.
struct Settings {
  SolverOptions solver;
  RunOptions run;
};

/// The problem's defaults with the configuration's overrides; the budget from
/// --episodes or --time-ms and --clock. The solver's seed is left at 0:
/// run_episode derives it from each run's seed.
[[nodiscard]] Settings resolve_settings(const BenchConfig& config, const ProblemDefaults& defaults);

// ---- small parsers and names, exposed for tests -----------------------------

/// "n,k" (spaces allowed around the numbers); throws UsageError naming `text`.
[[nodiscard]] Size parse_size(std::string_view text);
/// A decimal integer >= minimum; throws UsageError naming `option` and `text`.
[[nodiscard]] std::uint64_t parse_integer(std::string_view option, std::string_view text,
                                          std::uint64_t minimum);
/// A finite number; `positive` requires > 0, else >= 0. Throws UsageError.
[[nodiscard]] double parse_number(std::string_view option, std::string_view text, bool positive);

[[nodiscard]] std::string to_string(Size size);  ///< "7,8"
[[nodiscard]] std::string_view name_of(Clock clock);
/// --leaf's spelling ("auto", "heuristic", "rollout"). The core's enums are
/// printed with the core's abt::to_string.
[[nodiscard]] std::string_view name_of(LeafValuation leaf);

/// "rocksample(7,8)", "file tiger.95.POMDP" (the file's name without its
/// folder), or just the name for a problem without a size or file.
[[nodiscard]] std::string problem_label(const BenchConfig& config);

/// One line per problem with its sizes and default settings; a row whose
/// defaults follow its model shows "from model" for those and, under the
/// table, how they are computed.
[[nodiscard]] std::string format_problem_list(std::span<const ProblemInfo> problems);

}  // namespace abt::bench
