// The flight controller flown as onboard (abt/sar/flight/controller.hpp):
// the simulated vehicle behind the controller's interfaces, whole flights
// in the three modes, and what the loop does on each fault: a stale or
// missing pose, a silent detector, malformed detections, a late planner, a
// planner that fails, a planner that asks for setpoints outside the limits.
#include "abt/sar/flight/onboard_config.hpp"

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

#include "abt/sar/sim/scenario.hpp"
#include "abt/sar/sim/vehicle.hpp"
#include "sar/sar_test_support.hpp"

namespace {

using abt::sar::AbtPlanner;
using abt::sar::FlightMode;
using abt::sar::Frame;
using abt::sar::OnboardConfig;
using abt::sar::FlightController;
using abt::sar::ControllerRecord;
using abt::sar::ControllerSettings;
using abt::sar::PoseReading;
using abt::sar::SimScenario;
using abt::sar::SearchPlanner;
using abt::sar::SetpointGuard;
using abt::sar::SimulatedVehicle;
using abt::sar::test::error_of;

const SimScenario& trial() {
  static const SimScenario scenario = abt::sar::default_sim_scenario();
  return scenario;
}

Eigen::Vector2d site(const std::string& name) { return trial().world.site(name).position; }

/// A small episode budget, so that flights take a fraction of a second and
/// come out the same on every machine; the deadlines are far above what the
/// budget needs, so that they never decide a test that is not about them.
ControllerSettings quick(FlightMode mode) {
  ControllerSettings s;
  s.flight.mode = mode;
  s.flight.planner.boot_episodes = 2000;
  s.flight.planner.step_episodes = 300;
  s.flight.planner.particles = 300;
  s.step_deadline = std::chrono::milliseconds(20000);
  s.boot_deadline = std::chrono::milliseconds(60000);
  return s;
}

SimulatedVehicle vehicle_for(const ControllerSettings& s, std::optional<Eigen::Vector2d> victim,
                             std::uint64_t seed) {
  abt::sar::AutopilotSettings autopilot;
  autopilot.acceptance_radius = s.flight.acceptance_radius;
  return SimulatedVehicle(trial(), s.flight.detector, autopilot, victim, seed);
}

ControllerRecord fly(const ControllerSettings& s, std::optional<Eigen::Vector2d> victim,
                  std::uint64_t seed) {
  SimulatedVehicle v = vehicle_for(s, victim, seed);
  FlightController planner(trial(), s, seed);
  return planner.run(v, v, v, v);
}

/// Every setpoint the loop sent lies inside the survey polygon and the
/// altitude limits (no margin: the limits themselves).
void expect_inside_limits(const ControllerRecord& record) {
  const SetpointGuard limits(trial().area, trial().settings.z_min, trial().settings.z_max, 0.0);
  ASSERT_FALSE(record.setpoints.empty());
  for (const abt::sar::SetpointRecord& s : record.setpoints) {
    EXPECT_TRUE(limits.admits(s.sent)) << "at t = " << s.time << ": " << s.sent.transpose();
  }
}

bool reported_near(const ControllerRecord& record, const Eigen::Vector2d& at) {
  for (const abt::sar::VictimReport& r : record.run.reports) {
    if ((r.position - at).norm() <= trial().world.match_radius) return true;
  }
  return false;
}

bool has_fault(const ControllerRecord& record, const std::string& text) {
  for (const abt::sar::FaultRecord& f : record.faults) {
    if (f.reason.find(text) != std::string::npos) return true;
  }
  return false;
}

// ---- SimulatedVehicle ----

TEST(SimulatedVehicle, ReportsThePoseWithItsGnssErrorAndTheFramesAtTheFrameRate) {
  const ControllerSettings s = quick(FlightMode::offboard);
  SimulatedVehicle v = vehicle_for(s, site("L1"), 3);
  v.sleep_until(4.0, {});
  EXPECT_NEAR(v.now(), 4.0, 1e-9);
  const std::optional<PoseReading> pose = v.latest_pose();
  ASSERT_TRUE(pose.has_value());
  EXPECT_DOUBLE_EQ(pose->stamp, 4.0);
  EXPECT_EQ(pose->position, v.position() + v.world().gnss_error());
  // The frames of 4 s at the profile's frame rate.
  EXPECT_EQ(v.take_frames().size(),
            static_cast<std::size_t>(std::lround(4.0 * s.flight.detector.frame_rate)));
  EXPECT_TRUE(v.take_frames().empty());
}

TEST(SimulatedVehicle, FliesToASetpointAndIgnoresANonFiniteOne) {
  const ControllerSettings s = quick(FlightMode::offboard);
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

TEST(FlightController, HybridConfirmsTheVictimAtL1InsideTheLimits) {
  ControllerSettings s = quick(FlightMode::hybrid);
  s.flight.end_at_confirmation = true;
  int confirmed = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const ControllerRecord record = fly(s, site("L1"), seed);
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

TEST(FlightController, OffboardSearchesTheAreaAndConfirms) {
  ControllerSettings s = quick(FlightMode::offboard);
  s.flight.planner.particles = 1000;
  const ControllerRecord record = fly(s, site("L1"), 2);
  expect_inside_limits(record);
  EXPECT_EQ(record.run.end_reason, "confirmed");
  EXPECT_TRUE(reported_near(record, site("L1")));
  EXPECT_GT(record.run.steps.size(), 3U);
  // One setpoint a step at least, each answering its observation in time.
  EXPECT_GE(record.setpoints.size(), record.run.steps.size());
  EXPECT_LT(record.max_response_ms, 20000.0);
}

TEST(FlightController, MissionModeFliesTheSurveyAndReportsTheClusters) {
  const ControllerSettings s = quick(FlightMode::mission);
  const ControllerRecord record = fly(s, site("L1"), 4);
  expect_inside_limits(record);
  EXPECT_EQ(record.run.end_reason, "survey complete");
  EXPECT_TRUE(record.run.steps.empty());
  EXPECT_TRUE(reported_near(record, site("L1")));
  // The paper's survey at 2 m/s takes about 3 minutes (docs/SAR.md).
  EXPECT_GT(record.run.flight_time, 150.0);
  EXPECT_LT(record.run.flight_time, 260.0);
}

TEST(FlightController, StopsWhenAskedTo) {
  const ControllerSettings s = quick(FlightMode::offboard);
  SimulatedVehicle v = vehicle_for(s, std::nullopt, 2);
  FlightController planner(trial(), s, 2);
  std::stop_source stop;
  stop.request_stop();
  const ControllerRecord record = planner.run(v, v, v, v, stop.get_token());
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
  /// The pose it froze at.
  [[nodiscard]] const std::optional<PoseReading>& last() const { return last_; }

 private:
  SimulatedVehicle& v_;
  double from_;
  std::optional<PoseReading> last_;
};

TEST(OnboardFaults, AStalePoseHoldsTheLastKnownPositionThenEndsTheRun) {
  ControllerSettings s = quick(FlightMode::offboard);
  s.max_hold = 10.0;
  SimulatedVehicle v = vehicle_for(s, std::nullopt, 5);
  FreezingPose pose(v, 30.0);
  FlightController planner(trial(), s, 5);
  const ControllerRecord record = planner.run(pose, v, v, v);
  ASSERT_TRUE(has_fault(record, "pose stale"));
  // Recorded once when it started, not at every poll while it lasted.
  EXPECT_EQ(record.faults.size(), 1U) << record.faults.back().reason;
  EXPECT_EQ(record.run.end_reason.rfind("faults for 10", 0), 0U) << record.run.end_reason;
  // After the fault, every setpoint is the hold at the last pose seen.
  ASSERT_TRUE(pose.last().has_value());
  const Eigen::Vector3d last_seen = pose.last()->position;
  const double fault_time = record.faults.front().time;
  bool any = false;
  for (const abt::sar::SetpointRecord& sp : record.setpoints) {
    if (sp.time < fault_time) continue;
    any = true;
    // (A planner step's hover starts from the pose pulled inside the guard's
    // margin, so it may lie up to the margin from the pose itself.)
    EXPECT_LT((sp.wanted - last_seen).norm(), s.guard_margin + 1e-9) << "at " << sp.time;
  }
  EXPECT_TRUE(any);
  expect_inside_limits(record);
}

class NoPose final : public abt::sar::PoseSource {
 public:
  std::optional<PoseReading> latest_pose() override { return std::nullopt; }
};

TEST(OnboardFaults, NoPoseAtAllSendsNothing) {
  ControllerSettings s = quick(FlightMode::hybrid);
  s.first_pose_timeout = 5.0;
  SimulatedVehicle v = vehicle_for(s, std::nullopt, 5);
  NoPose pose;
  FlightController planner(trial(), s, 5);
  const ControllerRecord record = planner.run(pose, v, v, v);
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
  const ControllerSettings s = quick(FlightMode::offboard);
  SimulatedVehicle v = vehicle_for(s, site("L1"), 6);
  FaultyDetector detector(v, FaultyDetector::Fault::silent, 20.0, 36.0);
  FlightController planner(trial(), s, 6);
  const ControllerRecord record = planner.run(v, detector, v, v);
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
    const ControllerSettings s = quick(FlightMode::hybrid);
    SimulatedVehicle v = vehicle_for(s, site("L1"), 7);
    FaultyDetector detector(v, fault, 10.0, 12.0);
    FlightController planner(trial(), s, 7);
    const ControllerRecord record = planner.run(v, detector, v, v);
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
      : inner_(trial(), quick(FlightMode::offboard).flight.planner, 8),
        delay_(delay),
        slow_steps_(slow_steps) {}
  void start(const abt::sar::VictimPrior& prior, const Eigen::Vector3d& uav,
             std::shared_ptr<const abt::sar::FootprintMap> seen, std::size_t max_steps,
             std::span<const Eigen::Vector2d> sweep, std::stop_token stop) override {
    inner_.start(prior, uav, std::move(seen), max_steps, sweep, std::move(stop));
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
  std::vector<abt::sar::SearchState> belief() const override { return inner_.belief(); }
  const abt::sar::VictimSearchModel& model() const override { return inner_.model(); }

 private:
  AbtPlanner inner_;
  std::chrono::milliseconds delay_;
  int slow_steps_;
};

TEST(OnboardFaults, ALatePlannerIsAnsweredWithAHoverAtTheDeadline) {
  ControllerSettings s = quick(FlightMode::offboard);
  s.step_deadline = std::chrono::milliseconds(50);
  s.flight.planner.step_episodes = 100;
  SimulatedVehicle v = vehicle_for(s, site("L1"), 8);
  FlightController planner(trial(), s,
                         std::make_unique<SlowPlanner>(std::chrono::milliseconds(1500), 2));
  const ControllerRecord record = planner.run(v, v, v, v);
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
  FailingPlanner() : inner_(trial(), quick(FlightMode::offboard).flight.planner, 9) {}
  void start(const abt::sar::VictimPrior& prior, const Eigen::Vector3d& uav,
             std::shared_ptr<const abt::sar::FootprintMap> seen, std::size_t max_steps,
             std::span<const Eigen::Vector2d> sweep, std::stop_token stop) override {
    inner_.start(prior, uav, std::move(seen), max_steps, sweep, std::move(stop));
  }
  abt::sar::Move best_action() const override { return inner_.best_action(); }
  StepResult step(abt::sar::Move, const abt::sar::SearchObservation&,
                  std::span<const abt::sar::SearchChange>, std::chrono::steady_clock::time_point,
                  std::stop_token) override {
    throw std::runtime_error("out of memory in the update");
  }
  double absent_share() const override { return inner_.absent_share(); }
  std::vector<abt::sar::SearchState> belief() const override { return inner_.belief(); }
  const abt::sar::VictimSearchModel& model() const override { return inner_.model(); }

 private:
  AbtPlanner inner_;
};

TEST(OnboardFaults, APlannerThatFailsEndsTheRunHovering) {
  const ControllerSettings s = quick(FlightMode::offboard);
  SimulatedVehicle v = vehicle_for(s, site("L1"), 9);
  FlightController planner(trial(), s, std::make_unique<FailingPlanner>());
  const ControllerRecord record = planner.run(v, v, v, v);
  EXPECT_EQ(record.run.end_reason, "planner failed");
  EXPECT_TRUE(has_fault(record, "planner failed: out of memory in the update"));
  // The last setpoint is the hold where the UAV was.
  const abt::sar::SetpointRecord& last = record.setpoints.back();
  EXPECT_LT((last.sent.head<2>() - record.run.path.back().position.head<2>()).norm(), 1.0);
}

TEST(OnboardFaults, SetpointsStayInsideTheLimitsWhateverThePlannerSays) {
  // The planner plans over a wider area and lower altitudes than the loop's
  // scenario allows, so its setpoints leave the limits; the guard keeps them in.
  abt::sar::Scenario wide = trial();
  for (Eigen::Vector2d& c : wide.area) c = 3.0 * c - 2.0 * wide.area.front();
  wide.settings.z_min = 1.0;
  ControllerSettings s = quick(FlightMode::offboard);
  s.flight.planner.step_episodes = 200;
  SimulatedVehicle v = vehicle_for(s, std::nullopt, 10);
  FlightController planner(trial(), s, std::make_unique<AbtPlanner>(wide, s.flight.planner, 10));
  const ControllerRecord record = planner.run(v, v, v, v);
  std::size_t clamped = 0;
  for (const abt::sar::SetpointRecord& sp : record.setpoints) {
    if (sp.guard == SetpointGuard::Action::clamped) ++clamped;
  }
  EXPECT_GT(clamped, 0U);
  expect_inside_limits(record);
}

}  // namespace
