#pragma once
// The paper's field trial as a planner problem without noise, so that steps
// are exact: shared by the model's tests (victim_search, changes, sweep).

#include "abt/sar/flight/scenario.hpp"
#include "abt/sar/victim_search.hpp"

namespace abt::sar::test {

/// The built-in trial's problem with no position or victim-estimate noise.
inline SearchProblem exact_trial_problem() {
  SearchProblem p = make_problem(default_scenario());
  p.settings.position_noise = 0.0;
  p.settings.victim_position_noise = 0.0;
  return p;
}

}  // namespace abt::sar::test
