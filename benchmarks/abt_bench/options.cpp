#include "abt_bench/options.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "abt/support/format.hpp"
#include "abt_bench/version.hpp"

namespace abt::bench {

using support::Align;
using support::format_count;
using support::format_number;
using support::Table;

namespace {

std::string in_quotes(std::string_view text) { return "'" + std::string(text) + "'"; }

std::string_view trim(std::string_view text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front()))) text.remove_prefix(1);
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.remove_suffix(1);
  return text;
}

/// Parses a decimal integer without sign; nullopt when `text` is not one.
std::optional<std::uint64_t> to_unsigned(std::string_view text) {
  if (text.empty() || !std::ranges::all_of(text, [](char c) { return c >= '0' && c <= '9'; })) {
    return std::nullopt;
  }
  std::uint64_t value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc{} || end != text.data() + text.size()) return std::nullopt;
  return value;
}

std::string join_names(std::span<const ProblemInfo> problems) {
  std::string out;
  for (const auto& p : problems) out += (out.empty() ? "" : ", ") + p.name;
  return out;
}

std::string join_sizes(const std::vector<Size>& sizes) {
  std::string out;
  for (const auto& s : sizes) out += (out.empty() ? "" : " ") + to_string(s);
  return out;
}

/// `text` broken at spaces into lines of at most `width` columns (a longer
/// word stands alone), the later lines indented by `indent` spaces; no
/// trailing newline.
std::string wrap(std::string_view text, std::size_t width, std::size_t indent) {
  std::string out, line;
  bool has_word = false;  // the line holds a word, not just the indent
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find(' ', start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view word = text.substr(start, end - start);
    if (has_word && line.size() + 1 + word.size() > width) {
      out += line + "\n";
      line = std::string(indent, ' ');
      has_word = false;
    }
    if (has_word) line += ' ';
    line += word;
    has_word = true;
    start = end + 1;
  }
  return out + line;
}

LeafValuation parse_leaf(std::string_view text) {
  if (text == "auto") return LeafValuation::automatic;
  if (text == "heuristic") return LeafValuation::heuristic;
  if (text == "rollout") return LeafValuation::rollout;
  throw UsageError("--leaf " + in_quotes(text) + " is not one of auto, heuristic, rollout");
}

Clock parse_clock(std::string_view text) {
  if (text == "cpu") return Clock::cpu;
  if (text == "wall") return Clock::wall;
  throw UsageError("--clock " + in_quotes(text) + " is not one of cpu, wall");
}

/// The text given for the options the user set, by option.
struct RawArguments {
  std::string problem, size, runs, episodes, time_ms, seed, max_steps, json;
  std::string exploration, min_particles, max_depth, leaf, clock, changes, file;
  bool rebuild_on_changes = false;
  bool per_run = false;
  bool no_progress = false;
  bool list = false;
  bool version = false;
};

