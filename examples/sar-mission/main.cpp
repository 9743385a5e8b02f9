// sar-mission: simulates the paper's UAV search missions (Sandino et al.
// 2022) and writes what a rescue team and a researcher read: victim
// coordinates, the paper's tables and pictures. See docs/SAR.md.
//
//   sar-mission run       one mission in one flight mode, with pictures
//   sar-mission evaluate  Monte Carlo runs per mode and victim site: the tables
//                         and a summary picture
//   sar-mission plan      the mission mode's lawnmower as a QGroundControl .plan
//   sar-mission onboard   the onboard loop (as the ROS node runs it) against the
//                         simulated UAV, in simulated time: a dry run of a
//                         configuration (docs/INTEGRATION.md)

#include <CLI/CLI.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "abt/sar/flight/lawnmower.hpp"
#include "abt/sar/flight/onboard_config.hpp"
#include "abt/sar/flight/preset.hpp"
#include "abt/sar/flight/scenario.hpp"
#include "abt/sar/sim/evaluation.hpp"
#include "abt/sar/sim/mission.hpp"
#include "abt/sar/sim/report.hpp"
#include "abt/sar/sim/scenario.hpp"
#include "abt/sar/sim/vehicle.hpp"
#include "abt/support/format.hpp"
#include "abt/support/progress.hpp"

namespace fs = std::filesystem;
using namespace abt::sar;

namespace {

/// A bad command line: exit status 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Options {
  std::string scenario;
  std::vector<std::string> modes;
  std::vector<std::string> sites;
  std::string detector = "rgb";
  std::string survey_plan;
  std::size_t runs = 100;
  std::uint64_t seed = 1;
  std::string out = "sar-mission-out";
  std::size_t step_episodes = PlannerBudget{}.step_episodes;
  std::size_t boot_episodes = PlannerBudget{}.boot_episodes;
  double step_wall_ms = 0.0;
  double boot_wall_ms = 0.0;
  double exploration = PlannerBudget{}.exploration;
  double default_margin = PlannerBudget{}.default_margin;
  std::size_t max_depth = PlannerBudget{}.max_depth;
  std::size_t threads = 0;
  std::vector<std::size_t> particle_steps;
  std::string preset = "revised";
  std::optional<double> threshold;
  std::optional<std::size_t> inspection_steps;
  bool no_progress = false;
  std::string config;
  std::optional<std::uint64_t> onboard_seed;
};

SimScenario load(const Options& o) {
  return o.scenario.empty() ? default_sim_scenario() : load_sim_scenario(o.scenario);
}

/// The detector profile and the payload it runs on: `thermal` swaps the
/// scenario's camera for the thermal one (the paper's second payload).
DetectorProfile detector_for(const Options& o, Scenario& scenario) {
  const bool file = o.detector.find('/') != std::string::npos || o.detector.ends_with(".yaml") ||
                    o.detector.ends_with(".yml");
  DetectorProfile profile =
      file ? load_detector_profile(o.detector) : DetectorProfile::builtin(o.detector);
  if (const std::optional<Camera> camera = preset_camera(profile)) scenario.camera = *camera;
  return profile;
}

/// The detector, the planner preset for its payload, then --threshold.
MissionSettings mission_settings(const Options& o, Scenario& scenario) {
  MissionSettings s;
  s.detector = detector_for(o, scenario);
  const PlannerPreset preset = parse_planner_preset(o.preset, "--preset");
  scenario.settings = preset_settings(scenario, s.detector, preset);
  s.planner = preset_budget(s.planner, preset);
  if (o.threshold) {
    if (!(*o.threshold > scenario.settings.zeta_min && *o.threshold <= 1.0)) {
      throw UsageError("--threshold " + abt::support::format_number(*o.threshold) +
                       ": must be above planner.zeta_min (" +
                       abt::support::format_number(scenario.settings.zeta_min) + ") and at most 1");
    }
    scenario.settings.threshold = *o.threshold;
  }
  s.planner.step_episodes = o.step_episodes;
  s.planner.boot_episodes = o.boot_episodes;
  s.planner.step_wall = std::chrono::milliseconds(std::llround(o.step_wall_ms));
  s.planner.boot_wall = std::chrono::milliseconds(std::llround(o.boot_wall_ms));
  s.planner.exploration = o.exploration;
  s.planner.default_margin = o.default_margin;
  s.planner.max_depth = o.max_depth;
  s.particle_steps = o.particle_steps;
  if (o.inspection_steps) s.max_inspection_steps = *o.inspection_steps;
  if (!o.survey_plan.empty())
    s.survey_waypoints = read_mission_waypoints(o.survey_plan, scenario.frame);
  return s;
}

