// The onboard runtime (abt/sar/onboard.hpp): the setpoint guard, the
// simulated vehicle behind the runtime's interfaces, whole flights of the
// loop in the three modes, and what the loop does on each fault: a stale or
// missing pose, a silent detector, malformed detections, a late planner, a
// planner that fails, a planner that asks for setpoints outside the limits.
#include "abt/sar/onboard.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "abt/sar/sim_vehicle.hpp"
#include "sar/sar_test_support.hpp"

namespace {

using abt::sar::AbtPlanner;
using abt::sar::FlightMode;
using abt::sar::Frame;
using abt::sar::OnboardConfig;
using abt::sar::OnboardPlanner;
using abt::sar::OnboardRecord;
using abt::sar::OnboardSettings;
using abt::sar::PoseReading;
using abt::sar::Scenario;
using abt::sar::SearchPlanner;
using abt::sar::SetpointGuard;
using abt::sar::SimulatedVehicle;
using abt::sar::test::error_of;

const Scenario& trial() {
  static const Scenario scenario = abt::sar::default_scenario();
  return scenario;
}

Eigen::Vector2d site(const std::string& name) { return trial().world.site(name).position; }

/// A small episode budget, so that flights take a fraction of a second and
/// come out the same on every machine; the deadlines are far above what the
/// budget needs, so that they never decide a test that is not about them.
OnboardSettings quick(FlightMode mode) {
  OnboardSettings s;
  s.mission.mode = mode;
  s.mission.planner.boot_episodes = 2000;
  s.mission.planner.step_episodes = 300;
  s.mission.planner.particles = 300;
  s.step_deadline = std::chrono::milliseconds(20000);
  s.boot_deadline = std::chrono::milliseconds(60000);
  return s;
}

SimulatedVehicle vehicle_for(const OnboardSettings& s, std::optional<Eigen::Vector2d> victim,
                             std::uint64_t seed) {
  return SimulatedVehicle(trial(), s.mission.detector, s.mission.autopilot, victim, seed);
}

OnboardRecord fly(const OnboardSettings& s, std::optional<Eigen::Vector2d> victim,
                  std::uint64_t seed) {
  SimulatedVehicle v = vehicle_for(s, victim, seed);
  OnboardPlanner planner(trial(), s, seed);
  return planner.run(v, v, v, v);
}

/// Every setpoint the loop sent lies inside the survey polygon and the
/// altitude limits (no margin: the limits themselves).
void expect_inside_limits(const OnboardRecord& record) {
  const SetpointGuard limits(trial().area, trial().settings.z_min, trial().settings.z_max, 0.0);
  ASSERT_FALSE(record.setpoints.empty());
  for (const abt::sar::SetpointRecord& s : record.setpoints) {
    EXPECT_TRUE(limits.admits(s.sent)) << "at t = " << s.time << ": " << s.sent.transpose();
  }
}

bool reported_near(const OnboardRecord& record, const Eigen::Vector2d& at) {
  for (const abt::sar::VictimReport& r : record.run.reports) {
    if ((r.position - at).norm() <= trial().world.match_radius) return true;
  }
  return false;
}

bool has_fault(const OnboardRecord& record, const std::string& text) {
  for (const abt::sar::FaultRecord& f : record.faults) {
    if (f.reason.find(text) != std::string::npos) return true;
  }
  return false;
}

// ---- SetpointGuard ----

std::vector<Eigen::Vector2d> square(double side) {
  return {{0.0, 0.0}, {side, 0.0}, {side, side}, {0.0, side}};
}

TEST(SetpointGuard, PassesWhatIsInsideTheLimits) {
  SetpointGuard guard(square(50.0), 5.0, 16.0, 0.5);
  const SetpointGuard::Result r = guard.apply({10.0, 20.0, 8.0});
  EXPECT_EQ(r.action, SetpointGuard::Action::passed);
  EXPECT_EQ(r.setpoint, Eigen::Vector3d(10.0, 20.0, 8.0));
}

TEST(SetpointGuard, ClampsAltitudeToTheLimits) {
  SetpointGuard guard(square(50.0), 5.25, 16.0, 0.5);
  EXPECT_DOUBLE_EQ(guard.apply({10.0, 10.0, 2.0}).setpoint.z(), 5.25);
  EXPECT_DOUBLE_EQ(guard.apply({10.0, 10.0, -3.0}).setpoint.z(), 5.25);
  EXPECT_DOUBLE_EQ(guard.apply({10.0, 10.0, 40.0}).setpoint.z(), 16.0);
  EXPECT_EQ(guard.apply({10.0, 10.0, 40.0}).action, SetpointGuard::Action::clamped);
}

TEST(SetpointGuard, PullsAPointOutsideToTheNearestEdgeWithinTheMargin) {
  SetpointGuard guard(square(50.0), 5.0, 16.0, 1.0);
  const SetpointGuard::Result r = guard.apply({80.0, 20.0, 8.0});
  EXPECT_EQ(r.action, SetpointGuard::Action::clamped);
  // The nearest edge is x = 50; the result is just inside its margin.
  EXPECT_NEAR(r.setpoint.x(), 49.0, 0.3);
  EXPECT_NEAR(r.setpoint.y(), 20.0, 0.5);
  EXPECT_TRUE(guard.admits(r.setpoint));
  // A point inside but within the margin of an edge is moved in as well.
  EXPECT_EQ(guard.apply({49.8, 20.0, 8.0}).action, SetpointGuard::Action::clamped);
}

TEST(SetpointGuard, HoldsTheLastSetpointForANonFiniteOne) {
  SetpointGuard guard(square(50.0), 5.0, 16.0, 0.5);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Before any setpoint, the anchor (inside, at z_min).
  const SetpointGuard::Result first = guard.apply({nan, 1.0, 8.0});
  EXPECT_EQ(first.action, SetpointGuard::Action::held);
  EXPECT_EQ(first.setpoint, Eigen::Vector3d(guard.anchor().x(), guard.anchor().y(), 5.0));
  (void)guard.apply({12.0, 13.0, 9.0});
  const SetpointGuard::Result held =
      guard.apply({1.0, std::numeric_limits<double>::infinity(), 8.0});
  EXPECT_EQ(held.action, SetpointGuard::Action::held);
  EXPECT_EQ(held.setpoint, Eigen::Vector3d(12.0, 13.0, 9.0));
}

TEST(SetpointGuard, NothingItSendsLeavesTheLimits) {
  // The trial's polygon (not a rectangle in the local frame) and anything at
  // all: far away, inside, on the edges, not finite.
  SetpointGuard guard(trial().area, trial().settings.z_min, trial().settings.z_max, 0.5);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coordinate(-300.0, 300.0);
  std::uniform_real_distribution<double> height(-50.0, 80.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < 3000; ++i) {
    Eigen::Vector3d wanted(coordinate(rng), coordinate(rng), height(rng));
    if (i % 10 == 3) wanted.y() = nan;
    if (i % 10 == 5) wanted.head<2>() = trial().area[static_cast<std::size_t>(i) % 4];
    const Eigen::Vector3d sent = guard.apply(wanted).setpoint;
    ASSERT_TRUE(guard.admits(sent)) << "for " << wanted.transpose() << " sent " << sent.transpose();
  }
}

TEST(SetpointGuard, RefusesLimitsItCannotKeep) {
  EXPECT_NE(error_of([] {
              SetpointGuard({{0, 0}, {1, 0}}, 5.0, 16.0);
            }).find("at least 3 corners, got 2"),
            std::string::npos);
  EXPECT_NE(error_of([] { SetpointGuard(square(10.0), 16.0, 5.0); }).find("z_min < z_max"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              SetpointGuard(square(10.0), 5.0, 16.0, -1.0);
            }).find("margin must be >= 0, got -1"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              SetpointGuard(square(2.0), 5.0, 16.0, 1.5);
            }).find("no point of the survey polygon lies 1.5 m inside"),
            std::string::npos);
}

