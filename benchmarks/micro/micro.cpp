// abt-micro: how fast the models step alone, and how fast the solver plans.
//
// BareStep/<model> is the loop that only calls model.step: a random legal
// action from the current state, and a fresh initial state at a terminal one.
// Improve/<model>/<E> runs Solver::improve for E episodes from the initial
// belief, with the settings abt-bench uses for the model (its problem table);
// its counter model_steps is the model steps per second inside the solver.
// The ratio of the two rates is the solver's overhead per model step: the
// docs quote it. Counters divide by CPU time, the clock abt-bench counts.

#include <benchmark/benchmark.h>

#include <cstdint>
#include <optional>
#include <ranges>
#include <stdexcept>
#include <string>

#include "abt/abt.hpp"
#include "abt/models/classic.hpp"
#include "abt_bench/options.hpp"
#include "abt_bench/problems.hpp"

namespace {

template <class Model>
struct Problem;
template <>
struct Problem<abt::models::RockSample> {
  static constexpr const char* kName = "rocksample";
  static abt::models::RockSample make() { return abt::models::RockSample(7, 8); }
};
template <>
struct Problem<abt::models::Tag> {
  static constexpr const char* kName = "tag";
  static abt::models::Tag make() { return abt::models::Tag(); }
};
template <>
struct Problem<abt::models::Tiger> {
  static constexpr const char* kName = "tiger";
  static abt::models::Tiger make() { return abt::models::Tiger(); }
};

/// The solver options abt-bench uses for the problem.
template <class Model>
abt::SolverOptions bench_options() {
  const abt::bench::Problem* row = abt::bench::find_problem(Problem<Model>::kName);
  if (row == nullptr) throw std::logic_error(std::string("no problem ") + Problem<Model>::kName);
  abt::bench::BenchConfig config;
  config.problem = Problem<Model>::kName;
  config.episodes = 1;
  return abt::bench::resolve_settings(config, row->info.defaults).solver;
}

template <class Model>
void BareStep(benchmark::State& state) {
  const Model model = Problem<Model>::make();
  abt::Rng rng(12345);
  typename Model::State s = model.sample_initial_state(rng);
  std::int64_t resets = 0;
  for (auto _ : state) {
    const auto& legal = model.actions(s);
    const auto& action = legal[abt::uniform_index(rng, std::ranges::size(legal))];
    auto next = model.step(s, action, rng);
    benchmark::DoNotOptimize(next);
    if (next.terminal || model.is_terminal(next.next_state)) {
      s = model.sample_initial_state(rng);
      ++resets;
    } else {
      s = next.next_state;
    }
  }
  state.counters["model_steps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["resets"] = static_cast<double>(resets);
}

template <class Model>
void Improve(benchmark::State& state) {
  const Model model = Problem<Model>::make();
  abt::SolverOptions options = bench_options<Model>();
  const auto episodes = static_cast<std::size_t>(state.range(0));
  std::optional<abt::Solver<Model>> solver;
  double model_steps = 0.0;
  double done = 0.0;
  std::uint64_t seed = 0;
  for (auto _ : state) {
    // Building the solver (and its initial particles) is not what is measured.
    state.PauseTiming();
    solver.reset();
    options.seed = abt::derive_seed(7, seed++);
    solver.emplace(model, options);
    state.ResumeTiming();
    const abt::ImproveResult result = solver->improve(abt::Budget::episodes(episodes));
    benchmark::DoNotOptimize(result);
    model_steps += static_cast<double>(result.model_steps);
    done += static_cast<double>(result.episodes);
  }
  // The last solver is destroyed after the loop, when the timer has stopped.
  state.counters["model_steps"] = benchmark::Counter(model_steps, benchmark::Counter::kIsRate);
  state.counters["episodes"] = benchmark::Counter(done, benchmark::Counter::kIsRate);
  state.counters["steps_per_episode"] = done > 0 ? model_steps / done : 0.0;
}

using abt::models::RockSample;
using abt::models::Tag;
using abt::models::Tiger;

BENCHMARK(BareStep<RockSample>)->Name("BareStep/rocksample(7,8)");
BENCHMARK(BareStep<Tag>)->Name("BareStep/tag");
BENCHMARK(BareStep<Tiger>)->Name("BareStep/tiger");

BENCHMARK(Improve<RockSample>)->Name("Improve/rocksample(7,8)")->Arg(1000)->Arg(10000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(Improve<Tag>)->Name("Improve/tag")->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(Improve<Tiger>)->Name("Improve/tiger")->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