std::vector<FlightMode> modes_of(const Options& o) {
  std::vector<FlightMode> modes;
  for (const std::string& m : o.modes) modes.push_back(parse_flight_mode(m));
  if (modes.empty()) modes = {FlightMode::mission, FlightMode::offboard, FlightMode::hybrid};
  return modes;
}

/// A finite number that is the whole of `text` (no sign of '+', no spaces).
std::optional<double> whole_number(std::string_view text) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, value);
  if (text.empty() || error != std::errc{} || stop != end || !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

/// A site name of the scenario, "none", or "x,y" in local metres (exactly
/// two finite numbers), where the victim can lie.
std::optional<Eigen::Vector2d> victim_at(const SimScenario& scenario, const std::string& site) {
  const auto comma = site.find(',');
  if (comma != std::string::npos) {
    const std::optional<double> x = whole_number(std::string_view(site).substr(0, comma));
    const std::optional<double> y = whole_number(std::string_view(site).substr(comma + 1));
    if (!x || !y) {
      throw UsageError("--site " + site +
                       ": expected a site name or x,y, two finite numbers in metres (such as "
                       "12.5,30)");
    }
    const Eigen::Vector2d position{*x, *y};
    if (const std::optional<std::string> fault = victim_site_fault(scenario, position)) {
      throw UsageError("--site " + site + ": (" + abt::support::format_number(*x) + ", " +
                       abt::support::format_number(*y) + ") " + *fault);
    }
    return position;
  }
  if (site == "none") return std::nullopt;
  try {
    return scenario.world.site(site).position;
  } catch (const abt::InvalidArgument& e) {
    throw UsageError("--site " + site + ": " + e.what());
  }
}

/// The sites a command flies without --site: the scenario's own.
std::vector<std::string> scenario_sites(const SimScenario& scenario) {
  std::vector<std::string> names;
  for (const VictimSite& site : scenario.world.sites) names.push_back(site.name);
  if (names.empty()) {
    throw UsageError("the scenario has no world.sites: give --site (random, none or x,y)");
  }
  return names;
}

std::ofstream open_out(const fs::path& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
  return out;
}

template <class Write>
fs::path write_file(const fs::path& dir, const std::string& name, Write&& write) {
  const fs::path path = dir / name;
  std::ofstream out = open_out(path);
  write(out);
  out.close();
  if (!out) throw std::runtime_error(path.string() + ": write failed");
  return path;
}

void make_dir(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir.string() + ": cannot create the folder: " + ec.message());
}

/// A figure of the printed summary; "-" for one that is not finite (none).
std::string fmt(double v, int decimals) { return abt::support::format_finite(v, decimals); }