// ---- SimulatedVehicle ----

TEST(SimulatedVehicle, ReportsThePoseWithItsGnssErrorAndTheFramesAtTheFrameRate) {
  const OnboardSettings s = quick(FlightMode::offboard);
  SimulatedVehicle v = vehicle_for(s, site("L1"), 3);
  v.sleep_until(4.0, {});
  EXPECT_NEAR(v.now(), 4.0, 1e-9);
  const std::optional<PoseReading> pose = v.latest_pose();
  ASSERT_TRUE(pose.has_value());
  EXPECT_DOUBLE_EQ(pose->stamp, 4.0);
  EXPECT_EQ(pose->position, v.position() + v.world().gnss_error());
  // The frames of 4 s at the profile's frame rate.
  EXPECT_EQ(v.take_frames().size(),
            static_cast<std::size_t>(std::lround(4.0 * s.mission.detector.frame_rate)));
  EXPECT_TRUE(v.take_frames().empty());
}

TEST(SimulatedVehicle, FliesToASetpointAndIgnoresANonFiniteOne) {
  const OnboardSettings s = quick(FlightMode::offboard);
  SimulatedVehicle v = vehicle_for(s, std::nullopt, 3);
  const Eigen::Vector3d target = trial().start + Eigen::Vector3d(6.0, 0.0, 0.0);
  v.send(target);
  v.send(Eigen::Vector3d(std::nan(""), 0.0, 0.0));
  EXPECT_EQ(v.bad_setpoints(), 1U);
  v.sleep_until(15.0, {});
  // Held in the GNSS estimate: the reported position is at the setpoint.
  EXPECT_LT((v.reported() - target).norm(), 0.5);
}

