#pragma once
// Private to abt::sar's sources: how the mission simulator and the onboard
// runtime set up and read the ABT planner of the VictimSearchModel.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "abt/sar/flight/flight.hpp"
#include "abt/sar/victim_search.hpp"
#include "abt/solver.hpp"

namespace abt::detail {

/// The solver's options for a planner budget. An unexpected observation is
/// common (measured against modelled confidence); few rejection attempts per
/// missing particle keep its update short, and the model's particle
/// generation fills the rest.
inline SolverOptions planner_options(const sar::PlannerBudget& budget, std::uint64_t seed) {
  SolverOptions options;
  options.exploration = budget.exploration;
  options.max_depth = budget.max_depth;
  options.rollout_depth = budget.max_depth;
  options.min_particles = budget.particles;
  options.initial_particles = budget.particles;
  options.replenish_attempts_per_particle = 10;
  options.seed = seed;
  options.paired_root = budget.paired_root;
  options.default_margin = budget.default_margin;
  return options;
}

/// The share of the root belief's particles without a victim.
inline double absent_share(const Solver<sar::VictimSearchModel>& solver) {
  const std::vector<sar::SearchState> particles = solver.root_particles();
  if (particles.empty()) return 0.0;
  const auto absent = std::count_if(particles.begin(), particles.end(),
                                    [](const sar::SearchState& s) { return !s.victim_present; });
  return static_cast<double>(absent) / static_cast<double>(particles.size());
}

}  // namespace abt::detail
