#include "abt/sar/flight/controller.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <future>
#include <limits>
#include <optional>
#include <string>
#include <utility>

#include "abt/errors.hpp"
#include "abt/sar/detail/format.hpp"
#include "abt/sar/flight/lawnmower.hpp"
#include "frame_intake.hpp"

namespace abt::sar {

namespace {

using WallClock = std::chrono::steady_clock;

/// How often the path is sampled into the record (s of the runtime clock).
constexpr double kPathPeriod = 0.5;

/// How much sooner than a deadline the controller stops waiting for the
/// planner, so that the hover it then sends is out by the deadline: the
/// thread's wake-up takes a millisecond or two on a loaded machine (measured
/// with sar-mission onboard; docs/INTEGRATION.md).
std::chrono::milliseconds wake_slack(std::chrono::milliseconds deadline) {
  return std::min(std::chrono::milliseconds(5), deadline / 20);
}

double ms_between(WallClock::time_point from, WallClock::time_point to) {
  return std::chrono::duration<double, std::milli>(to - from).count();
}

std::string seconds_text(double s) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f s", s);
  return buffer;
}

/// A point on the polyline `path` at distance `s` along it.
Eigen::Vector3d along(const std::vector<Eigen::Vector3d>& path, double s) {
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double leg = (path[i] - path[i - 1]).norm();
    if (s <= leg) return leg == 0.0 ? path[i] : path[i - 1] + (s / leg) * (path[i] - path[i - 1]);
    s -= leg;
  }
  return path.back();
}

/// What is left of the polyline `path` after its first `s` metres: the point
/// at `s`, then the points beyond it.
std::vector<Eigen::Vector2d> rest_of(const std::vector<Eigen::Vector2d>& path, double s) {
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double leg = (path[i] - path[i - 1]).norm();
    if (s < leg) {
      std::vector<Eigen::Vector2d> rest;
      rest.push_back(path[i - 1] + (leg > 0.0 ? s / leg : 0.0) * (path[i] - path[i - 1]));
      rest.insert(rest.end(), path.begin() + static_cast<long>(i), path.end());
      return rest;
    }
    s -= leg;
  }
  return {};
}

}  // namespace

// ---- ControllerSettings ---------------------------------------------------------

void ControllerSettings::validate(std::string_view where) const {
  flight.validate(std::string(where) + ".flight");
  const auto fail = [&](const char* field, const std::string& what) {
    detail::raise<InvalidArgument>(std::string(where) + "." + field + ": " + what);
  };
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (step_deadline.count() <= 0) {
    fail("step_deadline_ms", "must be positive, got " + std::to_string(step_deadline.count()));
  }
  if (boot_deadline.count() <= 0) {
    fail("boot_deadline_ms", "must be positive, got " + std::to_string(boot_deadline.count()));
  }
  if (!positive(tick)) fail("tick", "must be positive, got " + detail::format_number(tick));
  if (!positive(max_pose_age)) {
    fail("max_pose_age", "must be positive, got " + detail::format_number(max_pose_age));
  }
  if (!(min_frame_share >= 0.0 && min_frame_share <= 1.0)) {
    fail("min_frame_share", "must be in [0, 1], got " + detail::format_number(min_frame_share));
  }
  if (!positive(max_hold)) {
    fail("max_hold", "must be positive, got " + detail::format_number(max_hold));
  }
  if (!positive(first_pose_timeout)) {
    fail("first_pose_timeout",
         "must be positive, got " + detail::format_number(first_pose_timeout));
  }
  if (!std::isfinite(guard_margin) || guard_margin < 0.0) {
    fail("guard_margin", "must be >= 0, got " + detail::format_number(guard_margin));
  }
}

// ---- the controller's loop -------------------------------------------------------