// ---- whole flights ----

TEST(OnboardPlanner, HybridConfirmsTheVictimAtL1InsideTheLimits) {
  const OnboardSettings s = quick(FlightMode::hybrid);
  int confirmed = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const OnboardRecord record = fly(s, site("L1"), seed);
    expect_inside_limits(record);
    EXPECT_EQ(record.late_steps, 0U);
    EXPECT_TRUE(record.faults.empty()) << record.faults.front().reason;
    EXPECT_FALSE(record.run.inspections.empty());
    if (record.run.end_reason == "confirmed") {
      EXPECT_TRUE(reported_near(record, site("L1"))) << "seed " << seed;
      ++confirmed;
    }
  }
  EXPECT_GE(confirmed, 2);
}

TEST(OnboardPlanner, OffboardSearchesTheAreaAndConfirms) {
  OnboardSettings s = quick(FlightMode::offboard);
  s.mission.planner.particles = 1000;
  const OnboardRecord record = fly(s, site("L1"), 2);
  expect_inside_limits(record);
  EXPECT_EQ(record.run.end_reason, "confirmed");
  EXPECT_TRUE(reported_near(record, site("L1")));
  EXPECT_GT(record.run.steps.size(), 3U);
  // One setpoint a step at least, each answering its observation in time.
  EXPECT_GE(record.setpoints.size(), record.run.steps.size());
  EXPECT_LT(record.max_response_ms, 20000.0);
}

TEST(OnboardPlanner, MissionModeFliesTheSurveyAndReportsTheClusters) {
  const OnboardSettings s = quick(FlightMode::mission);
  const OnboardRecord record = fly(s, site("L1"), 4);
  expect_inside_limits(record);
  EXPECT_EQ(record.run.end_reason, "survey complete");
  EXPECT_TRUE(record.run.steps.empty());
  EXPECT_TRUE(reported_near(record, site("L1")));
  // The paper's survey at 2 m/s takes about 3 minutes (docs/SAR.md).
  EXPECT_GT(record.run.flight_time, 150.0);
  EXPECT_LT(record.run.flight_time, 260.0);
}

TEST(OnboardPlanner, StopsWhenAskedTo) {
  const OnboardSettings s = quick(FlightMode::offboard);
  SimulatedVehicle v = vehicle_for(s, std::nullopt, 2);
  OnboardPlanner planner(trial(), s, 2);
  std::stop_source stop;
  stop.request_stop();
  const OnboardRecord record = planner.run(v, v, v, v, stop.get_token());
  EXPECT_EQ(record.run.end_reason, "stopped");
  EXPECT_THROW((void)planner.run(v, v, v, v), abt::LogicError);
}

