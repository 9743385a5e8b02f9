// abt-instructions: a fixed amount of planning, for instruction counts.
//
// Plans 200,000 episodes of RockSample(7,8) from a fresh solver (seed 3, UCB
// constant 5) and prints the episodes and model steps. Timings on a shared
// machine are noisy; run under callgrind, its instruction count is not:
//   valgrind --tool=callgrind build/release/benchmarks/abt-instructions
// docs/BENCHMARKS.md compares such counts before and after a change of the
// solver's episode loop.

#include <cstdio>

#include "abt/abt.hpp"
#include "abt/models/classic.hpp"

int main() {
  abt::SolverOptions options;
  options.seed = 3;
  options.exploration = 5.0;
  abt::Solver<abt::models::RockSample> solver(abt::models::RockSample(7, 8), options);
  const abt::ImproveResult result = solver.improve(abt::Budget::episodes(200000));
  std::printf("episodes %zu, model steps %zu\n", result.episodes, result.model_steps);
  return 0;
}