class FlightController::Loop {
 public:
  Loop(const Scenario& scenario, const ControllerSettings& settings, SearchPlanner& planner,
       const VehicleLink& vehicle, std::stop_token stop, ControllerObserver* observer)
      : scenario_(scenario),
        settings_(settings),
        planner_(planner),
        pose_(vehicle.pose),
        detector_(vehicle.detector),
        sink_(vehicle.setpoints),
        clock_(vehicle.clock),
        mission_(vehicle.mission),
        stop_(std::move(stop)),
        observer_(observer),
        guard_(scenario.area, scenario.settings.z_min, scenario.settings.z_max,
               settings.guard_margin),
        server_(scenario.camera, scenario.settings.yaw, scenario.settings.zeta_min,
                scenario.settings.confidence_in_view),
        seen_(std::make_shared<FootprintMap>(scenario.area, scenario.footprint_cell)) {
    record_.run.mode = settings.flight.mode;
  }

  ControllerRecord run() {
    start_ = clock_.now();
    if (wait_for_first_pose()) {
      switch (settings_.flight.mode) {
        case FlightMode::mission:
          survey(false);
          break;
        case FlightMode::offboard:
          offboard();
          break;
        case FlightMode::hybrid:
          survey(true);
          break;
      }
    }
    if (record_.run.end_reason.empty()) {
      record_.run.end_reason = stop_.stop_requested() ? "stopped" : "ended";
    }
    record_.run.flight_time = clock_.now() - start_;
    return std::move(record_);
  }

 private:
  /// Why the run must end now, or nothing.
  [[nodiscard]] bool ending() {
    if (!record_.run.end_reason.empty()) return true;
    if (stop_.stop_requested()) {
      record_.run.end_reason = "stopped";
      return true;
    }
    return false;
  }

  [[nodiscard]] double elapsed() { return clock_.now() - start_; }

  // ---- the sources ----

  /// A fault of the input: what kind (a fault is recorded when it starts or
  /// its kind changes, not again at every poll while it lasts) and what
  /// exactly, for the record.
  struct Fault {
    std::string_view kind;
    std::string reason;
  };

  /// Reads the pose source: the position, or the fault.
  std::optional<Fault> read_pose() {
    const std::optional<PoseReading> pose = pose_.latest_pose();
    if (!pose) return Fault{"no pose", "no pose from the autopilot"};
    if (!pose->position.allFinite() || !std::isfinite(pose->stamp)) {
      return Fault{"pose malformed", "pose malformed: " + detail::format_point(pose->position) +
                                         " at " + detail::format_number(pose->stamp)};
    }
    const double age = clock_.now() - pose->stamp;
    if (age > settings_.max_pose_age) {
      return Fault{"pose stale", "pose stale (" + seconds_text(age) + " old)"};
    }
    pose_now_ = pose->position;
    return std::nullopt;
  }

  /// Why `frame` cannot be used, or nothing.
  [[nodiscard]] std::optional<Fault> malformed(const Frame& frame) const {
    constexpr std::string_view kKind = "detections malformed";
    if (!std::isfinite(frame.time)) return Fault{kKind, "a frame's time stamp is not finite"};
    const Camera& camera = scenario_.camera;
    for (const Detection& d : frame.detections) {
      if (!d.pixel.allFinite() || d.pixel.x() < 0.0 || d.pixel.y() < 0.0 ||
          d.pixel.x() > camera.width_px || d.pixel.y() > camera.height_px) {
        return Fault{kKind, "detection at pixel " + detail::format_point(d.pixel) +
                                " outside the " + std::to_string(camera.width_px) + " x " +
                                std::to_string(camera.height_px) + " image"};
      }
      if (!(d.score >= 0.0 && d.score <= 1.0)) {
        return Fault{kKind,
                     "detection score " + detail::format_number(d.score) + " outside [0, 1]"};
      }
    }
    return std::nullopt;
  }