// ---- faults ----

/// The vehicle's pose until `from` (clock seconds); then the last one again
/// and again, as a dead link leaves it.
class FreezingPose final : public abt::sar::PoseSource {
 public:
  FreezingPose(SimulatedVehicle& v, double from) : v_(v), from_(from) {}
  std::optional<PoseReading> latest_pose() override {
    if (v_.now() < from_) last_ = v_.latest_pose();
    return last_;
  }

 private:
  SimulatedVehicle& v_;
  double from_;
  std::optional<PoseReading> last_;
};

TEST(OnboardFaults, AStalePoseHoldsTheLastKnownPositionThenEndsTheRun) {
  OnboardSettings s = quick(FlightMode::offboard);
  s.max_hold = 10.0;
  SimulatedVehicle v = vehicle_for(s, std::nullopt, 5);
  FreezingPose pose(v, 30.0);
  OnboardPlanner planner(trial(), s, 5);
  const OnboardRecord record = planner.run(pose, v, v, v);
  ASSERT_TRUE(has_fault(record, "pose stale"));
  // Recorded once when it started, not at every poll while it lasted.
  EXPECT_EQ(record.faults.size(), 1U) << record.faults.back().reason;
  EXPECT_EQ(record.run.end_reason.rfind("faults for 10", 0), 0U) << record.run.end_reason;
  // After the fault, every setpoint is the hold at the last pose seen.
  const Eigen::Vector3d last_seen = record.run.path.back().position;
  const double fault_time = record.faults.front().time;
  bool any = false;
  for (const abt::sar::SetpointRecord& sp : record.setpoints) {
    if (sp.time < fault_time) continue;
    any = true;
    EXPECT_LT((sp.wanted - last_seen).norm(), 1e-9) << "at " << sp.time;
  }
  EXPECT_TRUE(any);
  expect_inside_limits(record);
}

class NoPose final : public abt::sar::PoseSource {
 public:
  std::optional<PoseReading> latest_pose() override { return std::nullopt; }
};

TEST(OnboardFaults, NoPoseAtAllSendsNothing) {
  OnboardSettings s = quick(FlightMode::hybrid);
  s.first_pose_timeout = 5.0;
  SimulatedVehicle v = vehicle_for(s, std::nullopt, 5);
  NoPose pose;
  OnboardPlanner planner(trial(), s, 5);
  const OnboardRecord record = planner.run(pose, v, v, v);
  EXPECT_EQ(record.run.end_reason, "no pose from the autopilot within 5.00 s");
  EXPECT_TRUE(record.setpoints.empty());
}

/// The vehicle's frames, spoilt between `from` and `to` (clock seconds).
class FaultyDetector final : public abt::sar::DetectorSource {
 public:
  enum class Fault { silent, bad_score, nan_pixel };
  FaultyDetector(SimulatedVehicle& v, Fault fault, double from, double to)
      : v_(v), fault_(fault), from_(from), to_(to) {}
  std::vector<Frame> take_frames() override {
    std::vector<Frame> frames = v_.take_frames();
    if (v_.now() < from_ || v_.now() >= to_ || frames.empty()) return frames;
    abt::sar::Detection bad;
    switch (fault_) {
      case Fault::silent:
        return {};
      case Fault::bad_score:
        bad.pixel = {100.0, 100.0};
        bad.score = 1.7;
        break;
      case Fault::nan_pixel:
        bad.pixel = {std::nan(""), 100.0};
        bad.score = 0.8;
        break;
    }
    frames.front().detections.push_back(bad);
    return frames;
  }

 private:
  SimulatedVehicle& v_;
  Fault fault_;
  double from_;
  double to_;
};

