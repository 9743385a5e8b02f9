// Determinism across builds: a fixed seed and episode budget must give the
// same tree and the same actions in every build type (Debug, Release, the
// sanitizer build), on every run. The fingerprint below was recorded once;
// a change to it means planning results changed, which a change to the
// solver's algorithm may do on purpose (then record the new value, and say so
// in the commit), but a build flag or a rerun never may.

#include <gtest/gtest.h>

#include <abt/abt.hpp>
#include <abt/models/classic.hpp>

#include <cstdint>

namespace {

// Recorded with GCC 12 on x86-64 at -O0, -O2, -O3 and -O1 with ASan + UBSan:
// the same value in all four.
constexpr std::uint64_t kTagFingerprint = 2547635929079234122ULL;
constexpr std::uint64_t kRockSampleFingerprint = 1456846434488587200ULL;

/// Mixes every step's action, root statistics and tree size into one number.
template <class Model>
std::uint64_t fingerprint(const Model& model, const abt::SolverOptions& options,
                          std::size_t steps, std::size_t episodes, std::uint64_t seed) {
  abt::Rng world(seed);
  abt::Solver<Model> solver(model, options);
  auto state = model.sample_initial_state(world);
  std::uint64_t h = 0;
  auto mix = [&h](std::uint64_t v) { h = abt::mix64(h ^ v); };
  for (std::size_t t = 0; t < steps && !model.is_terminal(state); ++t) {
    solver.improve(abt::Budget::episodes(episodes));
    for (const auto& a : solver.root_actions()) {
      mix(a.visits);
      mix(static_cast<std::uint64_t>(static_cast<std::int64_t>(a.mean_return * 1e9)));
    }
    const auto stats = solver.stats();
    mix(stats.belief_nodes);
    mix(stats.history_entries);
    const auto action = *solver.best_action();
    mix(std::hash<typename Model::Action>{}(action));
    const auto step = model.step(state, action, world);
    solver.update(action, step.observation);
    state = step.next_state;
  }
  return h;
}

TEST(Determinism, TagRunIsTheSameInEveryBuild) {
  abt::SolverOptions options;
  options.exploration = 10.0;
  options.min_particles = 5000;
  options.seed = 99;
  const std::uint64_t first = fingerprint(abt::models::Tag{}, options, 10, 2000, 5);
  EXPECT_EQ(first, fingerprint(abt::models::Tag{}, options, 10, 2000, 5));
  EXPECT_EQ(first, kTagFingerprint);
}

TEST(Determinism, RockSampleRunIsTheSameInEveryBuild) {
  abt::SolverOptions options;
  options.exploration = 5.0;
  options.seed = 98;
  const abt::models::RockSample model(7, 8);
  const std::uint64_t first = fingerprint(model, options, 10, 2000, 6);
  EXPECT_EQ(first, fingerprint(model, options, 10, 2000, 6));
  EXPECT_EQ(first, kRockSampleFingerprint);
}

}  // namespace