  /// One poll of the sources: the pose, then the frames seen from it. A
  /// fault holds the UAV (in survey()) or spoils the step (in a planner
  /// step); it is recorded when it starts or its reason changes.
  void poll() {
    std::optional<Fault> fault = read_pose();
    const std::vector<Frame> frames = detector_.take_frames();
    for (const Frame& frame : frames) {
      if (fault) break;
      fault = malformed(frame);
    }
    if (!fault) {
      for (const Frame& frame : frames) {
        const std::size_t first =
            detail::take_in_frame(frame, *pose_now_, scenario_.camera, scenario_.settings.yaw,
                                  server_, *seen_, unplanned_);
        const auto& all = server_.detections();
        if (settings_.flight.keep_trace || settings_.flight.mode == FlightMode::mission) {
          record_.run.detections.insert(record_.run.detections.end(),
                                        all.begin() + static_cast<long>(first), all.end());
        }
        ++record_.run.frames;
        ++step_frames_;
      }
    }
    set_fault(std::move(fault));
    const double now = elapsed();
    if (pose_now_ && now >= next_path_ - 1e-9) {
      const PathSample sample{now, *pose_now_, planning_};
      if (observer_ != nullptr) observer_->on_path(sample);
      if (settings_.flight.keep_trace) record_.run.path.push_back(sample);
      next_path_ = now + kPathPeriod;
    }
  }

  void set_fault(std::optional<Fault> fault) {
    if (!fault) {
      fault_.reset();
      fault_since_.reset();
      return;
    }
    const double now = elapsed();
    if (!fault_since_) fault_since_ = now;
    if (!fault_ || fault_->kind != fault->kind) {
      add_fault(fault->reason);
      // Hold where the UAV was last known to be.
      hold();
    }
    fault_ = std::move(fault);
    if (now - *fault_since_ >= settings_.max_hold && record_.run.end_reason.empty()) {
      record_.run.end_reason =
          "faults for " + seconds_text(now - *fault_since_) + ": " + fault_->reason;
    }
  }

  void add_fault(std::string reason) {
    FaultRecord f{elapsed(), std::move(reason)};
    if (observer_ != nullptr) observer_->on_fault(f);
    record_.faults.push_back(std::move(f));
  }

  /// Polls every tick until `time` (of the clock), or until the run ends.
  void fly_until(double time) {
    while (!ending()) {
      const double now = clock_.now();
      if (now >= time - 1e-9) return;
      clock_.sleep_until(std::min(time, now + settings_.tick), stop_);
      poll();
    }
  }

  // ---- the sink ----

  /// Sends a setpoint (which takes the vehicle out of its waypoint mission).
  void send(const Eigen::Vector3d& wanted) {
    const SetpointGuard::Result r = guard_.apply(wanted);
    sink_.send(r.setpoint);
    in_mission_ = false;
    record_.setpoints.push_back({elapsed(), wanted, r.setpoint, r.action});
  }

  /// Hover: the last known position, or the last setpoint before any pose.
  void hold() { send(pose_now_.value_or(Eigen::Vector3d::Constant(std::nan("")))); }

  [[nodiscard]] bool wait_for_first_pose() {
    const double until = clock_.now() + settings_.first_pose_timeout;
    while (!stop_.stop_requested()) {
      const std::optional<PoseReading> pose = pose_.latest_pose();
      if (pose && pose->position.allFinite() && std::isfinite(pose->stamp) &&
          clock_.now() - pose->stamp <= settings_.max_pose_age) {
        pose_now_ = pose->position;
        // The stream starts here, before the autopilot is switched to
        // offboard: a hold at the first position.
        hold();
        (void)detector_.take_frames();
        return true;
      }
      if (clock_.now() >= until) {
        record_.run.end_reason =
            "no pose from the autopilot within " + seconds_text(settings_.first_pose_timeout);
        add_fault(record_.run.end_reason);
        return false;
      }
      clock_.sleep_until(clock_.now() + settings_.tick, stop_);
    }
    record_.run.end_reason = "stopped";
    return false;
  }

  // ---- the planner, on a worker thread ----