int run_command(const Options& o) {
  SimScenario scenario = load(o);
  MissionSettings settings = mission_settings(o, scenario);
  const std::vector<FlightMode> modes = modes_of(o);
  if (modes.size() != 1)
    throw UsageError("run flies one mode: give --mode mission|offboard|hybrid");
  settings.mode = modes.front();
  const std::string site = o.sites.empty() ? scenario_sites(scenario).front() : o.sites.front();
  const std::optional<Eigen::Vector2d> victim = site == kRandomSite
                                                    ? std::optional(random_victim(scenario, o.seed))
                                                    : victim_at(scenario, site);
  if (settings.particle_steps.empty()) settings.particle_steps = {0, 3, 8, 15};
  const RunRecord run = run_mission(scenario, settings, victim, site, o.seed);

  const fs::path dir = o.out;
  make_dir(dir);
  std::vector<fs::path> written;
  const std::span<const RunRecord> one(&run, 1);
  written.push_back(
      write_file(dir, "map.svg", [&](std::ostream& s) { write_map_svg(s, scenario); }));
  written.push_back(
      write_file(dir, "path.svg", [&](std::ostream& s) { write_paths_svg(s, scenario, one); }));
  for (const ParticleSnapshot& p : run.particles) {
    written.push_back(
        write_file(dir, "particles-step" + std::to_string(p.step) + ".svg",
                   [&](std::ostream& s) { write_particles_svg(s, scenario, run, p); }));
  }
  written.push_back(write_file(dir, "reports.geojson",
                               [&](std::ostream& s) { write_reports_geojson(s, scenario, one); }));
  written.push_back(write_file(dir, "reports.csv",
                               [&](std::ostream& s) { write_reports_csv(s, scenario, one); }));
  written.push_back(
      write_file(dir, "run.json", [&](std::ostream& s) { write_run_json(s, scenario, run); }));

  std::cout << "sar-mission run: " << scenario.name << ", " << to_string(run.mode)
            << " mode, victim " << site << ", detector " << settings.detector.name << ", preset "
            << o.preset << " (zeta " << fmt(scenario.settings.threshold, 2) << "), seed " << o.seed
            << "\n";
  std::cout << "  flight " << fmt(run.flight_time, 1) << " s, " << fmt(run.distance, 1) << " m, "
            << run.frames << " frames, mean wind " << fmt(run.mean_wind * 3.6, 1) << " km/h; "
            << run.end_reason << "\n";
  if (!run.steps.empty()) {
    std::cout << "  planner: " << run.steps.size() << " steps, " << run.inspections.size()
              << " inspections, longest step planning " << fmt(run.max_planning_ms, 1) << " ms\n";
  }
  for (const VictimReport& r : run.reports) {
    const GeoPoint g = scenario.frame.to_geodetic({r.position.x(), r.position.y(), 0.0});
    std::cout << "  victim reported at t = " << fmt(r.time, 1) << " s: lat "
              << fmt(g.latitude_deg, 7) << ", lon " << fmt(g.longitude_deg, 7) << " (local "
              << fmt(r.position.x(), 1) << ", " << fmt(r.position.y(), 1) << " m), confidence "
              << fmt(r.confidence, 2) << "\n";
  }
  if (run.reports.empty()) std::cout << "  no victim reported\n";
  std::cout << "  outcome: " << (run.true_positive ? "true positive" : "no true positive")
            << (run.false_positive ? ", false positive" : "") << "\n";
  std::cout << "  wrote:\n";
  for (const fs::path& p : written) std::cout << "    " << p.string() << "\n";
  return 0;
}

int evaluate_command(const Options& o) {
  SimScenario scenario = load(o);
  const MissionSettings settings = mission_settings(o, scenario);
  EvaluationPlan plan;
  plan.modes = modes_of(o);
  plan.sites = o.sites.empty() ? scenario_sites(scenario) : o.sites;
  for (const std::string& site : plan.sites) {
    if (site != kRandomSite) (void)victim_at(scenario, site);
  }
  plan.runs = o.runs;
  plan.seed = o.seed;
  plan.threads = o.threads;
  const std::size_t total = plan.modes.size() * plan.sites.size() * plan.runs;
  abt::support::ProgressBar bar(std::cerr, total,
                               !o.no_progress && abt::support::stderr_is_terminal());
  const auto started = std::chrono::steady_clock::now();
  const Evaluation result =
      evaluate(scenario, settings, plan, [&](std::size_t done, std::size_t) { bar.update(done); });
  bar.finish();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  const fs::path dir = o.out;
  make_dir(dir);
  const std::string tables = format_tables(result.cells);
  std::vector<fs::path> written;
  written.push_back(write_file(dir, "tables.md", [&](std::ostream& s) { s << tables; }));
  written.push_back(write_file(
      dir, "summary.svg", [&](std::ostream& s) { write_summary_svg(s, scenario, result.cells); }));
  written.push_back(write_file(dir, "reports.geojson", [&](std::ostream& s) {
    write_reports_geojson(s, scenario, result.runs);
  }));
  written.push_back(write_file(
      dir, "reports.csv", [&](std::ostream& s) { write_reports_csv(s, scenario, result.runs); }));
  written.push_back(write_file(
      dir, "runs.jsonl", [&](std::ostream& s) { write_runs_jsonl(s, scenario, result.runs); }));
  std::size_t first = 0;
  for (FlightMode mode : plan.modes) {
    for (const std::string& site : plan.sites) {
      const std::span<const RunRecord> runs(result.runs.data() + first, plan.runs);
      first += plan.runs;
      const std::string stem = std::string(to_string(mode)) + "-" + site;
      written.push_back(write_file(dir, "heatmap-" + stem + ".svg",
                                   [&](std::ostream& s) { write_heatmap_svg(s, scenario, runs); }));
      written.push_back(write_file(dir, "paths-" + stem + ".svg", [&](std::ostream& s) {
        write_paths_svg(s, scenario, runs.first(std::min<std::size_t>(runs.size(), 10)));
      }));
    }
  }
  std::cout << tables << "\n";
  std::cout << "sar-mission evaluate: " << result.runs.size() << " runs in " << fmt(seconds, 1)
            << " s ("
            << (plan.threads == 0 ? std::string("all cores")
                                  : std::to_string(plan.threads) + " threads")
            << "); planning " << settings.planner.step_episodes << " episodes a step, preset "
            << o.preset << ", zeta " << fmt(scenario.settings.threshold, 2) << "\n";
  std::cout << "  wrote:\n";
  for (const fs::path& p : written) std::cout << "    " << p.string() << "\n";
  return 0;
}

