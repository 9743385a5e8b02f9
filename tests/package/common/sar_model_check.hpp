#pragma once
/// The SAR model alone (abt::sar, linked without the flight layer): a
/// victim search built in code, with no scenario file, planned for a few
/// hundred episodes. The program that runs it links abt::sar and nothing of
/// the flight layer or the simulator, so it shows that the model's link line
/// needs neither yaml-cpp nor nlohmann-json.

#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "abt/abt.hpp"
#include "abt/sar/footprint_map.hpp"
#include "abt/sar/occupancy.hpp"
#include "abt/sar/victim_search.hpp"

namespace sar_model_check {

inline int run_model_check() {
  abt::sar::SearchProblem problem;
  problem.area = {{0.0, 0.0}, {40.0, 0.0}, {40.0, 60.0}, {0.0, 60.0}};
  problem.camera = abt::sar::Camera::rgb();
  problem.occupancy = abt::sar::OccupancyMap::from_scene(abt::sar::Scene{});
  problem.seen = std::make_shared<const abt::sar::FootprintMap>(problem.area, 0.5);
  problem.start = {2.0, 2.0, problem.settings.z_max};
  abt::SolverOptions options;
  options.seed = 1;
  options.exploration = 50.0;
  abt::Solver<abt::sar::VictimSearchModel> solver(abt::sar::VictimSearchModel(problem), options);
  solver.improve(abt::Budget::episodes(300));
  const std::optional<abt::sar::Move> action = solver.best_action();
  if (!action) {
    std::puts("sar model: no best action after 300 episodes");
    return 1;
  }
  std::printf("sar model: first action %s\n", std::string(abt::sar::to_string(*action)).c_str());
  return 0;
}

}  // namespace sar_model_check
