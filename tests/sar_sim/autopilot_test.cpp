#include "abt/sar/sim/autopilot.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "abt/sar/flight/lawnmower.hpp"
#include "abt/sar/flight/scenario.hpp"
#include "sar/sar_test_support.hpp"

namespace {

using abt::sar::Autopilot;
using abt::sar::AutopilotSettings;
using abt::sar::test::error_of;
using Eigen::Vector3d;

constexpr double kDt = 0.1;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// Advances until finished() or `limit` seconds; returns the time taken
/// (the limit when it never finished).
double fly_until_finished(Autopilot& autopilot, double limit) {
  double time = 0.0;
  while (!autopilot.finished() && time < limit) {
    autopilot.advance(kDt);
    time += kDt;
  }
  return time;
}

/// A short mission with turns, a climb and a descent.
std::vector<Vector3d> square_mission() {
  return {{10.0, 0.0, 16.0}, {10.0, 10.0, 16.0}, {0.0, 10.0, 20.0}, {0.0, 0.0, 16.0}};
}

TEST(Autopilot, StartsHoldingWhereItIs) {
  const Autopilot autopilot(AutopilotSettings{}, {1.0, 2.0, 16.0});
  EXPECT_FALSE(autopilot.in_mission());
  EXPECT_TRUE(autopilot.finished());
  EXPECT_EQ(autopilot.target(), Vector3d(1.0, 2.0, 16.0));
  EXPECT_EQ(autopilot.velocity(), Vector3d::Zero());
  EXPECT_EQ(autopilot.distance_flown(), 0.0);
}

TEST(Autopilot, ReachesASetpointAndHoldsIt) {
  Autopilot autopilot(AutopilotSettings{}, {0.0, 0.0, 16.0});
  const Vector3d setpoint(10.0, 5.0, 14.0);
  autopilot.hold(setpoint);
  EXPECT_FALSE(autopilot.finished());
  EXPECT_EQ(autopilot.target(), setpoint);

  // 11.35 m at 2 m/s, plus a second to speed up and one to stop.
  const double time = fly_until_finished(autopilot, 60.0);
  EXPECT_LT(time, 9.0);
  EXPECT_TRUE(autopilot.finished());

  // It settles on the setpoint and stays there, not circling it.
  for (int i = 0; i < 50; ++i) autopilot.advance(kDt);
  EXPECT_LT((autopilot.position() - setpoint).norm(), 1e-6);
  for (int i = 0; i < 100; ++i) {
    autopilot.advance(kDt);
    EXPECT_LT((autopilot.position() - setpoint).norm(), 1e-6) << "step " << i;
  }
  EXPECT_LT(autopilot.velocity().norm(), 1e-6);
}

TEST(Autopilot, BrakesToStopOnAFinalTargetWithoutOvershoot) {
  Autopilot autopilot(AutopilotSettings{}, {0.0, 0.0, 16.0});
  autopilot.hold({20.0, 0.0, 16.0});
  double furthest = 0.0;
  for (int i = 0; i < 300; ++i) {
    autopilot.advance(kDt);
    furthest = std::max(furthest, autopilot.position().x());
  }
  EXPECT_LE(furthest, 20.0 + 1e-9);
  EXPECT_NEAR(autopilot.position().x(), 20.0, 1e-6);
  EXPECT_NEAR(autopilot.distance_flown(), 20.0, 1e-6);
}

TEST(Autopilot, KeepsWithinItsSpeedAccelerationAndClimbLimits) {
  AutopilotSettings settings;
  settings.speed = 3.0;
  settings.acceleration = 1.5;
  settings.climb_speed = 0.5;
  Autopilot autopilot(settings, {0.0, 0.0, 16.0});
  autopilot.follow(square_mission());
  Vector3d before = autopilot.velocity();
  double top_speed = 0.0;
  double time = 0.0;
  while (!autopilot.finished() && time < 200.0) {
    autopilot.advance(kDt);
    time += kDt;
    const Vector3d v = autopilot.velocity();
    top_speed = std::max(top_speed, v.head<2>().norm());
    EXPECT_LE(v.head<2>().norm(), settings.speed + 1e-9) << "at " << time << " s";
    EXPECT_LE((v - before).head<2>().norm(), settings.acceleration * kDt + 1e-9)
        << "at " << time << " s";
    EXPECT_LE(std::abs(v.z()), settings.climb_speed + 1e-9) << "at " << time << " s";
    before = v;
  }
  EXPECT_TRUE(autopilot.finished());
  // The 10 m legs are long enough to reach the cruise speed.
  EXPECT_GT(top_speed, 0.99 * settings.speed);
}

TEST(Autopilot, MissionPassesEachWaypointInOrderAndHoldsTheLast) {
  const AutopilotSettings settings;
  Autopilot autopilot(settings, {0.0, 0.0, 16.0});
  const std::vector<Vector3d> mission = square_mission();
  autopilot.follow(mission);
  EXPECT_TRUE(autopilot.in_mission());
  EXPECT_EQ(autopilot.next_waypoint(), 0U);
  EXPECT_EQ(autopilot.target(), mission[0]);

  std::vector<double> closest(mission.size(), std::numeric_limits<double>::infinity());
  std::size_t next = 0;
  double time = 0.0;
  while (!autopilot.finished() && time < 200.0) {
    autopilot.advance(kDt);
    time += kDt;
    EXPECT_GE(autopilot.next_waypoint(), next) << "the mission went backwards";
    next = autopilot.next_waypoint();
    for (std::size_t i = 0; i < mission.size(); ++i) {
      closest[i] = std::min(closest[i], (autopilot.position() - mission[i]).norm());
    }
  }
  ASSERT_TRUE(autopilot.finished());
  EXPECT_EQ(autopilot.next_waypoint(), mission.size());
  for (std::size_t i = 0; i < mission.size(); ++i) {
    EXPECT_LE(closest[i], settings.acceptance_radius) << "waypoint " << i;
  }
  // Intermediate waypoints are passed, not stopped at: each of the three
  // corners is cut, by at most twice the acceptance radius, so the path is
  // shorter than the 41.54 m polyline.
  EXPECT_LT(autopilot.distance_flown(), 41.54);
  EXPECT_GT(autopilot.distance_flown(), 41.54 - 3.0 * 2.0 * settings.acceptance_radius);

  // Done: it holds on the last waypoint.
  EXPECT_EQ(autopilot.target(), mission.back());
  for (int i = 0; i < 100; ++i) autopilot.advance(kDt);
  EXPECT_LT((autopilot.position() - mission.back()).norm(), 1e-6);
  EXPECT_TRUE(autopilot.finished());
}

TEST(Autopilot, ResumesAMissionFromAnIndex) {
  Autopilot autopilot(AutopilotSettings{}, {5.0, 5.0, 16.0});
  const std::vector<Vector3d> mission = square_mission();
  autopilot.follow(mission, 2);
  EXPECT_EQ(autopilot.next_waypoint(), 2U);
  EXPECT_EQ(autopilot.target(), mission[2]);
  // From (5, 5) straight to waypoint 2 and on to 3 (8.1 m + 10.8 m), never
  // out to waypoints 0 and 1.
  double closest_skipped = std::numeric_limits<double>::infinity();
  double time = 0.0;
  while (!autopilot.finished() && time < 100.0) {
    autopilot.advance(kDt);
    time += kDt;
    closest_skipped = std::min({closest_skipped, (autopilot.position() - mission[0]).norm(),
                                (autopilot.position() - mission[1]).norm()});
  }
  EXPECT_TRUE(autopilot.finished());
  EXPECT_EQ(autopilot.next_waypoint(), mission.size());
  EXPECT_GT(closest_skipped, 5.0);
  EXPECT_LT(autopilot.distance_flown(), 8.2 + 10.8);
}

TEST(Autopilot, HoldSuspendsTheMissionAndFollowResumesIt) {
  Autopilot autopilot(AutopilotSettings{}, {0.0, 0.0, 16.0});
  const std::vector<Vector3d> mission = square_mission();
  autopilot.follow(mission);
  while (autopilot.next_waypoint() < 2) autopilot.advance(kDt);

  const Vector3d inspect(8.0, 8.0, 10.0);
  autopilot.hold(inspect);
  EXPECT_FALSE(autopilot.in_mission());
  EXPECT_EQ(autopilot.target(), inspect);
  EXPECT_EQ(autopilot.next_waypoint(), 2U);  // kept for resuming
  ASSERT_LT(fly_until_finished(autopilot, 60.0), 60.0);
  EXPECT_LE((autopilot.position() - inspect).norm(), AutopilotSettings{}.acceptance_radius);

  autopilot.follow(mission, autopilot.next_waypoint());
  EXPECT_TRUE(autopilot.in_mission());
  EXPECT_EQ(autopilot.target(), mission[2]);
  ASSERT_LT(fly_until_finished(autopilot, 100.0), 100.0);
  EXPECT_EQ(autopilot.next_waypoint(), mission.size());
}

TEST(Autopilot, FollowPassesAWaypointItAlreadyStandsOn) {
  const std::vector<Vector3d> mission = square_mission();
  Autopilot autopilot(AutopilotSettings{}, mission[0]);
  autopilot.follow(mission);
  EXPECT_EQ(autopilot.next_waypoint(), 1U);

  Autopilot at_end(AutopilotSettings{}, mission.back());
  at_end.follow({mission.back()});
  EXPECT_TRUE(at_end.finished());
}

TEST(Autopilot, AGustPushesItAwayAndTheControllerBringsItBack) {
  const AutopilotSettings settings;
  const Vector3d setpoint(0.0, 0.0, 16.0);
  Autopilot autopilot(settings, setpoint);
  autopilot.hold(setpoint);
  const Vector3d gust(3.0, -1.0, 0.0);
  for (int i = 0; i < 20; ++i) autopilot.advance(kDt, gust);
  // The gust outruns the 2 m/s the controller may fly against it.
  const double pushed = (autopilot.position() - setpoint).norm();
  EXPECT_GT(pushed, 1.0);
  EXPECT_FALSE(autopilot.finished());
  EXPECT_GT(autopilot.distance_flown(), pushed - 1e-9);

  const double time = fly_until_finished(autopilot, 60.0);
  EXPECT_LT(time, 10.0);
  for (int i = 0; i < 100; ++i) autopilot.advance(kDt);
  EXPECT_LT((autopilot.position() - setpoint).norm(), 1e-6);
}

TEST(Autopilot, ASteadyWindLeavesTheOffsetAtWhichTheBrakingLawMatchesIt) {
  // In a wind w the controller settles where it commands -w: where its
  // braking speed sqrt((a dt / 2)^2 + 2 a d) - a dt / 2 is |w|, d = w (w +
  // a dt) / (2 a) downwind (0.3 m for 1 m/s, 2 m/s^2 and steps of 0.1 s).
  const AutopilotSettings settings;
  const Vector3d setpoint(0.0, 0.0, 16.0);
  Autopilot autopilot(settings, setpoint);
  const Vector3d wind(0.0, 1.0, 0.0);
  for (int i = 0; i < 600; ++i) autopilot.advance(kDt, wind);
  const Vector3d offset = autopilot.position() - setpoint;
  const double a = settings.acceleration;
  EXPECT_NEAR(offset.y(), 1.0 * (1.0 + a * kDt) / (2.0 * a), 1e-6);
  EXPECT_NEAR(offset.x(), 0.0, 1e-9);
  EXPECT_TRUE(autopilot.finished());
}

TEST(Autopilot, FliesThePaperSurveyAtTwoMetresASecondInThePapersMissionTime) {
  // The paper's mission mode took 169.67 s; with the autopilot's defaults
  // (2 m/s^2, 1 m acceptance) the point mass flies it in 167.0 s.
  const abt::sar::Scenario paper = abt::sar::default_scenario();
  const std::vector<Vector3d> waypoints =
      abt::sar::lawnmower(paper.area, abt::sar::Camera::rgb(), {}, paper.start.head<2>());
  AutopilotSettings settings;
  settings.speed = 2.0;
  Autopilot autopilot(settings, waypoints.front());
  autopilot.follow(waypoints);
  constexpr double kStep = 0.1;
  double time = 0.0;
  while (!autopilot.finished() && time < 400.0) {
    autopilot.advance(kStep);
    time += kStep;
  }
  ASSERT_TRUE(autopilot.finished());
  EXPECT_NEAR(time, 169.67, 0.05 * 169.67);
  EXPECT_NEAR(time, 167.0, 0.5);
}

TEST(Autopilot, SettingsAreValidatedByName) {
  const auto invalid = [](double AutopilotSettings::*field, double value) {
    AutopilotSettings settings;
    settings.*field = value;
    return error_of([&] { settings.validate(); });
  };
  EXPECT_EQ(invalid(&AutopilotSettings::speed, -1.0), "autopilot.speed: must be positive, got -1");
  EXPECT_EQ(invalid(&AutopilotSettings::acceleration, 0.0),
            "autopilot.acceleration: must be positive, got 0");
  EXPECT_EQ(invalid(&AutopilotSettings::acceptance_radius, kNan),
            "autopilot.acceptance_radius: must be finite, got nan");
  EXPECT_EQ(invalid(&AutopilotSettings::climb_speed, std::numeric_limits<double>::infinity()),
            "autopilot.climb_speed: must be finite, got inf");

  AutopilotSettings settings;
  settings.speed = -2.0;
  EXPECT_EQ(error_of([&] { settings.validate("mission.autopilot"); }),
            "mission.autopilot.speed: must be positive, got -2");
  EXPECT_EQ(error_of([&] { Autopilot autopilot(settings, Vector3d::Zero()); }),
            "autopilot.speed: must be positive, got -2");
  EXPECT_NO_THROW(AutopilotSettings{}.validate());
}

TEST(Autopilot, BadCallsAreRejected) {
  const std::string position = error_of([] {
    Autopilot autopilot(AutopilotSettings{}, {0.0, kNan, 16.0});
  });
  EXPECT_TRUE(contains(position, "initial position must be finite, got (0, nan, 16)")) << position;

  Autopilot autopilot(AutopilotSettings{}, {0.0, 0.0, 16.0});
  const std::string dt = error_of([&] { autopilot.advance(0.0); });
  EXPECT_TRUE(contains(dt, "abt::sar::Autopilot::advance.dt: must be positive, got 0")) << dt;
  EXPECT_TRUE(contains(error_of([&] { autopilot.advance(-0.1); }), "got -0.1"));
  EXPECT_TRUE(contains(error_of([&] { autopilot.advance(kNan); }), "must be finite, got nan"));
  const std::string wind = error_of([&] { autopilot.advance(kDt, {kNan, 0.0, 0.0}); });
  EXPECT_TRUE(contains(wind, "disturbance must be finite")) << wind;

  const std::string empty = error_of([&] { autopilot.follow({}); });
  EXPECT_TRUE(contains(empty, "abt::sar::Autopilot::follow: no waypoints")) << empty;
  const std::string index = error_of([&] { autopilot.follow(square_mission(), 4); });
  EXPECT_TRUE(contains(index, "index 4 is past the last of 4 waypoints")) << index;
  const std::string waypoint = error_of([&] {
    autopilot.follow({{1.0, 1.0, 16.0}, {kNan, 0.0, 16.0}});
  });
  EXPECT_TRUE(contains(waypoint, "waypoint 1 must be finite, got (nan, 0, 16)")) << waypoint;
  const std::string setpoint = error_of([&] { autopilot.hold({0.0, 0.0, kNan}); });
  EXPECT_TRUE(contains(setpoint, "abt::sar::Autopilot::hold: the setpoint must be finite"))
      << setpoint;

  // A rejected call leaves the autopilot as it was.
  EXPECT_FALSE(autopilot.in_mission());
  EXPECT_EQ(autopilot.target(), Vector3d(0.0, 0.0, 16.0));
}

}  // namespace
