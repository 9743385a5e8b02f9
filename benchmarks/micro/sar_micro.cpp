// abt-sar-micro: the SAR model's parts (footprint_micro.cpp,
// occupancy_micro.cpp) and, here, one VictimSearchModel::step on the paper's
// trial: the bare cost that the solver's model steps per second compare with.
// The states are random walks from the initial belief, drawn beforehand.

#include <benchmark/benchmark.h>

#include <cstddef>
#include <vector>

#include "abt/random.hpp"
#include "abt/sar/flight/scenario.hpp"
#include "abt/sar/victim_search.hpp"

namespace {

using abt::sar::Move;
using abt::sar::VictimSearchModel;

void VictimSearchStep(benchmark::State& state) {
  const VictimSearchModel model(abt::sar::make_problem(abt::sar::default_scenario()));
  abt::Rng rng(42);
  std::vector<VictimSearchModel::State> states;
  std::vector<Move> moves;
  while (states.size() < 4096) {
    VictimSearchModel::State s = model.sample_initial_state(rng);
    for (int t = 0; t < 40 && !model.is_terminal(s) && states.size() < 4096; ++t) {
      const Move a = abt::sar::kMoves[abt::uniform_index(rng, abt::sar::kMoves.size())];
      states.push_back(s);
      moves.push_back(a);
      s = model.step(s, a, rng).next_state;
    }
  }
  std::size_t i = 0;
  for (auto _ : state) {
    auto step = model.step(states[i], moves[i], rng);
    benchmark::DoNotOptimize(step);
    i = (i + 1) % states.size();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(VictimSearchStep);

}  // namespace

BENCHMARK_MAIN();
