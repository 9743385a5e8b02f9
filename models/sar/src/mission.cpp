#include "abt/sar/mission.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <utility>

#include "abt/errors.hpp"
#include "abt/random.hpp"
#include "abt/sar/detail/format.hpp"
#include "abt/sar/footprint_map.hpp"
#include "abt/sar/lawnmower.hpp"
#include "abt/sar/sim_vehicle.hpp"
#include "abt/solver.hpp"
#include "frame_intake.hpp"
#include "planner_setup.hpp"

namespace abt::sar {

namespace {

constexpr std::array<std::string_view, 3> kModeNames = {"mission", "offboard", "hybrid"};

/// How often the path is sampled into the record (s).
constexpr double kPathPeriod = 0.5;

void require(bool ok, std::string_view where, const char* field, const std::string& what) {
  if (!ok) detail::raise<InvalidArgument>(std::string(where) + "." + field + ": " + what);
}

double milliseconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

/// Everything one mission run changes as simulated time passes: the world,
/// the UAV, the detector's frames, the seen map and the record.
class Flight {
 public:
  Flight(const Scenario& scenario, const MissionSettings& settings,
         std::optional<Eigen::Vector2d> victim, std::string site, std::uint64_t seed)
      : scenario_(scenario),
        settings_(settings),
        vehicle_(scenario, settings.detector, settings.autopilot, victim, seed,
                 settings.control_period),
        server_(scenario.camera, scenario.settings.yaw, scenario.settings.zeta_min),
        seen_(std::make_shared<FootprintMap>(scenario.area, scenario.footprint_cell)) {
    record_.mode = settings.mode;
    record_.site = std::move(site);
    record_.seed = seed;
    record_.victim = victim;
    record_.mean_wind = vehicle_.world().mean_wind_speed();
    sample_path(false);
  }

  RunRecord run() {
    switch (settings_.mode) {
      case FlightMode::mission:
        fly_survey(false);
        break;
      case FlightMode::offboard:
        fly_offboard();
        break;
      case FlightMode::hybrid:
        fly_survey(true);
        break;
    }
    finish();
    return std::move(record_);
  }

 private:
  [[nodiscard]] double time() const { return vehicle_.time(); }
  [[nodiscard]] Eigen::Vector3d reported() const { return vehicle_.reported(); }
  [[nodiscard]] bool crashed() const { return record_.crashed; }

  /// Advances the simulation by `duration` seconds: wind, UAV, frames.
  void fly_for(double duration, bool planning) {
    const double end = time() + duration;
    while (time() < end - 1e-9 && !crashed()) {
      const double dt = std::min(settings_.control_period, end - time());
      tick(dt, planning);
    }
  }

  void tick(double dt, bool planning) {
    if (planning) vehicle_.send(commanded_);
    vehicle_.advance(dt);
    if (vehicle_.crashed()) {
      record_.crashed = true;
      record_.end_reason = "crashed";
    }
    for (const Frame& frame : vehicle_.take_frames()) process_frame(frame);
    if (time() >= next_path_ - 1e-9) sample_path(planning);
  }

  void process_frame(const Frame& frame) {
    const std::size_t first =
        detail::take_in_frame(frame, reported(), scenario_.camera, scenario_.settings.yaw, server_,
                              *seen_, not_yet_planned_);
    if (settings_.keep_trace || settings_.mode == FlightMode::mission) {
      const auto& all = server_.detections();
      record_.detections.insert(record_.detections.end(), all.begin() + static_cast<long>(first),
                                all.end());
    }
    ++record_.frames;
  }

  void sample_path(bool planning) {
    if (settings_.keep_trace) record_.path.push_back({time(), vehicle_.position(), planning});
    next_path_ = time() + kPathPeriod;
  }

  [[nodiscard]] bool timed_out() const { return time() >= scenario_.settings.max_time - 1e-9; }

  // ---- mission and hybrid: the lawnmower ----

