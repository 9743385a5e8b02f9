// abt-bench: the command-line front of the problem table (problems.cpp).
// Everything testable lives in abt_bench_support and abt_bench_problems; this
// file only connects the parser, the runner and the process's streams.

#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "abt/support/progress.hpp"
#include "abt_bench/options.hpp"
#include "abt_bench/problems.hpp"

int main(int argc, char** argv) {
  using namespace abt::bench;
  const std::vector<std::string> args(argv + (argc > 0 ? 1 : 0), argv + argc);
  const std::vector<ProblemInfo> infos = problem_infos();
  ParseOutcome parsed = parse_command_line(args, infos);
  if (!parsed.config) {
    std::cout << parsed.output;
    if (!parsed.error.empty()) std::cerr << "abt-bench: error: " << parsed.error << '\n';
    return parsed.exit_code;
  }
  BenchConfig& config = *parsed.config;
  config.progress = config.progress && abt::support::stderr_is_terminal();
  try {
    return run_benchmark(config, std::cout, std::cerr);
  } catch (const UsageError& e) {
    std::cerr << "abt-bench: error: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    // The library's abt::InvalidArgument, abt::LogicError and abt::ModelError
    // (and anything else) end the benchmark with their message.
    std::cerr << "abt-bench: error: " << e.what() << '\n';
    return 1;
  }
}