TEST(OnboardFaults, ASilentDetectorHoversAndTheBeliefWaits) {
  const OnboardSettings s = quick(FlightMode::offboard);
  SimulatedVehicle v = vehicle_for(s, site("L1"), 6);
  FaultyDetector detector(v, FaultyDetector::Fault::silent, 20.0, 36.0);
  OnboardPlanner planner(trial(), s, 6);
  const OnboardRecord record = planner.run(v, detector, v, v);
  ASSERT_TRUE(has_fault(record, "detector silent (0 frames in 4.00 s)"));
  // The steps of the silence hovered and were not fed to the belief; the
  // steps after it were.
  std::size_t silent = 0;
  std::size_t after = 0;
  for (const abt::sar::StepRecord& step : record.run.steps) {
    if (step.time >= 20.0 && step.time + 4.0 <= 36.0) {
      ++silent;
      EXPECT_EQ(step.update.rfind("skipped: ", 0), 0U)
          << "step " << step.step << ": " << step.update;
      if (step.time >= 24.0) {
        EXPECT_EQ(step.action, abt::sar::Move::hover) << step.step;
      }
    }
    if (step.time >= 36.0 && (step.update == "ok" || step.update == "replenished")) ++after;
  }
  EXPECT_GE(silent, 3U);
  EXPECT_GT(after, 5U);
  expect_inside_limits(record);
}

TEST(OnboardFaults, MalformedDetectionsAreNamedAndHeld) {
  for (const auto fault : {FaultyDetector::Fault::bad_score, FaultyDetector::Fault::nan_pixel}) {
    const OnboardSettings s = quick(FlightMode::hybrid);
    SimulatedVehicle v = vehicle_for(s, site("L1"), 7);
    FaultyDetector detector(v, fault, 10.0, 12.0);
    OnboardPlanner planner(trial(), s, 7);
    const OnboardRecord record = planner.run(v, detector, v, v);
    ASSERT_FALSE(record.faults.empty());
    const std::string& reason = record.faults.front().reason;
    if (fault == FaultyDetector::Fault::bad_score) {
      EXPECT_EQ(reason, "detection score 1.7 outside [0, 1]");
    } else {
      EXPECT_EQ(reason, "detection at pixel (nan, 100) outside the 640 x 480 image");
    }
    EXPECT_NEAR(record.faults.front().time, 10.0, 0.2);
    // The fault passed and the survey went on.
    EXPECT_NE(record.run.end_reason.rfind("faults", 0), 0U);
    expect_inside_limits(record);
  }
}

/// The ABT planner with a step that takes `delay` before it starts, the
/// first `slow_steps` times (a belief update that cannot be interrupted).
class SlowPlanner final : public SearchPlanner {
 public:
  SlowPlanner(std::chrono::milliseconds delay, int slow_steps)
      : inner_(trial(), quick(FlightMode::offboard).mission.planner, 8),
        delay_(delay),
        slow_steps_(slow_steps) {}
  void start(const abt::sar::VictimPrior& prior, const Eigen::Vector3d& uav,
             std::shared_ptr<const abt::sar::FootprintMap> seen, std::size_t max_steps,
             std::stop_token stop) override {
    inner_.start(prior, uav, std::move(seen), max_steps, std::move(stop));
  }
  abt::sar::Move best_action() const override { return inner_.best_action(); }
  StepResult step(abt::sar::Move action, const abt::sar::SearchObservation& o,
                  std::span<const abt::sar::SearchChange> seen,
                  std::chrono::steady_clock::time_point deadline, std::stop_token stop) override {
    if (slow_steps_ > 0) {
      --slow_steps_;
      std::this_thread::sleep_for(delay_);
    }
    return inner_.step(action, o, seen, deadline, std::move(stop));
  }
  double absent_share() const override { return inner_.absent_share(); }
  const abt::sar::VictimSearchModel& model() const override { return inner_.model(); }

 private:
  AbtPlanner inner_;
  std::chrono::milliseconds delay_;
  int slow_steps_;
};

TEST(OnboardFaults, ALatePlannerIsAnsweredWithAHoverAtTheDeadline) {
  OnboardSettings s = quick(FlightMode::offboard);
  s.step_deadline = std::chrono::milliseconds(50);
  s.mission.planner.step_episodes = 100;
  SimulatedVehicle v = vehicle_for(s, site("L1"), 8);
  OnboardPlanner planner(trial(), s,
                         std::make_unique<SlowPlanner>(std::chrono::milliseconds(1500), 2));
  const OnboardRecord record = planner.run(v, v, v, v);
  EXPECT_GE(record.late_steps, 2U) << record.run.end_reason;
  ASSERT_TRUE(has_fault(record, "planner late (deadline 50 ms)"));
  // The answer came at the deadline, not when the planner was done: far
  // sooner than the 1.5 s the planner took.
  EXPECT_LT(record.max_response_ms, 1000.0);
  // The flight went on with the planner once it had caught up.
  EXPECT_GT(record.run.steps.size(), record.late_steps + 2);
  expect_inside_limits(record);
}

