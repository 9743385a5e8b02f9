#include "abt/sar/sim/mission.hpp"

#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "abt/errors.hpp"
#include "abt/random.hpp"
#include "abt/sar/detail/format.hpp"
#include "abt/sar/flight/controller.hpp"
#include "abt/sar/sim/vehicle.hpp"

namespace abt::sar {

namespace {

/// Records the true position wherever the controller samples its path.
class TruthPath final : public ControllerObserver {
 public:
  TruthPath(const SimulatedVehicle& vehicle, bool keep) : vehicle_(vehicle), keep_(keep) {}
  void on_path(const PathSample& sample) override {
    if (keep_) path.push_back({sample.time, vehicle_.position(), sample.planning});
  }
  std::vector<PathSample> path;

 private:
  const SimulatedVehicle& vehicle_;
  bool keep_;
};

}  // namespace

void MissionSettings::validate(std::string_view where) const {
  FlightSettings::validate(where);
  autopilot.validate(std::string(where) + ".autopilot");
  if (!(std::isfinite(control_period) && control_period > 0.0)) {
    detail::raise<InvalidArgument>(std::string(where) + ".control_period: must be positive, got " +
                                   detail::format_number(control_period));
  }
}

void score_reports(RunRecord& run, double match_radius) {
  run.true_positive = false;
  run.false_positive = false;
  run.time_to_locate.reset();
  for (const VictimReport& r : run.reports) {
    const bool at_victim = run.victim && (r.position - *run.victim).norm() <= match_radius;
    if (at_victim) {
      if (!run.true_positive) run.time_to_locate = r.time;
      run.true_positive = true;
    } else {
      run.false_positive = true;
    }
  }
  run.false_negative = run.victim.has_value() && !run.true_positive;
}

void count_steps_over_victim(RunRecord& run, const Camera& camera, double yaw) {
  run.steps_over_victim = 0;
  run.silent_over_victim = 0;
  run.confidence_over_victim.clear();
  if (!run.victim) return;
  for (const StepRecord& step : run.steps) {
    const SearchObservation& o = step.observation;
    const Eigen::Vector3d reported{o.x, o.y, o.z};
    if (!reported.allFinite() || !project_footprint(camera, reported, yaw).contains(*run.victim)) {
      continue;
    }
    ++run.steps_over_victim;
    run.silent_over_victim += o.detected ? 0 : 1;
    if (o.detected) run.confidence_over_victim.emplace_back(o.z, o.confidence);
  }
}

RunRecord run_mission(const SimScenario& scenario, const MissionSettings& settings,
                      std::optional<Eigen::Vector2d> victim, std::string site, std::uint64_t seed) {
  settings.validate();
  if (victim && !victim->allFinite()) {
    detail::raise<InvalidArgument>("run_mission: the victim position is not finite");
  }
  AutopilotSettings autopilot = settings.autopilot;
  autopilot.acceptance_radius = settings.acceptance_radius;
  SimulatedVehicle vehicle(scenario, settings.detector, autopilot, victim, seed,
                           settings.control_period);

  // The controller as onboard, but waited for: a simulated clock stands
  // still while the planner computes, and the episode budgets make the run
  // the same on any machine.
  ControllerSettings control;
  control.flight = settings;
  control.hard_deadlines = false;
  control.tick = settings.control_period;
  FlightController controller(
      scenario, control,
      std::make_unique<AbtPlanner>(scenario, settings.planner, derive_seed(seed, 2)));
  TruthPath truth(vehicle, settings.keep_trace);
  ControllerRecord flown = controller.run(
      VehicleLink{vehicle, vehicle, vehicle, vehicle, &vehicle}, vehicle.crash_token(), &truth);

  RunRecord record;
  static_cast<FlightRecord&>(record) = std::move(flown.run);
  record.path = std::move(truth.path);
  record.site = std::move(site);
  record.seed = seed;
  record.victim = victim;
  record.mean_wind = vehicle.world().mean_wind_speed();
  record.distance = vehicle.autopilot().distance_flown();
  record.crashed = vehicle.crashed();
  if (record.crashed) record.end_reason = "crashed";
  score_reports(record, scenario.world.match_radius);
  count_steps_over_victim(record, scenario.camera, scenario.settings.yaw);
  return record;
}

}  // namespace abt::sar
