// How fast .pomdp files load: the corpus's largest file (RockSample(4,4),
// 257 states) and a RockSample(5,7) written by abt's own writer (3201 states,
// the size of ZMDP's RockSample_5_7.pomdp, which is not in the corpus), and
// one model step. Run: abt-pomdp-micro [--benchmark_filter=...].
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "abt/pomdp_file/read.hpp"
#include "abt/pomdp_file/write.hpp"
#include "abt/random.hpp"

namespace {

using abt::pomdp_file::Outcome;
using abt::pomdp_file::TabularDefinition;

/// RockSample(n, k) as a table (Smith & Simmons 2004): an n x n grid, k rocks
/// at fixed cells, each good or bad. Actions north, south, east, west, sample
/// and one check per rock; east from the last column exits (+10) into an
/// absorbing state. Sampling a good rock pays 10 and makes it bad, a bad one
/// costs 10, sampling where there is no rock costs 100. A check reports the
/// rock's value correctly with probability (1 + 2^(-d / 20)) / 2 at distance
/// d; every other action observes "bad" for certain (the corpus's RockSample
/// file has two observations and no "none"). Rock cells are this file's own.
TabularDefinition rocksample(int n, int k) {
  std::vector<std::pair<int, int>> rocks;
  for (int i = 0; i < k; ++i) rocks.push_back({(i * 3 + 1) % n, (i * 2) % n});
  const std::uint32_t values = 1u << k;
  const std::uint32_t exit = static_cast<std::uint32_t>(n * n) * values;
  const std::uint32_t S = exit + 1;
  const std::uint32_t A = 5 + static_cast<std::uint32_t>(k);
  TabularDefinition d;
  for (std::uint32_t s = 0; s < S; ++s) d.state_names.push_back("s" + std::to_string(s));
  d.action_names = {"north", "south", "east", "west", "sample"};
  for (int i = 0; i < k; ++i) d.action_names.push_back("check" + std::to_string(i));
  d.observation_names = {"good", "bad"};
  d.discount = 0.95;
  d.start.assign(S, 0.0);
  const int start_cell = (n / 2) * n;
  for (std::uint32_t v = 0; v < values; ++v) {
    d.start[static_cast<std::size_t>(start_cell) * values + v] = 1.0 / values;
  }
  d.transitions.resize(static_cast<std::size_t>(A) * S);
  d.observations.resize(static_cast<std::size_t>(A) * S);
  std::vector<double> reward(static_cast<std::size_t>(A) * S, 0.0);
  for (std::uint32_t a = 0; a < A; ++a) {
    for (std::uint32_t s = 0; s < S; ++s) {
      const std::size_t row = static_cast<std::size_t>(a) * S + s;
      if (s == exit) {
        d.transitions[row] = {{exit, 1.0}};
        d.observations[row] = {{1, 1.0}};
        continue;
      }
      const int cell = static_cast<int>(s / values);
      const std::uint32_t v = s % values;
      int r = cell / n;
      int c = cell % n;
      std::uint32_t next = s;
      if (a == 0 && r > 0) --r;
      if (a == 1 && r + 1 < n) ++r;
      if (a == 3 && c > 0) --c;
      if (a <= 3) next = static_cast<std::uint32_t>(r * n + c) * values + v;
      if (a == 2) {
        if (c + 1 == n) {
          next = exit;
          reward[row] = 10.0;
        } else {
          next = static_cast<std::uint32_t>(r * n + c + 1) * values + v;
        }
      }
      if (a == 4) {
        reward[row] = -100.0;
        for (int i = 0; i < k; ++i) {
          if (rocks[static_cast<std::size_t>(i)] == std::pair{r, c}) {
            const bool good = (v >> i) & 1u;
            reward[row] = good ? 10.0 : -10.0;
            next = static_cast<std::uint32_t>(cell) * values + (v & ~(1u << i));
          }
        }
      }
      d.transitions[row] = {{next, 1.0}};
      if (a >= 5) {
        const auto [rr, rc] = rocks[a - 5];
        const double distance = std::hypot(rr - r, rc - c);
        const double correct = (1.0 + std::exp2(-distance / 20.0)) / 2.0;
        const bool good = (v >> (a - 5)) & 1u;
        // O is conditioned on the state reached, which a check leaves as it is.
        const double p_good = good ? correct : 1.0 - correct;
        d.observations[static_cast<std::size_t>(a) * S + next] = {{0, p_good}, {1, 1.0 - p_good}};
      }
    }
  }
  for (std::uint32_t a = 0; a < A; ++a) {
    for (std::uint32_t s = 0; s < S; ++s) {
      auto& o = d.observations[static_cast<std::size_t>(a) * S + s];
      if (o.empty()) o = {{1, 1.0}};
    }
  }
  d.reward = [reward, S](std::uint32_t a, std::uint32_t s, std::uint32_t, std::uint32_t) {
    return reward[static_cast<std::size_t>(a) * S + s];
  };
  return d;
}

const std::string& rocksample57_text() {
  static const std::string text =
      abt::pomdp_file::to_pomdp_text(abt::pomdp_file::TabularModel(rocksample(5, 7)));
  return text;
}

void BM_ParseRockSample57(benchmark::State& state) {
  const std::string& text = rocksample57_text();
  std::size_t states = 0;
  for (auto _ : state) {
    auto loaded = abt::pomdp_file::parse_pomdp(text, "RockSample(5,7)");
    states = loaded.model.state_count();
    benchmark::DoNotOptimize(states);
  }
  state.counters["states"] = static_cast<double>(states);
  state.counters["MB"] = static_cast<double>(text.size()) / 1e6;
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
}
BENCHMARK(BM_ParseRockSample57)->Unit(benchmark::kMillisecond);

void BM_ReadCorpusRockSample44(benchmark::State& state) {
  const std::string path = std::string(ABT_POMDP_DATA_DIR) + "/pomdp/RockSample_4_4.pomdp";
  for (auto _ : state) {
    auto loaded = abt::pomdp_file::read_model_file(path);
    benchmark::DoNotOptimize(loaded.model.state_count());
  }
}
BENCHMARK(BM_ReadCorpusRockSample44)->Unit(benchmark::kMillisecond);

void BM_StepRockSample57(benchmark::State& state) {
  const abt::pomdp_file::TabularModel model(rocksample(5, 7));
  abt::Rng rng(1);
  auto s = model.sample_initial_state(rng);
  const auto a = model.actions(s)[6];  // a check: two observations to draw from
  for (auto _ : state) {
    auto step = model.step(s, a, rng);
    benchmark::DoNotOptimize(step);
  }
}
BENCHMARK(BM_StepRockSample57);

}  // namespace

BENCHMARK_MAIN();