  /// Runs `work` on a worker thread and waits for it until `deadline` (wall
  /// clock); true when it finished in time. A late one is told to stop; the
  /// loop does not use the planner again until it has finished.
  template <class Work>
  bool run_planner(Work work, WallClock::time_point deadline) {
    if (!settings_.hard_deadlines) {
      // On this thread, waited for: the same answer however long it takes.
      try {
        work(stop_);
      } catch (const std::exception& e) {
        fail_planner(e);
      }
      return true;
    }
    if (busy_.valid()) return false;
    std::stop_source stopper;
    busy_ = std::async(std::launch::async,
                       [work = std::move(work), token = stopper.get_token()] { work(token); });
    std::stop_callback forward(stop_, [&stopper] { stopper.request_stop(); });
    if (busy_.wait_until(deadline) == std::future_status::ready) {
      finish_planner();
      return true;
    }
    stopper.request_stop();
    return false;
  }

  /// True when the planner is free (a late task that has since finished is
  /// collected); an exception it threw ends the run.
  bool planner_free() {
    if (!busy_.valid()) return true;
    if (busy_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return false;
    finish_planner();
    return true;
  }

  void finish_planner() {
    try {
      busy_.get();
    } catch (const std::exception& e) {
      fail_planner(e);
    }
  }

  void fail_planner(const std::exception& e) {
    failed_ = true;
    add_fault(std::string("planner failed: ") + e.what());
    record_.run.end_reason = "planner failed";
    hold();
  }

  /// Waits until a late planner has finished, polling the sources every
  /// tick of wall time (a simulated clock does not move while the planner
  /// computes, as in the mission simulator).
  void wait_for_planner() {
    while (!planner_free() && !ending()) {
      (void)busy_.wait_for(std::chrono::duration<double>(settings_.tick));
      poll();
    }
    // On stop, the task was told to stop too; it ends within an episode.
    if (busy_.valid()) {
      busy_.wait();
      finish_planner();
    }
  }

  // ---- planner steps ----

  /// The planner from the UAV's position with `prior`, until it confirms
  /// (true), discards (false), runs out of steps or the run ends. With
  /// `over`, the UAV flies above that ground point during the boot, at its
  /// altitude, when the way there is clear, and the planner starts there.
  bool plan(const VictimPrior& prior, std::size_t max_steps, bool inspection,
            const std::optional<Eigen::Vector2d>& over = std::nullopt) {
    planning_ = true;
    const bool confirmed = plan_steps(prior, max_steps, inspection, over);
    planning_ = false;
    return confirmed;
  }

  bool plan_steps(const VictimPrior& prior, std::size_t max_steps, bool inspection,
                  const std::optional<Eigen::Vector2d>& over = std::nullopt) {
    wait_for_planner();
    if (ending()) return false;
    Eigen::Vector3d from = guard_.apply(*pose_now_).setpoint;
    if (over) {
      const Eigen::Vector3d above = guard_.limit({over->x(), over->y(), from.z()});
      const SearchSettings& set = scenario_.settings;
      if (!scenario_.occupancy.path_blocked(from, above, set.uav_radius + set.clearance)) {
        from = guard_.apply(above).setpoint;
      }
    }
    send(from);
    auto seen = std::make_shared<const FootprintMap>(*seen_);
    unplanned_.clear();
    // The survey path left for the sweep action (offboard; none in an
    // inspection): what earlier starts did not fly of it.
    sweep_ = rest_of(sweep_, sweep_done_);
    sweep_done_ = 0.0;
    std::vector<Eigen::Vector2d> sweep = inspection ? std::vector<Eigen::Vector2d>{} : sweep_;
    const double boot_clock = clock_.now();
    const auto boot_start = WallClock::now();
    const bool booted = run_planner(
        [this, prior, from, seen, max_steps, sweep = std::move(sweep)](std::stop_token token) {
          planner_.start(prior, from, seen, max_steps, sweep, std::move(token));
        },
        boot_start + settings_.boot_deadline - wake_slack(settings_.boot_deadline));
    record_.run.boot_planning_ms =
        std::max(record_.run.boot_planning_ms, ms_between(boot_start, WallClock::now()));
    if (!booted) {
      add_fault("boot planning late (deadline " + std::to_string(settings_.boot_deadline.count()) +
                " ms)");
      wait_for_planner();
    }
    if (failed_ || ending()) return false;
    // The boot lasts at least a time step of the vehicle's clock (the paper's
    // 4 s boot), or its wall budget, while the UAV holds: a simulated clock
    // stands still while the planner computes, so the hold is flown here.
    const PlannerBudget& budget = settings_.flight.planner;
    fly_until(boot_clock + std::max(scenario_.settings.time_step,
                                    std::chrono::duration<double>(budget.boot_wall).count()));
    if (ending()) return false;
    server_.clear();
    step_frames_ = 0;

    const SearchSettings& set = scenario_.settings;
    const double expected_frames =
        settings_.flight.detector.frame_rate * set.time_step * settings_.min_frame_share;
    Move action = planner_.best_action();
    for (std::size_t step = 0; step < max_steps && !ending(); ++step) {
      if (elapsed() >= set.max_time - 1e-9) {
        record_.run.end_reason = "t_max";
        break;
      }
      // The setpoint of the action from where the UAV is; the model's
      // geofence gives NaN for a refused move, which is a hover. A sweep
      // flies on along the survey path from where the sweeps left it.
      const VictimSearchModel& model = planner_.model();
      const Eigen::Vector3d at = guard_.apply(*pose_now_).setpoint;
      Eigen::Vector3d target;
      if (action == Move::sweep && model.sweep_length() > 0.0) {
        const VictimSearchModel::SweepMove move = model.sweep_move(at, sweep_done_);
        target = move.setpoint;
        sweep_done_ = move.sweep_at;
      } else {
        target = model.setpoint(at, action);
      }
      send(target.allFinite() ? target : at);
      StepRecord rec;
      rec.step = record_.run.steps.size();
      rec.time = elapsed();
      rec.action = action;
      server_.clear();
      step_frames_ = 0;
      const std::size_t faults_before = record_.faults.size();
      fly_until(clock_.now() + set.time_step);
      if (ending()) break;
      // A step with a fault, or too few frames, teaches the belief nothing:
      // the UAV hovers and the next step's observation is the next update's.
      const bool faulted = fault_ || record_.faults.size() > faults_before;
      if (faulted || static_cast<double>(step_frames_) < expected_frames) {
        if (!faulted) {
          add_fault("detector silent (" + std::to_string(step_frames_) + " frames in " +
                    seconds_text(set.time_step) + ")");
        }
        hold();
        rec.frames = step_frames_;
        rec.update = "skipped: " + record_.faults.back().reason;
        add_step(std::move(rec));
        action = Move::hover;
        continue;
      }
      const auto observed = WallClock::now();
      const Eigen::Vector3d reported = *pose_now_;
      rec.observation = server_.observe(
          reported, planner_.model().obstacle_ahead(reported, action, sweep_done_));
      rec.frames = server_.frames();
      SearchObservation o = rec.observation;
      if (!inspection && set.offboard_inspections && o.detected) {
        if (!near_inspected({o.victim_x, o.victim_y})) {
          // Inspected as hybrid mode inspects a detection (offboard()).
          rec.update = "inspection";
          add_step(std::move(rec));
          detected_at_ = Eigen::Vector2d(o.victim_x, o.victim_y);
          return false;
        }
        // Where an inspection discarded a detection, another is no news.
        o = SearchObservation{o.x, o.y, o.z};
        o.obstacle_ahead = rec.observation.obstacle_ahead;
      }
      if (o.detected && o.confidence >= set.threshold) {
        VictimReport report{elapsed(), {o.victim_x, o.victim_y}, o.confidence, rec.frames};
        if (observer_ != nullptr) observer_->on_report(report);
        record_.run.reports.push_back(report);
        add_step(std::move(rec));
        hold();
        return true;
      }
      std::vector<SearchChange> changes = std::exchange(unplanned_, {});
      SearchPlanner::StepResult result;
      const auto deadline =
          observed + settings_.step_deadline - wake_slack(settings_.step_deadline);
      // The planner plans until 90 % of the deadline, so that its answer is
      // normally in before the loop stops waiting.
      const auto plan_until = settings_.hard_deadlines
                                  ? observed + settings_.step_deadline * 9 / 10
                                  : WallClock::time_point::max();
      const bool in_time = run_planner(
          [this, &result, action, o, changes = std::move(changes),
           plan_until](std::stop_token token) {
            result = planner_.step(action, o, changes, plan_until, std::move(token));
          },
          deadline);
      if (failed_) break;
      rec.planning_ms = ms_between(observed, WallClock::now());
      if (!in_time) {
        // The answer is a hover, sent now; the belief catches up when the
        // planner is done (the loop waits for it at the next step).
        ++record_.late_steps;
        add_fault("planner late (deadline " + std::to_string(settings_.step_deadline.count()) +
                  " ms)");
        hold();
        respond(observed);
        rec.update = "late";
        add_step(std::move(rec));
        wait_for_planner();
        if (failed_) break;
        action = Move::hover;
        continue;
      }
      rec.update = result.update;
      rec.update_ms = result.update_ms;
      rec.repair_ms = result.repair_ms;
      rec.episodes_repaired = result.episodes_repaired;
      rec.episodes = result.episodes;
      rec.particles = result.particles;
      record_.run.max_planning_ms = std::max(record_.run.max_planning_ms, rec.planning_ms);
      keep_particles(rec.step);
      add_step(std::move(rec));
      if (result.depleted) {
        // Nothing the model can explain: plan again from the prior, here.
        return plan_steps(prior, max_steps - step - 1, inspection);
      }
      if (inspection && planner_.absent_share() >= settings_.flight.discard_belief) return false;
      if (seen_->coverage() >= 1.0 && scenario_.settings.coverage_ends_search()) {
        record_.run.end_reason = "area covered";
        return false;
      }
      action = planner_.best_action();
      respond(observed);
    }
    return false;
  }

  /// The belief's victims at a step the settings ask for (for pictures).
  void keep_particles(std::size_t step) {
    const auto& wanted = settings_.flight.particle_steps;
    if (std::find(wanted.begin(), wanted.end(), step) == wanted.end()) return;
    ParticleSnapshot snapshot;
    snapshot.step = step;
    snapshot.time = elapsed();
    snapshot.uav = *pose_now_;
    for (const SearchState& s : planner_.belief()) {
      if (s.victim_present) {
        snapshot.victims.emplace_back(s.victim_x, s.victim_y);
      } else {
        ++snapshot.absent;
      }
    }
    record_.run.particles.push_back(std::move(snapshot));
  }

  /// Records the wall time from an observation to the setpoint answering it
  /// (sent at the next step's start, right after this).
  void respond(WallClock::time_point observed) {
    record_.max_response_ms =
        std::max(record_.max_response_ms, ms_between(observed, WallClock::now()));
  }

  void add_step(StepRecord rec) {
    if (observer_ != nullptr) observer_->on_step(rec);
    record_.run.steps.push_back(std::move(rec));
  }

  void offboard() {
    VictimPrior prior = scenario_.prior;
    prior.kind = VictimPrior::Kind::area;
    if (scenario_.settings.sweep_step > 0.0) {
      // The survey as the sweep action's path, inside the guard's margin.
      for (const Eigen::Vector3d& waypoint : survey_path()) {
        sweep_.push_back(guard_.apply(waypoint).setpoint.head<2>());
      }
    }
    const double step = scenario_.settings.time_step;
    while (!ending()) {
      const auto left = static_cast<std::size_t>(
          std::ceil((scenario_.settings.max_time - elapsed()) / step - 1e-9));
      if (left == 0) break;
      if (plan(prior, left, false)) {
        record_.run.end_reason = "confirmed";
        return;
      }
      // A detection handed over (SearchSettings::offboard_inspections): the
      // inspection, then the search again from here unless it confirmed.
      if (!detected_at_ || !record_.run.end_reason.empty()) break;
      inspect_detection(*std::exchange(detected_at_, std::nullopt));
      if (record_.run.inspections.back().confirmed) {
        record_.run.end_reason = "confirmed";
        return;
      }
    }
    if (record_.run.end_reason.empty() && !stop_.stop_requested()) {
      record_.run.end_reason =
          elapsed() >= scenario_.settings.max_time - 1e-6 ? "t_max" : "planner steps spent";
    }
  }

  // ---- mission and hybrid: the survey ----

  [[nodiscard]] bool near_inspected(const Eigen::Vector2d& p) const {
    for (const InspectionRecord& i : record_.run.inspections) {
      if ((i.at - p).norm() <= settings_.flight.cluster_radius) return true;
    }
    return false;
  }

  /// The survey, its waypoints kept inside the limits. A vehicle with a waypoint
  /// mission flies it itself (resumed where it was left after an inspection
  /// or a fault); to any other the controller sends a setpoint that moves
  /// along the waypoints at the survey speed (a carrot at most `lead` ahead
  /// of the UAV), as a position setpoint stream must for an autopilot that
  /// flies each setpoint at its top speed.
  /// The survey's waypoints: the flight's own, or the scenario's lawnmower.
  [[nodiscard]] std::vector<Eigen::Vector3d> survey_path() const {
    return settings_.flight.survey_waypoints.empty() ? survey_lawnmower(scenario_)
                                                     : settings_.flight.survey_waypoints;
  }

  void survey(bool inspect) {
    std::vector<Eigen::Vector3d> path = survey_path();
    // The waypoints stay inside the polygon itself and the altitude limits
    // (a lawnmower's legs end on its edges; the margin is for setpoints).
    const SetpointGuard area(scenario_.area, scenario_.settings.z_min, scenario_.settings.z_max,
                             0.0);
    for (Eigen::Vector3d& waypoint : path) waypoint = area.limit(waypoint);
    std::vector<Eigen::Vector3d> full;
    full.reserve(path.size() + 1);
    full.push_back(*pose_now_);
    full.insert(full.end(), path.begin(), path.end());
    const double length = path_length(full);
    const double speed = scenario_.survey.speed;
    const double lead = std::max(2.0 * speed, settings_.flight.acceptance_radius);
    const double cap = 10.0 * length / speed + 600.0;
    double s = 0.0;
    std::size_t resume = 0;
    double last = clock_.now();
    while (!ending()) {
      if (elapsed() >= cap) {
        record_.run.end_reason = "survey time cap";
        break;
      }
      if (mission_ != nullptr && !in_mission_ && !fault_) {
        mission_->start_mission(path, std::min(resume, path.size() - 1));
        in_mission_ = true;
      }
      clock_.sleep_until(clock_.now() + settings_.tick, stop_);
      server_.clear();
      poll();
      const double now = clock_.now();
      const double dt = now - last;
      last = now;
      if (fault_ || ending()) continue;
      if (mission_ != nullptr) {
        resume = mission_->mission_progress();
        if (resume >= path.size()) {
          record_.run.end_reason = "survey complete";
          break;
        }
      } else {
        const Eigen::Vector3d carrot = along(full, s);
        if ((carrot - *pose_now_).norm() <= lead) s = std::min(length, s + speed * dt);
        if (s >= length &&
            (full.back() - *pose_now_).norm() <= settings_.flight.acceptance_radius) {
          record_.run.end_reason = "survey complete";
          break;
        }
        send(along(full, s));
      }
      if (!inspect) continue;
      for (const DetectionRecord& d : server_.detections()) {
        if (near_inspected(d.ground)) continue;
        inspect_detection(d.ground);
        last = clock_.now();
        break;
      }
    }
    if (settings_.flight.mode == FlightMode::mission) {
      record_.run.reports =
          cluster_detections(record_.run.detections, settings_.flight.cluster_radius,
                             settings_.flight.min_cluster_frames, elapsed());
      for (const VictimReport& r : record_.run.reports) {
        if (observer_ != nullptr) observer_->on_report(r);
      }
      if (!settings_.flight.keep_trace) record_.run.detections.clear();
    }
  }

  void inspect_detection(const Eigen::Vector2d& at) {
    InspectionRecord inspection;
    inspection.start = elapsed();
    inspection.at = at;
    const std::size_t steps_before = record_.run.steps.size();
    VictimPrior prior;
    const double spread = scenario_.settings.inspection_spread;
    prior.kind = spread > 0.0 ? VictimPrior::Kind::detection : VictimPrior::Kind::footprint;
    prior.footprint_at = {at.x(), at.y(), pose_now_->z()};
    prior.detection = at;
    if (spread > 0.0) prior.detection_sd = spread;
    prior.absent_probability = settings_.flight.inspection_absent_probability;
    inspection.confirmed =
        plan(prior, settings_.flight.max_inspection_steps, true,
             scenario_.settings.inspect_from_above ? std::optional(at) : std::nullopt);
    inspection.end = elapsed();
    inspection.steps = record_.run.steps.size() - steps_before;
    record_.run.inspections.push_back(inspection);
    if (inspection.confirmed && settings_.flight.end_at_confirmation) {
      record_.run.end_reason = "confirmed";
    }
    // The survey goes on from where it was left.
    server_.clear();
  }

  const Scenario& scenario_;
  const ControllerSettings& settings_;
  SearchPlanner& planner_;
  PoseSource& pose_;
  DetectorSource& detector_;
  SetpointSink& sink_;
  RuntimeClock& clock_;
  WaypointMission* mission_;
  std::stop_token stop_;
  ControllerObserver* observer_;
  SetpointGuard guard_;
  ObservationServer server_;
  std::shared_ptr<FootprintMap> seen_;
  std::vector<SearchChange> unplanned_;
  /// Offboard: the survey path the sweep action flies, from the current
  /// planner start, and how much of it the sweeps since then have flown (m).
  std::vector<Eigen::Vector2d> sweep_;
  double sweep_done_ = 0.0;
  /// Offboard: the detection the last planner start handed to an inspection.
  std::optional<Eigen::Vector2d> detected_at_;
  ControllerRecord record_;
  std::future<void> busy_;
  std::optional<Eigen::Vector3d> pose_now_;
  std::optional<Fault> fault_;
  std::optional<double> fault_since_;
  std::size_t step_frames_ = 0;
  double start_ = 0.0;
  double next_path_ = 0.0;
  bool planning_ = false;
  bool failed_ = false;
  bool in_mission_ = false;  ///< the vehicle flies the survey's waypoint mission
};

FlightController::FlightController(Scenario scenario, ControllerSettings settings, std::uint64_t seed)
    : FlightController(scenario, settings,
                     std::make_unique<AbtPlanner>(scenario, settings.flight.planner, seed)) {}

FlightController::FlightController(Scenario scenario, ControllerSettings settings,
                               std::unique_ptr<SearchPlanner> planner)
    : scenario_(std::move(scenario)), settings_(std::move(settings)), planner_(std::move(planner)) {
  settings_.validate();
  if (!planner_) detail::raise<InvalidArgument>("FlightController: the planner is null");
  scenario_.settings.validate("scenario.planner");
  if (settings_.tick > scenario_.settings.time_step) {
    detail::raise<InvalidArgument>("onboard.tick: must not exceed the planner's time step (" +
                                   detail::format_number(scenario_.settings.time_step) +
                                   " s), got " + detail::format_number(settings_.tick));
  }
  // The guard's checks (a polygon with room inside the margin) now, not in flight.
  (void)SetpointGuard(scenario_.area, scenario_.settings.z_min, scenario_.settings.z_max,
                      settings_.guard_margin);
}

FlightController::~FlightController() = default;

ControllerRecord FlightController::run(const VehicleLink& vehicle, std::stop_token stop,
                                      ControllerObserver* observer) {
  if (ran_) detail::raise<LogicError>("FlightController::run: a controller flies one flight only");
  ran_ = true;
  return Loop(scenario_, settings_, *planner_, vehicle, std::move(stop), observer).run();
}

ControllerRecord FlightController::run(PoseSource& pose, DetectorSource& detector,
                                      SetpointSink& sink, RuntimeClock& clock,
                                      std::stop_token stop, ControllerObserver* observer) {
  return run(VehicleLink{pose, detector, sink, clock}, std::move(stop), observer);
}

}  // namespace abt::sar