  void fly_survey(bool inspect) {
    const std::vector<Eigen::Vector3d> waypoints = settings_.survey_waypoints.empty()
                                                       ? survey_lawnmower(scenario_)
                                                       : settings_.survey_waypoints;
    vehicle_.follow(waypoints);
    // A cap on the survey: far more than any plausible flight.
    const double cap = 10.0 * path_length(waypoints) / scenario_.survey.speed + 600.0;
    while (!vehicle_.autopilot().finished() && !crashed() && time() < cap) {
      server_.clear();
      tick(settings_.control_period, false);
      if (!inspect) continue;
      // Hybrid: the first detection away from the places already inspected
      // hands the UAV to the planner; the survey then resumes at the leg
      // it left.
      for (const DetectionRecord& d : server_.detections()) {
        if (near_inspected(d.ground)) continue;
        const std::size_t resume = vehicle_.autopilot().next_waypoint();
        inspect_detection(d.ground);
        if (!crashed()) vehicle_.follow(waypoints, std::min(resume, waypoints.size() - 1));
        break;
      }
    }
    if (!crashed()) {
      record_.end_reason = vehicle_.autopilot().finished() ? "survey complete" : "survey time cap";
    }
    if (settings_.mode == FlightMode::mission) report_clusters();
  }

  [[nodiscard]] bool near_inspected(const Eigen::Vector2d& p) const {
    for (const InspectionRecord& i : record_.inspections) {
      if ((i.at - p).norm() <= settings_.cluster_radius) return true;
    }
    return false;
  }

  /// Mission mode: the clusters of the recorded detections, read when the
  /// survey ends.
  void report_clusters() {
    record_.reports = cluster_detections(record_.detections, settings_.cluster_radius,
                                         settings_.min_cluster_frames, time());
    if (!settings_.keep_trace) record_.detections.clear();
  }

  // ---- the planner ----

