#include "abt/sar/sim/world.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "abt/errors.hpp"
#include "abt/sar/flight/scenario.hpp"
#include "abt/sar/sim/scenario.hpp"
#include "sar/sar_test_support.hpp"

namespace {

using abt::sar::GnssSettings;
using abt::sar::OccupancyMap;
using abt::sar::SimulatedWorld;
using abt::sar::WindSettings;
using abt::sar::WorldSettings;
using abt::sar::test::error_of;
using Eigen::Vector2d;
using Eigen::Vector3d;

const Vector2d kL1(20.0, 8.0);  // in the open
const Vector2d kL2(9.0, 45.0);  // beside the tree at (12, 44), radius 2.5, 5 m high

/// The trial's sites, built here rather than read from the scenario's world
/// section, so that these tests pin down the world alone.
WorldSettings trial_settings() {
  WorldSettings settings;
  settings.sites = {{"L1", kL1}, {"L2", kL2}};
  settings.look_alikes = {{"car", Vector2d(15.9, 19.25), 2.0}};
  return settings;
}

/// The default scenario's obstacles (the tree and the car), parsed once.
const OccupancyMap& trial_map() {
  static const OccupancyMap map = abt::sar::default_sim_scenario().occupancy;
  return map;
}

/// The sample mean and standard deviation of `values`.
struct Moments {
  double mean = 0.0;
  double sd = 0.0;
};
Moments moments(const std::vector<double>& values) {
  Moments m;
  for (const double v : values) m.mean += v;
  m.mean /= static_cast<double>(values.size());
  for (const double v : values) m.sd += (v - m.mean) * (v - m.mean);
  m.sd = std::sqrt(m.sd / static_cast<double>(values.size() - 1));
  return m;
}

TEST(WorldSettings, DefaultsAreValid) {
  EXPECT_NO_THROW(WorldSettings{}.validate());
  EXPECT_NO_THROW(trial_settings().validate());
}

TEST(WorldSettings, WindErrorsNameTheField) {
  WindSettings wind;
  wind.min_speed = -1.0;
  EXPECT_EQ(error_of([&] { wind.validate("world.wind"); }),
            "world.wind.min_speed: must be finite and non-negative, got -1");
  wind = WindSettings{};
  wind.min_speed = 5.0;
  wind.max_speed = 2.0;
  EXPECT_EQ(error_of([&] { wind.validate("world.wind"); }),
            "world.wind.max_speed: must be at least min_speed (5), got 2");
  wind = WindSettings{};
  wind.correlation_time = 0.0;
  EXPECT_EQ(error_of([&] { wind.validate(); }),
            "wind.correlation_time: must be finite and positive, got 0");
  wind = WindSettings{};
  wind.shake_deg = std::nan("");
  EXPECT_EQ(error_of([&] { wind.validate(); }),
            "wind.shake_deg: must be finite and non-negative, got nan");
}

TEST(WorldSettings, GnssErrorsNameTheField) {
  GnssSettings gnss;
  gnss.vertical_sd = -0.5;
  EXPECT_EQ(error_of([&] { gnss.validate(); }),
            "gnss.vertical_sd: must be finite and non-negative, got -0.5");
  gnss = GnssSettings{};
  gnss.correlation_time = -3.0;
  EXPECT_EQ(error_of([&] { gnss.validate("world.gnss"); }),
            "world.gnss.correlation_time: must be finite and positive, got -3");
}

TEST(WorldSettings, ErrorsNameTheFieldUnderWhere) {
  WorldSettings settings = trial_settings();
  settings.wind.push = -0.1;
  EXPECT_EQ(error_of([&] { settings.validate("trial.yaml: world"); }),
            "trial.yaml: world.wind.push: must be finite and non-negative, got -0.1");

  settings = trial_settings();
  settings.gnss.horizontal_sd = INFINITY;
  EXPECT_EQ(error_of([&] { settings.validate(); }),
            "world.gnss.horizontal_sd: must be finite and non-negative, got inf");

  settings = trial_settings();
  settings.sites[1].name = "L1";
  EXPECT_EQ(error_of([&] { settings.validate(); }),
            "world.sites[1].name: 'L1' is already the name of sites[0]");

  settings = trial_settings();
  settings.sites[0].name.clear();
  EXPECT_EQ(error_of([&] { settings.validate(); }), "world.sites[0].name: must not be empty");

  settings = trial_settings();
  settings.sites[1].position.y() = std::nan("");
  EXPECT_EQ(error_of([&] { settings.validate(); }),
            "world.sites[1].position: must be finite, got (9, nan)");

  settings = trial_settings();
  settings.look_alikes[0].radius = 0.0;
  EXPECT_EQ(error_of([&] { settings.validate(); }),
            "world.look_alikes[0].radius: must be finite and positive, got 0");

  settings = trial_settings();
  settings.victim_width = -0.5;
  EXPECT_EQ(error_of([&] { settings.validate(); }),
            "world.victim_width: must be finite and positive, got -0.5");

  settings = trial_settings();
  settings.match_radius = 0.0;
  EXPECT_EQ(error_of([&] { settings.validate(); }),
            "world.match_radius: must be finite and positive, got 0");
}

TEST(WorldSettings, SiteByName) {
  const WorldSettings settings = trial_settings();
  EXPECT_EQ(settings.site("L2").position, kL2);
  EXPECT_EQ(settings.site("L1").position, kL1);
  EXPECT_EQ(error_of([&] { (void)settings.site("L3"); }),
            "WorldSettings::site: no victim site called 'L3' (known: L1, L2)");
  EXPECT_EQ(error_of([&] { (void)WorldSettings{}.site("L1"); }),
            "WorldSettings::site: no victim site called 'L1' (none are defined)");
}

TEST(WorldSimulation, ConstructorValidates) {
  WorldSettings settings = trial_settings();
  settings.wind.max_speed = -1.0;
  EXPECT_NE(error_of([&] {
              SimulatedWorld(settings, OccupancyMap(), kL1, 1);
            }).find("world.wind.max_speed: must be finite and non-negative, got -1"),
            std::string::npos);
  EXPECT_EQ(error_of([&] {
              SimulatedWorld(trial_settings(), OccupancyMap(), Vector2d(1.0, INFINITY), 1);
            }),
            "SimulatedWorld: victim: must be finite, got (1, inf)");
}

TEST(WorldSimulation, MeanWindIsUniformInTheRange) {
  const WorldSettings settings = trial_settings();
  std::vector<double> winds;
  for (std::uint64_t seed = 0; seed < 2000; ++seed) {
    const SimulatedWorld world(settings, OccupancyMap(), std::nullopt, seed);
    ASSERT_GE(world.mean_wind_speed(), settings.wind.min_speed);
    ASSERT_LE(world.mean_wind_speed(), settings.wind.max_speed);
    winds.push_back(world.mean_wind_speed());
  }
  // Uniform on [a, b]: mean (a + b) / 2, sd (b - a) / sqrt(12). The sample
  // mean of 2000 has a standard error of sd / sqrt(2000) = 0.032 m/s; 4 of them.
  const Moments m = moments(winds);
  const double range = settings.wind.max_speed - settings.wind.min_speed;
  EXPECT_NEAR(m.mean, 0.5 * (settings.wind.min_speed + settings.wind.max_speed), 0.13);
  EXPECT_NEAR(m.sd, range / std::sqrt(12.0), 0.05);
}

TEST(WorldSimulation, SameSeedSameRun) {
  SimulatedWorld a(trial_settings(), OccupancyMap(), kL1, 42);
  SimulatedWorld b(trial_settings(), OccupancyMap(), kL1, 42);
  SimulatedWorld c(trial_settings(), OccupancyMap(), kL1, 43);
  EXPECT_EQ(a.mean_wind_speed(), b.mean_wind_speed());
  EXPECT_NE(a.mean_wind_speed(), c.mean_wind_speed());
  for (int i = 0; i < 50; ++i) {
    a.advance(0.1);
    b.advance(0.1);
    ASSERT_EQ(a.gust(), b.gust());
    ASSERT_EQ(a.gnss_error(), b.gnss_error());
  }
  EXPECT_NEAR(a.time(), 5.0, 1e-12);
}

TEST(WorldSimulation, GustsAreAStationaryOrnsteinUhlenbeckProcess) {
  WorldSettings settings = trial_settings();
  settings.wind.min_speed = settings.wind.max_speed = 4.0;  // gust sd 0.35 * 4 = 1.4 m/s
  SimulatedWorld world(settings, OccupancyMap(), std::nullopt, 7);
  const double sd = settings.wind.gust_fraction * 4.0;
  const double tau = settings.wind.correlation_time;
  // Samples one correlation time apart, each reached in one exact step: the
  // lag-one correlation is e^-1 whatever the step.
  std::vector<double> x;
  std::vector<double> y;
  for (int i = 0; i < 20000; ++i) {
    x.push_back(world.gust().x());
    y.push_back(world.gust().y());
    EXPECT_EQ(world.gust().z(), 0.0);
    world.advance(tau);
  }
  double lag = 0.0;
  const Moments mx = moments(x);
  for (std::size_t i = 0; i + 1 < x.size(); ++i) lag += (x[i] - mx.mean) * (x[i + 1] - mx.mean);
  lag /= static_cast<double>(x.size() - 1) * mx.sd * mx.sd;
  // 20000 samples of an AR(1) sequence with correlation r = e^-1: the mean's
  // standard error is sd sqrt((1 + r) / (1 - r)) / sqrt(20000) = 0.015 m/s,
  // the sd estimate's sqrt((1 + r^2) / (1 - r^2) / (2 * 20000)) = 0.6 % and
  // the correlation's (1 - r^2) / sqrt(20000) = 0.006. About 4 of each.
  EXPECT_NEAR(mx.mean, 0.0, 0.06);
  EXPECT_NEAR(mx.sd, sd, 0.025 * sd);
  EXPECT_NEAR(moments(y).sd, sd, 0.025 * sd);
  EXPECT_NEAR(lag, std::exp(-1.0), 0.025);
}

TEST(WorldSimulation, GnssErrorIsStationaryPerAxis) {
  WorldSettings settings = trial_settings();
  settings.gnss.horizontal_sd = 0.6;
  settings.gnss.vertical_sd = 0.4;
  std::vector<std::vector<double>> axes(3);
  // Independent runs, each read after a long step: independent draws from
  // the stationary law (and the initial draw must be from it too).
  for (std::uint64_t seed = 0; seed < 3000; ++seed) {
    SimulatedWorld world(settings, OccupancyMap(), std::nullopt, seed);
    if (seed % 2 == 0) world.advance(10.0);
    for (int axis = 0; axis < 3; ++axis) axes[axis].push_back(world.gnss_error()[axis]);
  }
  // 3000 draws: the sd's standard error is 1.3 %; 4 of them is 5 %.
  EXPECT_NEAR(moments(axes[0]).sd, 0.6, 0.05 * 0.6);
  EXPECT_NEAR(moments(axes[1]).sd, 0.6, 0.05 * 0.6);
  EXPECT_NEAR(moments(axes[2]).sd, 0.4, 0.05 * 0.4);
  SimulatedWorld world(settings, OccupancyMap(), std::nullopt, 3);
  const Vector3d truth(1.0, 2.0, 16.0);
  EXPECT_EQ(world.reported(truth), truth + world.gnss_error());
}

TEST(WorldSimulation, DisturbanceAndShakeFollowTheGust) {
  SimulatedWorld world(trial_settings(), OccupancyMap(), std::nullopt, 11);
  const WindSettings& wind = world.settings().wind;
  for (int i = 0; i < 20; ++i) {
    world.advance(0.5);
    EXPECT_EQ(world.disturbance(), wind.push * world.gust());
    EXPECT_NEAR(world.shake(), wind.shake_deg * std::numbers::pi / 180.0 * world.gust().norm(),
                1e-15);
    EXPECT_GE(world.shake(), 0.0);
  }
}

TEST(WorldSimulation, CalmWorldHasNoGustOrShake) {
  WorldSettings settings = trial_settings();
  settings.wind.min_speed = settings.wind.max_speed = 0.0;
  SimulatedWorld world(settings, OccupancyMap(), kL1, 5);
  for (int i = 0; i < 10; ++i) {
    world.advance(0.1);
    EXPECT_EQ(world.gust(), Vector3d::Zero());
    EXPECT_EQ(world.shake(), 0.0);
  }
}

TEST(WorldSimulation, AdvanceChecksItsStep) {
  SimulatedWorld world(trial_settings(), OccupancyMap(), kL1, 5);
  const Vector3d gust = world.gust();
  world.advance(0.0);
  EXPECT_EQ(world.gust(), gust);
  EXPECT_EQ(world.time(), 0.0);
  EXPECT_EQ(error_of([&] { world.advance(-0.1); }),
            "SimulatedWorld::advance: dt: must be finite and non-negative, got -0.1");
  EXPECT_EQ(error_of([&] { world.advance(std::nan("")); }),
            "SimulatedWorld::advance: dt: must be finite and non-negative, got nan");
}

TEST(WorldSimulation, VisibilityInTheOpenAndBesideTheTree) {
  const SimulatedWorld open(trial_settings(), trial_map(), kL1, 1);
  EXPECT_EQ(open.victim_visibility({20.0, 8.0, 16.0}), 1.0);
  EXPECT_EQ(open.victim_visibility({23.0, 10.0, 10.0}), 1.0);

  const SimulatedWorld tree(trial_settings(), trial_map(), kL2, 1);
  // Straight above, nothing is in the way.
  EXPECT_EQ(tree.victim_visibility({9.0, 45.0, 16.0}), 1.0);
  // From 2 m east, over the canopy's western side: the rays from the body's
  // eastern third pass through the 5 m canopy (the detector's calibration
  // condition, 10 of 15 points).
  EXPECT_DOUBLE_EQ(tree.victim_visibility({11.0, 45.0, 16.0}), 10.0 / 15.0);
  // From the far side of the tree, nothing.
  EXPECT_EQ(tree.victim_visibility({13.0, 44.0, 16.0}), 0.0);
  // Lower, the rays are flatter and more of them meet the canopy.
  EXPECT_LT(tree.victim_visibility({11.0, 45.0, 10.0}), tree.victim_visibility({11.0, 45.0, 16.0}));

  const SimulatedWorld nobody(trial_settings(), trial_map(), std::nullopt, 1);
  EXPECT_EQ(nobody.victim_visibility({9.0, 45.0, 16.0}), 0.0);
  EXPECT_EQ(error_of([&] {
              (void)tree.victim_visibility({NAN, 45.0, 16.0});
            }),
            "SimulatedWorld::victim_visibility: camera must be finite, got (nan, 45, 16)");
}

TEST(WorldSimulation, VisibilityUsesTheBodySize) {
  // Seen from above the tree's centre, the middle of the body at L2 is
  // hidden; a body long enough (lying along y) reaches past the canopy.
  WorldSettings settings = trial_settings();
  settings.victim_length = 0.2;
  settings.victim_width = 0.2;
  const SimulatedWorld small(settings, trial_map(), kL2, 1);
  settings.victim_length = 6.0;
  const SimulatedWorld tall(settings, trial_map(), kL2, 1);
  const Vector3d camera(12.0, 44.0, 16.0);  // above the tree's centre
  EXPECT_EQ(small.victim_visibility(camera), 0.0);
  EXPECT_GT(tall.victim_visibility(camera), 0.0);
}

TEST(WorldSimulation, CollidesDelegatesToTheMap) {
  const SimulatedWorld world(trial_settings(), trial_map(), kL2, 1);
  EXPECT_TRUE(world.collides({12.0, 44.0, 4.0}, 0.35));   // in the canopy
  EXPECT_TRUE(world.collides({15.9, 19.0, 1.6}, 0.35));   // on the car's roof
  EXPECT_FALSE(world.collides({12.0, 44.0, 6.0}, 0.35));  // above the tree
  EXPECT_FALSE(world.collides({20.0, 8.0, 16.0}, 0.35));
  EXPECT_EQ(world.collides({1.0, 2.0, 3.0}, 0.5), trial_map().collides({1.0, 2.0, 3.0}, 0.5));
}

}  // namespace
