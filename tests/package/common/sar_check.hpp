#pragma once
/// The SAR half of the package checks: the paper's field trial from abt::sar
/// (its built-in scenario, so the YAML, GeographicLib and OctoMap parts are
/// all linked), planned for a few hundred episodes from the start corner.

#include <cstdio>
#include <optional>
#include <string>

#include "abt/abt.hpp"
#include "abt/sar/scenario.hpp"
#include "abt/sar/victim_search.hpp"

namespace sar_check {

inline int run_search_check() {
  const abt::sar::Scenario scenario = abt::sar::default_scenario();
  if (scenario.area.size() != 4 || !(scenario.area[2].y() > 62.0 && scenario.area[2].y() < 63.0)) {
    std::puts("sar: the default scenario's area is not the paper's survey");
    return 1;
  }
  abt::SolverOptions options;
  options.seed = 1;
  options.exploration = 50.0;
  abt::Solver<abt::sar::VictimSearchModel> solver(
      abt::sar::VictimSearchModel(abt::sar::make_problem(scenario)), options);
  solver.improve(abt::Budget::episodes(300));
  const std::optional<abt::sar::Move> action = solver.best_action();
  if (!action) {
    std::puts("sar: no best action after 300 episodes");
    return 1;
  }
  std::printf("sar: first action %s\n", std::string(abt::sar::to_string(*action)).c_str());
  return 0;
}

}  // namespace sar_check