/// Turns the raw text into a validated configuration (throws UsageError).
BenchConfig validate(const RawArguments& raw, const CLI::App& app,
                     std::span<const ProblemInfo> problems) {
  auto given = [&app](const char* name) { return app.get_option(name)->count() > 0; };

  BenchConfig config;
  if (!given("--problem")) {
    throw UsageError("--problem is required: one of " + join_names(problems));
  }
  const ProblemInfo* problem = find_problem(problems, raw.problem);
  if (problem == nullptr) {
    throw UsageError("--problem " + in_quotes(raw.problem) + " is not a known problem; known: " +
                     join_names(problems));
  }
  config.problem = problem->name;

  if (given("--size")) {
    if (problem->sizes.empty()) {
      throw UsageError("--size " + in_quotes(raw.size) + " given, but " + problem->name +
                       " has no size");
    }
    const Size size = parse_size(raw.size);
    if (std::ranges::find(problem->sizes, size) == problem->sizes.end()) {
      throw UsageError("--size " + to_string(size) + " is not supported by " + problem->name +
                       "; supported: " + join_sizes(problem->sizes));
    }
    config.size = size;
  } else if (!problem->sizes.empty()) {
    config.size = problem->sizes.front();
  }

  if (given("--file")) {
    if (raw.file.empty()) throw UsageError("--file '' is not a file name");
    if (!problem->takes_file) {
      std::string readers;
      for (const auto& p : problems) {
        if (p.takes_file) readers += (readers.empty() ? "--problem " : " or ") + p.name;
      }
      throw UsageError("--file " + in_quotes(raw.file) + " given, but " + problem->name +
                       " reads no file (" +
                       (readers.empty() ? "no problem of this build does"
                                        : "--file goes with " + readers) +
                       ")");
    }
    config.file_path = raw.file;
  } else if (problem->takes_file) {
    throw UsageError("--problem " + problem->name +
                     " needs --file PATH: the .pomdp or .pomdpx file to solve");
  }

  config.runs = parse_integer("--runs", raw.runs, 1);

  const bool episodes = given("--episodes");
  const bool time = given("--time-ms");
  if (episodes && time) {
    throw UsageError("--episodes " + raw.episodes + " and --time-ms " + raw.time_ms +
                     " are both given; give exactly one planning budget per step");
  }
  if (!episodes && !time) {
    throw UsageError("no planning budget: give --episodes E or --time-ms T (per step)");
  }
  if (episodes) config.episodes = parse_integer("--episodes", raw.episodes, 1);
  if (time) {
    const double ms = parse_number("--time-ms", raw.time_ms, true);
    if (ms < 1e-3 || ms > 1e12) {
      throw UsageError("--time-ms " + raw.time_ms + " is out of range; it must be in [0.001, 1e12]");
    }
    config.time_ms = ms;
  }
  if (given("--clock")) config.clock = parse_clock(raw.clock);
  if (given("--seed")) config.seed = parse_integer("--seed", raw.seed, 0);
  if (given("--max-steps")) config.max_steps = parse_integer("--max-steps", raw.max_steps, 1);
  if (given("--exploration")) config.exploration = parse_number("--exploration", raw.exploration, false);
  if (given("--min-particles")) {
    config.min_particles = parse_integer("--min-particles", raw.min_particles, 1);
  }
  if (given("--max-depth")) config.max_depth = parse_integer("--max-depth", raw.max_depth, 1);
  if (given("--leaf")) config.leaf = parse_leaf(raw.leaf);
  if (given("--json")) {
    if (raw.json.empty()) throw UsageError("--json '' is not a file name");
    config.json_path = raw.json;
  }
  if (given("--changes")) {
    if (raw.changes.empty()) throw UsageError("--changes '' is not a file name");
    if (!problem->supports_changes) {
      throw UsageError("--changes '" + raw.changes + "' given, but " + problem->name +
                       " does not support model changes");
    }
    config.changes_path = raw.changes;
  }
  if (raw.rebuild_on_changes) {
    if (config.changes_path.empty()) {
      throw UsageError(
          "--rebuild-on-changes needs --changes FILE: without changes there is "
          "nothing to rebuild");
    }
    config.change_handling = ChangeHandling::rebuild;
  }
  config.per_run = raw.per_run;
  config.progress = !raw.no_progress;
  return config;
}

constexpr const char* kClockHelp =
    "Time budgets and rates: --time-ms counts process CPU time (std::clock) by default,\n"
    "as TAPIR and DESPOT do; --clock wall counts std::chrono::steady_clock instead.\n"
    "Both times are reported. Runs are sequential on one thread; run i uses the seed\n"
    "abt::derive_seed(--seed, i).";

}  // namespace

Size parse_size(std::string_view text) {
  const auto comma = text.find(',');
  const std::string message = "--size " + in_quotes(text) + " is not of the form n,k (for example 7,8)";
  if (comma == std::string_view::npos) throw UsageError(message);
  const auto n = to_unsigned(trim(text.substr(0, comma)));
  const auto k = to_unsigned(trim(text.substr(comma + 1)));
  if (!n || !k) throw UsageError(message);
  return Size{static_cast<std::size_t>(*n), static_cast<std::size_t>(*k)};
}

std::uint64_t parse_integer(std::string_view option, std::string_view text,
                            std::uint64_t minimum) {
  const auto value = to_unsigned(trim(text));
  if (!value) {
    throw UsageError(std::string(option) + " " + in_quotes(text) + " is not a whole number" +
                     (minimum > 0 ? " >= " + std::to_string(minimum) : " >= 0"));
  }
  if (*value < minimum) {
    throw UsageError(std::string(option) + " " + std::string(trim(text)) +
                     " is too small; it must be at least " + std::to_string(minimum));
  }
  return *value;
}