class FailingPlanner final : public SearchPlanner {
 public:
  FailingPlanner() : inner_(trial(), quick(FlightMode::offboard).mission.planner, 9) {}
  void start(const abt::sar::VictimPrior& prior, const Eigen::Vector3d& uav,
             std::shared_ptr<const abt::sar::FootprintMap> seen, std::size_t max_steps,
             std::stop_token stop) override {
    inner_.start(prior, uav, std::move(seen), max_steps, std::move(stop));
  }
  abt::sar::Move best_action() const override { return inner_.best_action(); }
  StepResult step(abt::sar::Move, const abt::sar::SearchObservation&,
                  std::span<const abt::sar::SearchChange>, std::chrono::steady_clock::time_point,
                  std::stop_token) override {
    throw std::runtime_error("out of memory in the update");
  }
  double absent_share() const override { return inner_.absent_share(); }
  const abt::sar::VictimSearchModel& model() const override { return inner_.model(); }

 private:
  AbtPlanner inner_;
};

TEST(OnboardFaults, APlannerThatFailsEndsTheRunHovering) {
  const OnboardSettings s = quick(FlightMode::offboard);
  SimulatedVehicle v = vehicle_for(s, site("L1"), 9);
  OnboardPlanner planner(trial(), s, std::make_unique<FailingPlanner>());
  const OnboardRecord record = planner.run(v, v, v, v);
  EXPECT_EQ(record.run.end_reason, "planner failed");
  EXPECT_TRUE(has_fault(record, "planner failed: out of memory in the update"));
  // The last setpoint is the hold where the UAV was.
  const abt::sar::SetpointRecord& last = record.setpoints.back();
  EXPECT_LT((last.sent.head<2>() - record.run.path.back().position.head<2>()).norm(), 1.0);
}

TEST(OnboardFaults, SetpointsStayInsideTheLimitsWhateverThePlannerSays) {
  // The planner plans over a wider area and lower altitudes than the loop's
  // scenario allows, so its setpoints leave the limits; the guard keeps them in.
  Scenario wide = trial();
  for (Eigen::Vector2d& c : wide.area) c = 3.0 * c - 2.0 * wide.area.front();
  wide.settings.z_min = 1.0;
  OnboardSettings s = quick(FlightMode::offboard);
  s.mission.planner.step_episodes = 200;
  SimulatedVehicle v = vehicle_for(s, std::nullopt, 10);
  OnboardPlanner planner(trial(), s, std::make_unique<AbtPlanner>(wide, s.mission.planner, 10));
  const OnboardRecord record = planner.run(v, v, v, v);
  std::size_t clamped = 0;
  for (const abt::sar::SetpointRecord& sp : record.setpoints) {
    if (sp.guard == SetpointGuard::Action::clamped) ++clamped;
  }
  EXPECT_GT(clamped, 0U);
  expect_inside_limits(record);
}

// ---- settings and configuration files ----

TEST(OnboardSettings, BadValuesAreNamed) {
  OnboardSettings s;
  s.step_deadline = std::chrono::milliseconds(0);
  EXPECT_EQ(error_of([&] { s.validate(); }), "onboard.step_deadline_ms: must be positive, got 0");
  s = OnboardSettings{};
  s.min_frame_share = 1.5;
  EXPECT_EQ(error_of([&] { s.validate(); }), "onboard.min_frame_share: must be in [0, 1], got 1.5");
  s = OnboardSettings{};
  s.tick = 5.0;
  EXPECT_EQ(error_of([&] { OnboardPlanner(trial(), s); }),
            "onboard.tick: must not exceed the planner's time step (4 s), got 5");
}