int plan_command(const Options& o) {
  SimScenario scenario = load(o);
  (void)detector_for(o, scenario);
  const std::vector<Eigen::Vector3d> waypoints = survey_lawnmower(scenario);
  fs::path path = o.out;
  if (path.extension() != ".plan") {
    make_dir(path);
    path /= "survey.plan";
  }
  write_mission_plan(path, waypoints, scenario.frame, scenario.area, scenario.home,
                     scenario.survey.speed);
  std::cout << "sar-mission plan: " << waypoints.size() << " waypoints, "
            << fmt(path_length(waypoints), 1) << " m at " << fmt(scenario.survey.altitude, 1)
            << " m, about " << fmt(path_length(waypoints) / scenario.survey.speed, 1) << " s at "
            << fmt(scenario.survey.speed, 1) << " m/s\n  wrote " << path.string() << "\n";
  return 0;
}

double median(std::vector<double> values) {
  if (values.empty()) return std::nan("");
  const auto mid = values.begin() + static_cast<long>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

int onboard_command(const Options& o) {
  OnboardConfig config =
      o.config.empty() ? default_onboard_config() : load_onboard_config(o.config);
  if (!o.modes.empty()) {
    if (o.modes.size() != 1) throw UsageError("onboard flies one mode: give --mode once");
    config.settings.flight.mode = parse_flight_mode(o.modes.front());
  }
  const std::uint64_t seed = o.onboard_seed.value_or(config.seed);
  // The scenario's world section, for the simulated vehicle.
  const SimScenario scenario = with_world(config.scenario);
  const std::string site = o.sites.empty() ? scenario_sites(scenario).front() : o.sites.front();
  const std::optional<Eigen::Vector2d> victim = site == kRandomSite
                                                    ? std::optional(random_victim(scenario, seed))
                                                    : victim_at(scenario, site);
  const FlightSettings& flight = config.settings.flight;
  AutopilotSettings autopilot;
  autopilot.acceptance_radius = flight.acceptance_radius;
  SimulatedVehicle vehicle(scenario, flight.detector, autopilot, victim, seed);
  FlightController planner(config.scenario, config.settings, seed);
  // As a binding without a waypoint mission flies it: the survey as setpoints.
  ControllerRecord record = planner.run(vehicle, vehicle, vehicle, vehicle);
  RunRecord run;
  static_cast<FlightRecord&>(run) = std::move(record.run);
  run.site = site;
  run.seed = seed;
  run.victim = victim;
  run.mean_wind = vehicle.world().mean_wind_speed();
  run.distance = vehicle.autopilot().distance_flown();
  score_reports(run, scenario.world.match_radius);
  count_steps_over_victim(run, scenario.camera, scenario.settings.yaw);

  const fs::path dir = o.out;
  make_dir(dir);
  std::vector<fs::path> written;
  const std::span<const RunRecord> one(&run, 1);
  written.push_back(
      write_file(dir, "path.svg", [&](std::ostream& s) { write_paths_svg(s, scenario, one); }));
  written.push_back(write_file(dir, "reports.geojson",
                               [&](std::ostream& s) { write_reports_geojson(s, scenario, one); }));
  written.push_back(
      write_file(dir, "run.json", [&](std::ostream& s) { write_run_json(s, scenario, run); }));

  std::vector<double> answered;
  for (const StepRecord& step : run.steps) {
    if (step.update.rfind("skipped", 0) != 0) answered.push_back(step.planning_ms);
  }
  std::size_t clamped = 0;
  std::size_t held = 0;
  for (const SetpointRecord& sp : record.setpoints) {
    clamped += sp.guard == SetpointGuard::Action::clamped ? 1 : 0;
    held += sp.guard == SetpointGuard::Action::held ? 1 : 0;
  }
  std::cout << "sar-mission onboard: " << scenario.name << ", " << to_string(run.mode)
            << " mode, victim " << site << ", "
            << (o.config.empty() ? std::string("built-in configuration") : o.config) << ", seed "
            << seed << " (simulated time)\n";
  std::cout << "  flight " << fmt(run.flight_time, 1) << " s, " << fmt(run.distance, 1) << " m, "
            << run.frames << " frames; " << run.end_reason << "\n";
  std::cout << "  planner: " << run.steps.size() << " steps, " << record.late_steps
            << " late; observation to setpoint median " << fmt(median(answered), 1)
            << " ms, longest " << fmt(record.max_response_ms, 1) << " ms (deadline "
            << config.settings.step_deadline.count() << " ms)\n";
  std::cout << "  setpoints: " << record.setpoints.size() << " sent, " << clamped
            << " moved in by the guard (to " << fmt(config.settings.guard_margin, 1)
            << " m inside the area and within the altitude limits), " << held << " held\n";
  std::cout << "  faults: " << (record.faults.empty() ? "none" : "") << "\n";
  for (const FaultRecord& f : record.faults) {
    std::cout << "    t = " << fmt(f.time, 1) << " s: " << f.reason << "\n";
  }
  for (const VictimReport& r : run.reports) {
    const GeoPoint g = scenario.frame.to_geodetic({r.position.x(), r.position.y(), 0.0});
    const std::string off =
        victim ? ", " + fmt((r.position - *victim).norm(), 1) + " m from the truth" : "";
    std::cout << "  victim reported at t = " << fmt(r.time, 1) << " s: lat "
              << fmt(g.latitude_deg, 7) << ", lon " << fmt(g.longitude_deg, 7) << " (local "
              << fmt(r.position.x(), 1) << ", " << fmt(r.position.y(), 1) << " m), confidence "
              << fmt(r.confidence, 2) << off << "\n";
  }
  if (run.reports.empty()) std::cout << "  no victim reported\n";
  std::cout << "  wrote:\n";
  for (const fs::path& p : written) std::cout << "    " << p.string() << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "sar-mission: simulated UAV search-and-rescue missions (Sandino et al. 2022) "
      "in mission, offboard and hybrid flight modes",
      "sar-mission"};
  app.require_subcommand(1);
  Options o;
  const auto common = [&](CLI::App* cmd) {
    cmd->add_option("--scenario", o.scenario,
                    "Scenario YAML (default: the built-in paper field trial)")
        ->type_name("FILE");
    cmd->add_option(
           "--detector", o.detector,
           "Detector profile: rgb (MobileNet SSD), thermal (TinyYoloV2, thermal camera) or a "
           "profile YAML")
        ->capture_default_str();
    cmd->add_option("--out", o.out, "Output folder")->capture_default_str();
  };
  const auto planner = [&](CLI::App* cmd) {
    cmd->add_option("--mode", o.modes, "Flight mode(s): mission, offboard, hybrid")
        ->delimiter(',')
        ->type_name("MODE[,MODE...]");

    cmd->add_option("--seed", o.seed, "Seed")->capture_default_str();
    cmd->add_option("--episodes", o.step_episodes, "Planner episodes per 4 s step")
        ->capture_default_str();
    cmd->add_option("--boot-episodes", o.boot_episodes, "Planner episodes of the boot planning")
        ->capture_default_str();
    cmd->add_option("--step-ms", o.step_wall_ms,
                    "Plan each step against the wall clock (ms) instead");
    cmd->add_option("--boot-ms", o.boot_wall_ms,
                    "Boot planning against the wall clock (ms) instead");
    cmd->add_option("--exploration", o.exploration, "UCB exploration constant")
        ->capture_default_str();
    cmd->add_option("--default-margin", o.default_margin,
                    "Offboard: standard errors by which a move must beat the survey's next "
                    "stretch in the paired episodes for the planner to leave the survey")
        ->capture_default_str();
    cmd->add_option("--max-depth", o.max_depth,
                    "Planning horizon: planner steps an episode looks ahead before the "
                    "model's heuristic values the rest")
        ->check(CLI::Range(std::size_t{1}, std::size_t{1000}))
        ->capture_default_str();
    cmd->add_option("--preset", o.preset,
                    "Planner preset: revised (this project's) or paper (Sandino et al.'s "
                    "configuration, for the paper's tables)")
        ->check(CLI::IsMember({"revised", "paper"}))
        ->capture_default_str();
    cmd->add_option("--threshold", o.threshold,
                    "Confirmation threshold zeta (default: the detector's under --preset "
                    "revised, the scenario's planner.threshold under paper)");
    cmd->add_option("--inspection-steps", o.inspection_steps,
                    "Hybrid: the most planner steps of one inspection (default 30)");
    cmd->add_option("--survey-plan", o.survey_plan,
                    "Fly the survey of a QGroundControl .plan instead of the generated lawnmower")
        ->type_name("FILE");
  };
  CLI::App* run = app.add_subcommand("run", "One mission, one mode, with pictures");
  common(run);
  planner(run);
  run->add_option("--site", o.sites,
                  "Victim site: a site of the scenario's world.sites (default: its first, L1 in "
                  "the built-in), random, none, or x,y in local metres")
      ->expected(1)
      ->type_name("SITE");
  run->add_option("--particles-at", o.particle_steps, "Planner steps to draw the belief at")
      ->delimiter(',');
  CLI::App* eval =
      app.add_subcommand("evaluate", "The paper's tables over N runs per mode and site");
  common(eval);
  planner(eval);
  eval->add_option("--site", o.sites,
                   "Victim sites: sites of the scenario's world.sites or random (default: all of "
                   "the scenario's sites, L1,L2 in the built-in)")
      ->delimiter(',')
      ->type_name("SITE[,SITE...]");
  eval->add_option("--runs", o.runs, "Runs per mode and site")->capture_default_str();
  eval->add_option("--threads", o.threads, "Worker threads (0: all cores)")->capture_default_str();
  eval->add_flag("--no-progress", o.no_progress, "No progress bar");
  CLI::App* plan =
      app.add_subcommand("plan", "Write the lawnmower survey as a QGroundControl .plan");
  common(plan);
  CLI::App* onboard = app.add_subcommand(
      "onboard", "The onboard loop against the simulated UAV, in simulated time (a dry run)");
  onboard
      ->add_option("--config", o.config,
                   "Onboard configuration YAML (default: the built-in scenario and settings)")
      ->type_name("FILE");
  onboard->add_option("--mode", o.modes, "Flight mode (default: the configuration's)")
      ->expected(1)
      ->type_name("MODE");
  onboard->add_option("--site", o.sites,
                      "Victim site: a site of the scenario's world.sites (default: its first), "
                      "random, none or x,y in local metres")
      ->expected(1)
      ->type_name("SITE");
  onboard->add_option("--seed", o.onboard_seed, "Seed (default: the configuration's)");
  onboard->add_option("--out", o.out, "Output folder")->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (run->parsed()) {
      if (o.modes.empty()) o.modes = {"hybrid"};
      return run_command(o);
    }
    if (eval->parsed()) return evaluate_command(o);
    if (onboard->parsed()) return onboard_command(o);
    return plan_command(o);
  } catch (const UsageError& e) {
    std::cerr << "sar-mission: error: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "sar-mission: error: " << e.what() << '\n';
    return 1;
  }
}