double parse_number(std::string_view option, std::string_view text, bool positive) {
  const std::string trimmed(trim(text));
  double value = 0.0;
  const auto [end, ec] = std::from_chars(trimmed.data(), trimmed.data() + trimmed.size(), value);
  if (trimmed.empty() || ec != std::errc{} || end != trimmed.data() + trimmed.size() ||
      !std::isfinite(value)) {
    throw UsageError(std::string(option) + " " + in_quotes(text) + " is not a number");
  }
  if (positive ? !(value > 0.0) : !(value >= 0.0)) {
    throw UsageError(std::string(option) + " " + trimmed + " is out of range; it must be " +
                     (positive ? "> 0" : ">= 0"));
  }
  return value;
}

std::string to_string(Size size) { return std::to_string(size.n) + "," + std::to_string(size.k); }

std::string_view name_of(Clock clock) { return clock == Clock::cpu ? "cpu" : "wall"; }

std::string_view name_of(LeafValuation leaf) {
  switch (leaf) {
    case LeafValuation::automatic: return "auto";
    case LeafValuation::heuristic: return "heuristic";
    case LeafValuation::rollout: return "rollout";
  }
  return "?";
}

std::string problem_label(const BenchConfig& config) {
  if (!config.file_path.empty()) {
    const std::string name = std::filesystem::path(config.file_path).filename().string();
    return config.problem + " " + (name.empty() ? config.file_path : name);
  }
  return config.size ? config.problem + "(" + to_string(*config.size) + ")" : config.problem;
}

const ProblemInfo* find_problem(std::span<const ProblemInfo> problems, std::string_view name) {
  const auto it = std::ranges::find(problems, name, &ProblemInfo::name);
  return it == problems.end() ? nullptr : &*it;
}

Settings resolve_settings(const BenchConfig& config, const ProblemDefaults& defaults) {
  Settings s;
  s.solver.exploration = config.exploration.value_or(defaults.exploration);
  s.solver.max_depth = config.max_depth.value_or(defaults.max_depth);
  s.solver.min_particles = config.min_particles.value_or(defaults.min_particles);
  // The initial belief starts with as many particles as every later belief
  // is topped up to, so that the first step is planned like the others.
  s.solver.initial_particles = s.solver.min_particles;
  s.solver.leaf = config.leaf.value_or(defaults.leaf);
  s.solver.seed = 0;

  s.run.max_steps = config.max_steps.value_or(defaults.max_steps);
  s.run.horizon_from_start = defaults.horizon_from_start;
  if (config.episodes) {
    s.run.budget = Budget::episodes(*config.episodes);
  } else {
    const auto ns = std::chrono::nanoseconds(std::llround(config.time_ms.value_or(0.0) * 1e6));
    s.run.budget = config.clock == Clock::cpu ? Budget::cpu(ns) : Budget::wall(ns);
  }
  return s;
}

std::string format_problem_list(std::span<const ProblemInfo> problems) {
  Table table({{"problem"}, {"sizes"}, {"exploration", Align::right}, {"max depth"},
               {"min particles", Align::right}, {"leaf"}, {"max steps", Align::right},
               {"description"}});
  std::string notes;
  for (const auto& p : problems) {
    const ProblemDefaults& d = p.defaults;
    // What follows the model cannot be a number here: the row says how it is
    // computed under the table.
    const bool from_model = !p.model_defaults.empty();
    table.add_row({p.name, p.sizes.empty() ? "-" : join_sizes(p.sizes),
                   from_model ? "from model" : format_number(d.exploration),
                   from_model ? "from model"
                              : std::to_string(d.max_depth) +
                                    (d.horizon_from_start ? " from start" : " from current"),
                   format_count(d.min_particles), std::string(name_of(d.leaf)),
                   from_model ? "from model" : std::to_string(d.max_steps), p.summary});
    if (from_model) notes += "\n" + wrap(p.name + ": " + p.model_defaults, 100, 2) + "\n";
  }
  return table.render() + notes;
}