TEST(OnboardConfig, ReadsEveryKeyAndKeepsTheDefaultsOfTheRest) {
  const OnboardConfig c = abt::sar::parse_onboard_config(R"(
mode: offboard
detector: thermal
seed: 42
planner: {boot_episodes: 1000, step_episodes: 150, particles: 200}
hybrid: {max_inspection_steps: 12}
onboard: {step_deadline_ms: 800, tick: 0.05, max_pose_age: 0.3, guard_margin: 1.0}
)",
                                                         "test.yaml");
  EXPECT_EQ(c.settings.mission.mode, FlightMode::offboard);
  EXPECT_EQ(c.settings.mission.detector.camera, "thermal");
  EXPECT_EQ(c.scenario.camera.width_px, abt::sar::Camera::thermal().width_px);
  EXPECT_EQ(c.scenario.camera.height_px, abt::sar::Camera::thermal().height_px);
  EXPECT_EQ(c.seed, 42U);
  EXPECT_EQ(c.settings.mission.planner.step_episodes, 150U);
  EXPECT_EQ(c.settings.mission.planner.max_depth, abt::sar::PlannerBudget{}.max_depth);
  EXPECT_EQ(c.settings.mission.max_inspection_steps, 12U);
  EXPECT_EQ(c.settings.step_deadline, std::chrono::milliseconds(800));
  EXPECT_DOUBLE_EQ(c.settings.tick, 0.05);
  EXPECT_DOUBLE_EQ(c.settings.guard_margin, 1.0);
  EXPECT_DOUBLE_EQ(c.settings.max_hold, OnboardSettings{}.max_hold);
  EXPECT_EQ(c.scenario.source, "<built-in>");
}

TEST(OnboardConfig, ErrorsNameTheFileLineAndKey) {
  const auto error = [](const char* yaml) {
    return error_of([&] { (void)abt::sar::parse_onboard_config(yaml, "node.yaml"); });
  };
  EXPECT_EQ(error("onboard:\n  step_deadline_ms: -5\n"),
            "node.yaml:2:21: onboard.step_deadline_ms: must be at least 1, got -5");
  EXPECT_EQ(error("mode: survey\n"),
            "node.yaml:1:7: mode: unknown flight mode \"survey\"; expected mission, offboard or "
            "hybrid");
  EXPECT_NE(error("onboard:\n  deadline: 3\n").find("node.yaml:2:3: onboard.deadline: unknown key"),
            std::string::npos);
  EXPECT_EQ(error("onboard:\n  tick: 6\n"),
            "node.yaml:2:9: onboard.tick: must not exceed the planner's time step (4 s)");
  EXPECT_NE(error("scenario: missing.yaml\n").find("missing.yaml: cannot open the scenario file"),
            std::string::npos);
  EXPECT_EQ(error("seed: -1\n"), "node.yaml:1:7: seed: must be a whole number >= 0, got -1");
}

TEST(OnboardConfig, TheShippedConfigurationsRead) {
  const OnboardConfig test = abt::sar::load_onboard_config(ABT_ONBOARD_CONFIGS "/test_hybrid.yaml");
  EXPECT_EQ(test.settings.mission.mode, FlightMode::hybrid);
  EXPECT_EQ(test.settings.mission.planner.step_episodes, 300U);
  const OnboardConfig paper =
      abt::sar::load_onboard_config(ABT_ONBOARD_CONFIGS "/paper_hybrid.yaml");
  EXPECT_EQ(paper.settings.mission.planner.step_wall, std::chrono::milliseconds(500));
  EXPECT_EQ(paper.settings.step_deadline, std::chrono::milliseconds(600));
  EXPECT_EQ(paper.settings.mission.planner.boot_wall, std::chrono::milliseconds(4000));
}

TEST(OnboardConfig, AnEmptyFileIsTheBuiltInScenarioWithTheDefaults) {
  const OnboardConfig c = abt::sar::parse_onboard_config("", "empty.yaml");
  EXPECT_EQ(c.scenario.name, trial().name);
  EXPECT_EQ(c.settings.step_deadline, OnboardSettings{}.step_deadline);
}

}  // namespace
