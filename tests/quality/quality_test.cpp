// Statistical checks of the solver's returns on the classic problems, at
// fixed seeds and episode budgets (so they are deterministic), with explicit
// tolerances. They guard against regressions in planning quality; the figures
// at time budgets, against the peers, are in docs/BENCHMARKS.md.
//
// Figures at these settings and seeds when the tests were written: Tiger
// 15.3 +- 3.2 over 30 runs at 5000 episodes a step (V*(b0) = 19.37), Tag
// -7.9 +- 0.8 and RockSample(7,8) 16.8 +- 0.9 over 40 runs at 2000 episodes.
// A policy that picks uniformly among the legal actions scores about -615 on
// Tiger, -53 on Tag and -0.4 on RockSample(7,8) (2000 episodes of each).

#include <gtest/gtest.h>

#include <abt/abt.hpp>
#include <abt/models/classic.hpp>

#include <cmath>
#include <cstdio>
#include <cstdint>

namespace {

struct Summary {
  double mean = 0.0;
  double standard_error = 0.0;
};

template <class Model>
Summary run(const Model& model, const abt::SolverOptions& options, const abt::RunOptions& run_options,
            int runs) {
  double sum = 0.0;
  double sum2 = 0.0;
  for (int i = 0; i < runs; ++i) {
    const auto result =
        abt::run_episode(model, options, run_options, abt::derive_seed(2026, static_cast<std::uint64_t>(i)));
    EXPECT_NE(result.end, abt::EpisodeEnd::depleted) << "run " << i;
    EXPECT_NE(result.end, abt::EpisodeEnd::no_action) << "run " << i;
    sum += result.discounted_return;
    sum2 += result.discounted_return * result.discounted_return;
  }
  const double mean = sum / runs;
  const double variance = (sum2 - runs * mean * mean) / (runs - 1);
  const Summary summary{mean, std::sqrt(variance / runs)};
  std::printf("mean discounted return %.2f +- %.2f over %d runs\n", summary.mean,
              summary.standard_error, runs);
  return summary;
}

TEST(Quality, TigerIsNearItsOptimalValue) {
  const abt::models::Tiger model;
  abt::SolverOptions options;
  options.exploration = 100.0;
  abt::RunOptions run_options;
  run_options.max_steps = 200;
  run_options.budget = abt::Budget::episodes(5000);
  const Summary s = run(model, options, run_options, 30);
  EXPECT_NEAR(s.mean, model.optimal_initial_value(), 3.0 * s.standard_error)
      << "standard error " << s.standard_error;
  EXPECT_GT(s.mean, 10.0);
}

TEST(Quality, TagCatchesTheOpponent) {
  abt::SolverOptions options;
  options.exploration = 10.0;
  options.min_particles = 5000;
  abt::RunOptions run_options;
  run_options.max_steps = 90;
  run_options.horizon_from_start = true;
  run_options.budget = abt::Budget::episodes(2000);
  const Summary s = run(abt::models::Tag{}, options, run_options, 40);
  EXPECT_GT(s.mean, -9.0) << "standard error " << s.standard_error;
}

TEST(Quality, RockSample78SamplesGoodRocksAndExits) {
  abt::SolverOptions options;
  options.exploration = 5.0;
  options.min_particles = 1000;
  abt::RunOptions run_options;
  run_options.max_steps = 150;
  run_options.budget = abt::Budget::episodes(2000);
  const Summary s = run(abt::models::RockSample(7, 8), options, run_options, 40);
  EXPECT_GT(s.mean, 13.0) << "standard error " << s.standard_error;
}

}  // namespace