  /// Runs the planner from the UAV's position with `prior` until it
  /// confirms (true), discards, times out or crashes.
  bool plan(const VictimPrior& prior, std::size_t max_steps, bool inspection) {
    SearchProblem problem = make_problem(scenario_);
    // The planner's model gets a copy of the seen map, and is told of what
    // the camera sees after this as model changes, so that the tree it has
    // planned is repaired, not left with the rewards of an older map.
    problem.seen = std::make_shared<const FootprintMap>(*seen_);
    not_yet_planned_.clear();
    problem.prior = prior;
    problem.start = clamp_into_area(reported());
    commanded_ = problem.start;
    problem.settings.max_time = std::min(
        scenario_.settings.max_time, static_cast<double>(max_steps) * scenario_.settings.time_step);
    const PlannerBudget& budget = settings_.planner;
    Solver<VictimSearchModel> solver(
        VictimSearchModel(std::move(problem)),
        detail::planner_options(budget, derive_seed(record_.seed, 2 + record_.inspections.size())));

    auto start = std::chrono::steady_clock::now();
    (void)solver.improve(budget.boot_wall.count() > 0 ? Budget::wall(budget.boot_wall)
                                                      : Budget::episodes(budget.boot_episodes));
    record_.boot_planning_ms = std::max(record_.boot_planning_ms, milliseconds_since(start));
    // The boot planning runs while the UAV holds its position.
    fly_for(budget.boot_wall.count() > 0 ? std::chrono::duration<double>(budget.boot_wall).count()
                                         : scenario_.settings.time_step,
            true);
    server_.clear();

    const SearchSettings& set = scenario_.settings;
    for (std::size_t step = 0; step < max_steps && !crashed() && !timed_out(); ++step) {
      const Move action = solver.best_action().value_or(Move::hover);
      // From where the UAV believes it is, kept inside the limits (GNSS error
      // and wind may put the estimate a little outside).
      const Eigen::Vector3d from = clamp_into_area(reported());
      const Eigen::Vector3d target = solver.model().setpoint(from, action);
      if (target.allFinite()) commanded_ = target;
      StepRecord rec;
      rec.step = record_.steps.size();
      rec.time = time();
      rec.action = action;
      fly_for(set.time_step, true);
      if (crashed()) break;
      const Eigen::Vector3d at = reported();
      rec.observation = server_.observe(at, solver.model().obstacle_ahead(at, action));
      rec.frames = server_.frames();
      server_.clear();
      const SearchObservation& o = rec.observation;
      if (o.detected && o.confidence >= set.threshold) {
        record_.reports.push_back({time(), {o.victim_x, o.victim_y}, o.confidence, rec.frames});
        record_.steps.push_back(std::move(rec));
        return true;
      }
      start = std::chrono::steady_clock::now();
      const UpdateResult update = solver.update(action, o);
      rec.update = detail::update_name(update.status);
      if (update.status == UpdateStatus::depleted) {
        // Nothing the model can explain: plan again from the prior, here.
        record_.steps.push_back(std::move(rec));
        return plan(prior, max_steps - step - 1, inspection);
      }
      rec.update_ms = milliseconds_since(start);
      if (!not_yet_planned_.empty()) {
        const auto repair_start = std::chrono::steady_clock::now();
        rec.episodes_repaired = solver.apply_changes(not_yet_planned_).episodes_repaired;
        not_yet_planned_.clear();
        rec.repair_ms = milliseconds_since(repair_start);
      }
      // Against the wall clock the step's deadline covers the update too:
      // planning gets what the update left of it (and nothing if it took all).
      ImproveResult improved;
      if (budget.step_wall.count() == 0) {
        improved = solver.improve(Budget::episodes(budget.step_episodes));
      } else {
        const auto left = budget.step_wall - std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                 std::chrono::steady_clock::now() - start);
        if (left.count() > 0) improved = solver.improve(Budget::wall(left));
      }
      rec.planning_ms = milliseconds_since(start);
      rec.episodes = improved.episodes;
      rec.particles = update.particles;
      record_.max_planning_ms = std::max(record_.max_planning_ms, rec.planning_ms);
      keep_particles(solver, rec);
      record_.steps.push_back(std::move(rec));
      if (inspection && detail::absent_share(solver) >= settings_.discard_belief) return false;
      if (seen_->coverage() >= 1.0) {
        record_.end_reason = "area covered";
        return false;
      }
    }
    return false;
  }

  void keep_particles(const Solver<VictimSearchModel>& solver, const StepRecord& rec) {
    const auto& wanted = settings_.particle_steps;
    if (std::find(wanted.begin(), wanted.end(), rec.step) == wanted.end()) return;
    ParticleSnapshot snapshot;
    snapshot.step = rec.step;
    snapshot.time = time();
    snapshot.uav = vehicle_.position();
    for (const SearchState& s : solver.root_particles()) {
      if (s.victim_present) {
        snapshot.victims.emplace_back(s.victim_x, s.victim_y);
      } else {
        ++snapshot.absent;
      }
    }
    record_.particles.push_back(std::move(snapshot));
  }

  /// The planner's model needs a start inside the area and the altitude
  /// limits; the reported position may stray out by GNSS error or wind.
  [[nodiscard]] Eigen::Vector3d clamp_into_area(Eigen::Vector3d p) const {
    const SearchSettings& set = scenario_.settings;
    p.z() = std::clamp(p.z(), set.z_min, set.z_max);
    if (angle_sum_contains(scenario_.area, p.head<2>())) return p;
    // Pull it towards the area's centroid until it is inside.
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (const Eigen::Vector2d& c : scenario_.area) centre += c;
    centre /= static_cast<double>(scenario_.area.size());
    Eigen::Vector2d q = p.head<2>();
    for (int i = 0; i < 64 && !angle_sum_contains(scenario_.area, q); ++i) {
      q += 0.1 * (centre - q) + 0.05 * (centre - q).normalized();
    }
    p.head<2>() = q;
    return p;
  }

