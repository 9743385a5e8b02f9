#pragma once
/// The SAR flight layer and simulator in the package checks: the paper's
/// field trial from abt::sar_flight's built-in scenario (so the YAML,
/// GeographicLib and OctoMap parts are all linked), planned for a few
/// hundred episodes from the start corner; then the flight controller,
/// onboard, against abt::sar_sim's simulated UAV for three planner steps (its
/// planner thread linked too), and the survey map as SVG (abt::sar_sim's
/// reports are drawn with abt::support, which its link line must bring).
/// The model alone: sar_model_check.hpp.

#include <cstdio>
#include <optional>
#include <sstream>
#include <stop_token>
#include <string>

#include "abt/abt.hpp"
#include "abt/sar/flight/onboard_config.hpp"
#include "abt/sar/flight/scenario.hpp"
#include "abt/sar/sim/report.hpp"
#include "abt/sar/sim/scenario.hpp"
#include "abt/sar/sim/vehicle.hpp"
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

/// Stops the loop after three planner steps.
class ThreeSteps final : public abt::sar::ControllerObserver {
 public:
  explicit ThreeSteps(std::stop_source& stop) : stop_(stop) {}
  void on_step(const abt::sar::StepRecord&) override {
    if (++steps_ == 3) stop_.request_stop();
  }

 private:
  std::stop_source& stop_;
  int steps_ = 0;
};

inline int run_onboard_check() {
  abt::sar::OnboardConfig config = abt::sar::default_onboard_config();
  config.settings.flight.mode = abt::sar::FlightMode::offboard;
  config.settings.flight.planner.boot_episodes = 300;
  config.settings.flight.planner.step_episodes = 50;
  config.settings.flight.planner.particles = 100;
  abt::sar::SimulatedVehicle vehicle(abt::sar::with_world(config.scenario),
                                     config.settings.flight.detector, abt::sar::AutopilotSettings{},
                                     std::nullopt, 1);
  abt::sar::FlightController planner(config.scenario, config.settings, 1);
  std::stop_source stop;
  ThreeSteps observer(stop);
  const abt::sar::ControllerRecord record =
      planner.run(vehicle, vehicle, vehicle, vehicle, stop.get_token(), &observer);
  if (record.run.steps.size() != 3 || record.run.end_reason != "stopped") {
    std::printf("sar: the onboard loop flew %zu steps and ended \"%s\"\n", record.run.steps.size(),
                record.run.end_reason.c_str());
    return 1;
  }
  std::printf("sar: onboard, 3 steps, %zu setpoints\n", record.setpoints.size());
  return 0;
}

inline int run_report_check() {
  std::ostringstream svg;
  abt::sar::write_map_svg(svg, abt::sar::default_sim_scenario());
  const std::string text = svg.str();
  if (text.rfind("<?xml", 0) != 0 || text.find("class=\"victim-site\"") == std::string::npos) {
    std::puts("sar: the survey map is not an SVG picture of the sites");
    return 1;
  }
  std::printf("sar: survey map, %zu bytes of SVG\n", text.size());
  return 0;
}

}  // namespace sar_check