ParseOutcome parse_command_line(std::span<const std::string> args,
                                std::span<const ProblemInfo> problems) {
  RawArguments raw;
  raw.runs = "10";
  raw.seed = "0";
  raw.clock = "cpu";

  CLI::App app{
      "abt-bench: plans POMDPs with the ABT solver and reports the mean discounted\n"
      "return with its standard error, planning time and throughput.\n\n"
      "  abt-bench --problem tiger|tag|rocksample|sar|file [--size n,k] [--file PATH] [--runs N]\n"
      "            (--episodes E | --time-ms T) [--seed S] [--max-steps M] [--json FILE]\n"
      "            [--exploration C] [--min-particles P] [--max-depth D]\n"
      "            [--leaf auto|heuristic|rollout] [--clock cpu|wall]\n"
      "            [--changes FILE [--rebuild-on-changes]]\n",
      "abt-bench"};
  app.add_option("--problem", raw.problem, "Problem to solve: " + join_names(problems))
      ->type_name("NAME");
  app.add_option("--size", raw.size, "Problem size n,k (rocksample: 7,8 by default, also 11,11 and 15,15)")
      ->type_name("N,K");
  app.add_option("--file", raw.file,
                 "With --problem file: the .pomdp or .pomdpx file to solve (gzipped or not)")
      ->type_name("PATH");
  app.add_option("--runs", raw.runs, "Independent runs (simulated episodes), one after another")
      ->type_name("N")
      ->capture_default_str();
  app.add_option("--episodes", raw.episodes, "Planning budget per step: this many episodes (reproducible)")
      ->type_name("E");
  app.add_option("--time-ms", raw.time_ms,
                 "Planning budget per step: this much time in ms, of the --clock (CPU time by default)")
      ->type_name("T");
  app.add_option("--clock", raw.clock,
                 "cpu: --time-ms counts process CPU time (std::clock, as TAPIR and DESPOT); wall: "
                 "steady_clock")
      ->type_name("cpu|wall")
      ->capture_default_str();
  app.add_option("--seed", raw.seed, "Base seed; run i uses abt::derive_seed(S, i)")
      ->type_name("S")
      ->capture_default_str();
  app.add_option("--max-steps", raw.max_steps, "Steps per simulated episode (default: the problem's)")
      ->type_name("M");
  app.add_option("--json", raw.json, "Append one JSON line per run to FILE")->type_name("FILE");
  app.add_option("--exploration", raw.exploration, "UCB exploration constant C (default: the problem's)")
      ->type_name("C");
  app.add_option("--min-particles", raw.min_particles,
                 "Particles per belief after each update (default: the problem's)")
      ->type_name("P");
  app.add_option("--max-depth", raw.max_depth, "Episode depth limit (default: the problem's)")
      ->type_name("D");
  app.add_option("--leaf", raw.leaf, "How new leaves are valued (default: the problem's)")
      ->type_name("auto|heuristic|rollout");
  app.add_option("--changes", raw.changes,
                 "Apply the model changes scheduled in FILE (JSON with comments; see "
                 "benchmarks/README.md) and report what repairing the tree cost, per change step")
      ->type_name("FILE");
  app.add_flag("--rebuild-on-changes", raw.rebuild_on_changes,
               "With --changes: rebuild the tree from scratch at each change step instead of "
               "repairing it (the baseline)");
  app.add_flag("--per-run", raw.per_run, "Also print one table row per run");
  app.add_flag("--no-progress", raw.no_progress, "No progress bar (it is shown only when stderr is a terminal)");
  app.add_flag("--list", raw.list, "List the problems and their default settings, then exit");
  app.add_flag("--version", raw.version, "Print the version, then exit");
  app.footer(std::string("\n") + kClockHelp + "\n\nProblems and their defaults:\n" +
             format_problem_list(problems));

  ParseOutcome outcome;
  try {
    std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 parses from the back
    app.parse(std::move(reversed));
  } catch (const CLI::CallForHelp&) {
    outcome.output = app.help();
    return outcome;
  } catch (const CLI::ParseError& e) {
    outcome.exit_code = 2;  // one status for every bad command line, not CLI11's own codes
    outcome.error = std::string(e.what()) + " (see abt-bench --help)";
    return outcome;
  }
  if (raw.list) {
    outcome.output = format_problem_list(problems);
    return outcome;
  }
  if (raw.version) {
    outcome.output = "abt-bench " + std::string(abt_version()) + " (" + std::string(build_type()) + ")\n";
    return outcome;
  }
  try {
    outcome.config = validate(raw, app, problems);
  } catch (const UsageError& e) {
    outcome.exit_code = 2;
    outcome.error = e.what();
  }
  return outcome;
}

}  // namespace abt::bench