  void fly_offboard() {
    VictimPrior prior = scenario_.prior;
    prior.kind = VictimPrior::Kind::area;
    const auto max_steps = static_cast<std::size_t>(
        std::ceil(scenario_.settings.max_time / scenario_.settings.time_step));
    const bool confirmed = plan(prior, max_steps, false);
    if (crashed()) return;
    if (confirmed) {
      record_.end_reason = "confirmed";
    } else if (record_.end_reason.empty()) {
      record_.end_reason = timed_out() ? "t_max" : "planner steps spent";
    }
  }

  void inspect_detection(const Eigen::Vector2d& at) {
    InspectionRecord inspection;
    inspection.start = time();
    inspection.at = at;
    const std::size_t steps_before = record_.steps.size();
    VictimPrior prior;
    prior.kind = VictimPrior::Kind::footprint;
    prior.footprint_at = {at.x(), at.y(), reported().z()};
    prior.absent_probability = settings_.inspection_absent_probability;
    // An inspection is one planner run with its own horizon.
    inspection.confirmed = plan(prior, settings_.max_inspection_steps, true);
    inspection.end = time();
    inspection.steps = record_.steps.size() - steps_before;
    record_.inspections.push_back(inspection);
    // The survey goes on (and sets the reason it ends) unless the UAV crashed.
    if (!crashed()) record_.end_reason.clear();
  }

  void finish() {
    record_.flight_time = time();
    record_.distance = vehicle_.autopilot().distance_flown();
    const double radius = scenario_.world.match_radius;
    for (const VictimReport& r : record_.reports) {
      const bool at_victim = record_.victim && (r.position - *record_.victim).norm() <= radius;
      if (at_victim) {
        if (!record_.true_positive) {
          record_.time_to_locate = r.time;
        }
        record_.true_positive = true;
      } else {
        record_.false_positive = true;
      }
    }
    record_.false_negative = record_.victim.has_value() && !record_.true_positive;
  }

  const Scenario& scenario_;
  const MissionSettings& settings_;
  SimulatedVehicle vehicle_;
  ObservationServer server_;
  std::shared_ptr<FootprintMap> seen_;
  /// The ground seen since the planner's model last heard of it.
  std::vector<SearchChange> not_yet_planned_;
  RunRecord record_;
  Eigen::Vector3d commanded_ = Eigen::Vector3d::Zero();  ///< the planner's setpoint
  double next_path_ = 0.0;
};

}  // namespace

std::vector<VictimReport> cluster_detections(std::span<const DetectionRecord> detections,
                                             double radius, std::size_t min_frames, double time) {
  struct Cluster {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    double score = 0.0;
    std::size_t frames = 0;
    [[nodiscard]] Eigen::Vector2d mean() const { return sum / static_cast<double>(frames); }
  };
  std::vector<Cluster> clusters;
  for (const DetectionRecord& d : detections) {
    Cluster* home = nullptr;
    for (Cluster& c : clusters) {
      if ((c.mean() - d.ground).norm() <= radius) {
        home = &c;
        break;
      }
    }
    if (home == nullptr) home = &clusters.emplace_back();
    home->sum += d.ground;
    home->score += d.score;
    ++home->frames;
  }
  std::vector<VictimReport> reports;
  for (const Cluster& c : clusters) {
    if (c.frames < min_frames) continue;
    reports.push_back({time, c.mean(), c.score / static_cast<double>(c.frames), c.frames});
  }
  return reports;
}

std::vector<Eigen::Vector3d> survey_lawnmower(const Scenario& scenario) {
  LawnmowerSettings settings;
  settings.altitude = scenario.survey.altitude;
  settings.overlap = scenario.survey.overlap;
  settings.yaw = scenario.settings.yaw;
  return lawnmower(scenario.area, scenario.camera, settings, scenario.start.head<2>());
}

std::string_view to_string(FlightMode mode) { return kModeNames[static_cast<std::size_t>(mode)]; }

FlightMode parse_flight_mode(std::string_view text) {
  for (std::size_t i = 0; i < kModeNames.size(); ++i) {
    if (text == kModeNames[i]) return static_cast<FlightMode>(i);
  }
  detail::raise<InvalidArgument>("unknown flight mode \"" + std::string(text) +
                                 "\"; expected mission, offboard or hybrid");
}

void MissionSettings::validate(std::string_view where) const {
  detector.validate(std::string(where) + ".detector");
  autopilot.validate(std::string(where) + ".autopilot");
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  require(positive(control_period), where, "control_period",
          "must be positive, got " + detail::format_number(control_period));
  require(inspection_absent_probability >= 0.0 && inspection_absent_probability < 1.0, where,
          "inspection_absent_probability",
          "must be in [0, 1), got " + detail::format_number(inspection_absent_probability));
  require(discard_belief > 0.0 && discard_belief <= 1.0, where, "discard_belief",
          "must be in (0, 1], got " + detail::format_number(discard_belief));
  require(max_inspection_steps > 0, where, "max_inspection_steps", "must be at least 1");
  require(positive(cluster_radius), where, "cluster_radius",
          "must be positive, got " + detail::format_number(cluster_radius));
  require(min_cluster_frames > 0, where, "min_cluster_frames", "must be at least 1");
  require(planner.particles > 0, where, "planner.particles", "must be at least 1");
  require(planner.max_depth > 0, where, "planner.max_depth", "must be at least 1");
  require(std::isfinite(planner.exploration) && planner.exploration >= 0.0, where,
          "planner.exploration", "must be >= 0, got " + detail::format_number(planner.exploration));
  require(planner.step_episodes > 0 || planner.step_wall.count() > 0, where,
          "planner.step_episodes", "a step needs an episode or a wall-clock budget");
  require(planner.boot_episodes > 0 || planner.boot_wall.count() > 0, where,
          "planner.boot_episodes", "the boot needs an episode or a wall-clock budget");
}

ObservationServer::ObservationServer(Camera camera, double yaw, double zeta_min)
    : camera_(std::move(camera)), yaw_(yaw), zeta_min_(zeta_min) {}

void ObservationServer::add(const Frame& frame, const Eigen::Vector3d& reported) {
  ++frames_;
  if (frame.detections.empty()) return;
  CameraPose pose;
  pose.position = reported;
  pose.yaw = yaw_;
  const Detection* best = nullptr;
  Eigen::Vector2d best_ground = Eigen::Vector2d::Zero();
  for (const Detection& d : frame.detections) {
    const std::optional<Eigen::Vector2d> ground = ground_from_image(camera_, pose, d.pixel);
    if (!ground) continue;
    detections_.push_back({frame.time, *ground, d.score, d.source});
    if (best == nullptr || d.score > best->score) {
      best = &d;
      best_ground = *ground;
    }
  }
  if (best == nullptr) return;
  ++positive_;
  best_sum_ += best_ground;
}

SearchObservation ObservationServer::observe(const Eigen::Vector3d& reported,
                                             bool obstacle_ahead) const {
  SearchObservation o;
  o.x = reported.x();
  o.y = reported.y();
  o.z = reported.z();
  o.obstacle_ahead = obstacle_ahead;
  if (frames_ == 0 || positive_ == 0) return o;
  const double share = static_cast<double>(positive_) / static_cast<double>(frames_);
  if (share < zeta_min_) return o;
  o.detected = true;
  o.confidence = share;
  const Eigen::Vector2d mean = best_sum_ / static_cast<double>(positive_);
  o.victim_x = mean.x();
  o.victim_y = mean.y();
  return o;
}

void ObservationServer::clear() {
  frames_ = 0;
  positive_ = 0;
  best_sum_.setZero();
  detections_.clear();
}

RunRecord run_mission(const Scenario& scenario, const MissionSettings& settings,
                      std::optional<Eigen::Vector2d> victim, std::string site, std::uint64_t seed) {
  settings.validate();
  if (victim && !victim->allFinite()) {
    detail::raise<InvalidArgument>("run_mission: the victim position is not finite");
  }
  return Flight(scenario, settings, victim, std::move(site), seed).run();
}

}  // namespace abt::sar
