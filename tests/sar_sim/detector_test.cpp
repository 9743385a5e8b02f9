#include "abt/sar/sim/detector.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "abt/errors.hpp"
#include "abt/random.hpp"
#include "abt/sar/camera.hpp"
#include "abt/sar/flight/scenario.hpp"
#include "abt/sar/image.hpp"
#include "abt/sar/sim/scenario.hpp"
#include "abt/sar/sim/world.hpp"
#include "sar/sar_test_support.hpp"

namespace {

using abt::sar::Camera;
using abt::sar::CameraPose;
using abt::sar::Detection;
using abt::sar::Detector;
using abt::sar::DetectorProfile;
using abt::sar::Frame;
using abt::sar::HeightCurve;
using abt::sar::OccupancyMap;
using abt::sar::SimulatedWorld;
using abt::sar::WorldSettings;
using abt::sar::test::error_of;
using abt::sar::test::kDeg;
using Eigen::Vector2d;
using Eigen::Vector3d;

const Vector2d kL1(20.0, 8.0);     // in the open
const Vector2d kL2(9.0, 45.0);     // beside the tree at (12, 44), radius 2.5, 5 m high
const Vector2d kCar(15.9, 19.25);  // the centre of the car (x 15..16.8, y 17..21.5)

/// The trial's world with calm air (no gusts, so no shake), built here rather
/// than read from the scenario's world section.
WorldSettings calm_settings() {
  WorldSettings settings;
  settings.sites = {{"L1", kL1}, {"L2", kL2}};
  settings.look_alikes = {{"car", kCar, 2.0}};
  settings.wind.min_speed = 0.0;
  settings.wind.max_speed = 0.0;
  return settings;
}

/// The default scenario's obstacles (the tree and the car), parsed once.
const OccupancyMap& trial_map() {
  static const OccupancyMap map = abt::sar::default_sim_scenario().occupancy;
  return map;
}

SimulatedWorld calm_world(std::optional<Vector2d> victim, std::uint64_t seed) {
  return SimulatedWorld(calm_settings(), trial_map(), victim, seed);
}

CameraPose pose_at(double x, double y, double z) {
  CameraPose pose;
  pose.position = {x, y, z};
  return pose;
}

Detector rgb() { return Detector(DetectorProfile::builtin("rgb"), Camera::rgb()); }
Detector thermal() { return Detector(DetectorProfile::builtin("thermal"), Camera::thermal()); }

/// The paper's measured confidence (Eq. det-conf) averaged over `steps`
/// steps of `frames` frames from a fixed pose: the share of frames with any
/// detection, the world advancing one frame period between frames.
double mean_share(const Detector& detector, SimulatedWorld& world, const CameraPose& pose,
                  int frames, int steps) {
  int positive = 0;
  for (int i = 0; i < frames * steps; ++i) {
    if (!detector.frame(pose, world).detections.empty()) ++positive;
    world.advance(1.0 / detector.profile().frame_rate);
  }
  return static_cast<double>(positive) / (frames * steps);
}

/// Four standard errors of a share of n independent frames positive with
/// probability p: a correct detector fails the check about once in 16000.
double four_sigma(double p, int n) { return 4.0 * std::sqrt(p * (1.0 - p) / n); }

TEST(Detector, DetectionFallsWithHeight) {
  const Detector detector = rgb();
  const SimulatedWorld world = calm_world(kL1, 1);
  double previous = 1.0;
  for (const double z : {7.0, 10.0, 12.0, 14.0, 16.0, 20.0, 24.0}) {
    const double p = detector.detection_probability(pose_at(kL1.x(), kL1.y(), z), world);
    EXPECT_LT(p, previous) << "at " << z << " m";
    previous = p;
  }
}

TEST(Detector, OcclusionBesideTheTree) {
  const Detector detector = rgb();
  const SimulatedWorld open = calm_world(kL1, 1);
  const SimulatedWorld tree = calm_world(kL2, 1);
  // The same view of each, from 2 m east at 16 m.
  const double p_open = detector.detection_probability(pose_at(22.0, 8.0, 16.0), open);
  const double p_tree = detector.detection_probability(pose_at(11.0, 45.0, 16.0), tree);
  EXPECT_DOUBLE_EQ(p_open, detector.profile().detection(16.0));
  EXPECT_NEAR(p_tree, p_open * std::pow(2.0 / 3.0, 1.5), 1e-12);
  // Straight above the victim the tree is not in the way; over the tree it
  // hides the whole body.
  EXPECT_DOUBLE_EQ(detector.detection_probability(pose_at(9.0, 45.0, 16.0), tree), p_open);
  EXPECT_EQ(detector.detection_probability(pose_at(12.0, 44.0, 16.0), tree), 0.0);
}

TEST(Detector, ShakeDegradesDetection) {
  const Detector detector = rgb();
  const SimulatedWorld world = calm_world(kL1, 1);
  const double calm = detector.detection_probability(pose_at(20.0, 8.0, 10.0), world);
  double previous = calm;
  for (const double degrees : {0.5, 1.0, 2.0, 3.0}) {
    CameraPose pose = pose_at(20.0, 8.0, 10.0);
    // The shake angle is the size of the tilt, whichever way it leans.
    pose.shake_pitch = degrees * kDeg * 0.6;
    pose.shake_roll = -degrees * kDeg * 0.8;
    const double p = detector.detection_probability(pose, world);
    const double blur = degrees / detector.profile().shake_scale_deg;
    EXPECT_NEAR(p, calm * std::exp(-blur * blur), 1e-12) << degrees << " deg";
    EXPECT_LT(p, previous);
    previous = p;
  }
}

TEST(Detector, NoVictimDetectionOutsideTheImage) {
  const Detector detector = rgb();
  SimulatedWorld world = calm_world(kL1, 3);
  // 4 m east of the victim at 16 m: outside the 3.5 m half-width.
  const CameraPose beside = pose_at(24.0, 8.0, 16.0);
  EXPECT_EQ(detector.detection_probability(beside, world), 0.0);
  for (int i = 0; i < 2000; ++i) {
    for (const Detection& d : detector.frame(beside, world).detections) {
      ASSERT_NE(d.source, Detection::Source::victim);
    }
  }
  const SimulatedWorld nobody = calm_world(std::nullopt, 3);
  EXPECT_EQ(detector.detection_probability(pose_at(20.0, 8.0, 10.0), nobody), 0.0);
}

TEST(Detector, VictimDetectionsSitOnTheVictim) {
  const Detector detector = rgb();
  SimulatedWorld world = calm_world(kL1, 4);
  const CameraPose pose = pose_at(21.0, 7.0, 10.0);
  const Vector2d truth = *abt::sar::project_to_image(detector.camera(), pose, kL1);
  Vector2d sum = Vector2d::Zero();
  int n = 0;
  for (int i = 0; i < 2000; ++i) {
    for (const Detection& d : detector.frame(pose, world).detections) {
      if (d.source != Detection::Source::victim) continue;
      EXPECT_GE(d.score, detector.profile().score_threshold);
      EXPECT_LE(d.score, 1.0);
      sum += d.pixel;
      ++n;
    }
  }
  // 1800 detections with 4 px noise per axis: the mean's standard error is
  // 0.1 px; 0.5 px is 5 of them.
  ASSERT_GT(n, 1500);
  EXPECT_NEAR((sum / n - truth).norm(), 0.0, 0.5);
}

TEST(Detector, LookAlikesOnlyWithTheCarInView) {
  DetectorProfile eager = DetectorProfile::builtin("rgb");
  eager.look_alike.points = {{16.0, 0.5}};
  eager.spurious_rate = 0.0;
  const Detector detector(eager, Camera::rgb());
  SimulatedWorld world = calm_world(std::nullopt, 5);
  const CameraPose over_car = pose_at(kCar.x(), kCar.y(), 16.0);
  int seen = 0;
  for (int i = 0; i < 400; ++i) {
    for (const Detection& d : detector.frame(over_car, world).detections) {
      ASSERT_EQ(d.source, Detection::Source::look_alike);
      // The box centre is a point of the car's disc, seen through the camera.
      const Vector2d ground = *abt::sar::ground_from_image(detector.camera(), over_car, d.pixel);
      EXPECT_LE((ground - kCar).norm(), 2.0 + 1e-9);
      EXPECT_GE(d.score, eager.score_threshold);
      ++seen;
    }
  }
  EXPECT_NEAR(seen, 200, 40);  // Binomial(400, 0.5): sd 10
  const CameraPose away = pose_at(kCar.x() + 6.0, kCar.y(), 16.0);
  for (int i = 0; i < 400; ++i) ASSERT_TRUE(detector.frame(away, world).detections.empty());
}

TEST(Detector, SpuriousDetectionsAnywhere) {
  DetectorProfile noisy = DetectorProfile::builtin("thermal");
  noisy.spurious_rate = 0.25;
  const Detector detector(noisy, Camera::thermal());
  SimulatedWorld world = calm_world(std::nullopt, 6);
  int seen = 0;
  for (int i = 0; i < 1600; ++i) {
    for (const Detection& d : detector.frame(pose_at(0.0, 60.0, 16.0), world).detections) {
      ASSERT_EQ(d.source, Detection::Source::spurious);
      EXPECT_TRUE(d.pixel.x() >= 0.0 && d.pixel.x() <= 640.0 && d.pixel.y() >= 0.0 &&
                  d.pixel.y() <= 512.0);
      ++seen;
    }
  }
  EXPECT_NEAR(seen, 400, 70);  // Binomial(1600, 0.25): sd 17
}

TEST(Detector, FramesAreReproducibleFromASeed) {
  const Detector detector = rgb();
  SimulatedWorld a = calm_world(kL2, 99);
  SimulatedWorld b = calm_world(kL2, 99);
  SimulatedWorld c = calm_world(kL2, 100);
  const CameraPose pose = pose_at(10.0, 45.0, 12.0);
  bool differs = false;
  for (int i = 0; i < 200; ++i) {
    const Frame fa = detector.frame(pose, a);
    const Frame fb = detector.frame(pose, b);
    const Frame fc = detector.frame(pose, c);
    EXPECT_EQ(fa.time, a.time());
    ASSERT_EQ(fa.detections.size(), fb.detections.size());
    for (std::size_t k = 0; k < fa.detections.size(); ++k) {
      EXPECT_EQ(fa.detections[k].pixel, fb.detections[k].pixel);
      EXPECT_EQ(fa.detections[k].score, fb.detections[k].score);
      EXPECT_EQ(fa.detections[k].source, fb.detections[k].source);
    }
    differs = differs || fa.detections.size() != fc.detections.size() ||
              (!fa.detections.empty() && fa.detections[0].pixel != fc.detections[0].pixel);
    a.advance(0.1);
    b.advance(0.1);
    c.advance(0.1);
  }
  EXPECT_TRUE(differs);
}

// ------------------------------------------------------------- construction

TEST(Detector, RefusesABadProfileOrCamera) {
  Camera camera = Camera::rgb();
  camera.focal_length_mm = -1.0;
  EXPECT_EQ(error_of([&] { Detector(DetectorProfile::builtin("rgb"), camera); }),
            "detector.camera.focal_length_mm: must be positive, got -1");
  DetectorProfile p = DetectorProfile::builtin("rgb");
  p.pixel_noise = -1.0;
  EXPECT_EQ(error_of([&] { Detector(p, Camera::rgb()); }),
            "detector.pixel_noise: must be finite and non-negative, got -1");
}

// ------------------------------------------------------- the paper's figures

TEST(Detector, RgbReproducesTheInitialDetectionAtL2) {
  // Fig. rgb_confidence (a): 19.51 % = 8/41 at 16 m, the victim at L2 partly
  // hidden by the tree, seen from 2 m east (10 of 15 body points in view).
  const Detector detector = rgb();
  SimulatedWorld world = calm_world(kL2, 2022);
  const CameraPose pose = pose_at(11.0, 45.0, 16.0);
  EXPECT_NEAR(detector.detection_probability(pose, world), 8.0 / 41.0, 5e-4);
  // 200 steps of 41 frames: 8200 independent frames (calm air), a standard
  // error of 0.0044; the spurious rate adds 2e-5, far inside the tolerance.
  EXPECT_NEAR(mean_share(detector, world, pose, 41, 200), 8.0 / 41.0,
              four_sigma(8.0 / 41.0, 41 * 200));
}

TEST(Detector, RgbReproducesTheConfirmationAtTenMetres) {
  // Fig. rgb_confidence (b): 90.0 % = 36/40 at 10 m with a clear view.
  const Detector detector = rgb();
  SimulatedWorld world = calm_world(kL1, 2023);
  const CameraPose pose = pose_at(kL1.x(), kL1.y(), 10.0);
  EXPECT_NEAR(detector.detection_probability(pose, world), 0.90, 1e-12);
  EXPECT_NEAR(mean_share(detector, world, pose, 40, 200), 0.90, four_sigma(0.90, 40 * 200));
}

TEST(Detector, ThermalReproducesThePaperConfidence) {
  // Fig. thermal_confidence: 31.75 % = 20/63 at 16 m, 83.33 % = 50/60 at 10 m.
  const Detector detector = thermal();
  SimulatedWorld world = calm_world(kL1, 2021);
  const CameraPose high = pose_at(kL1.x(), kL1.y(), 16.0);
  const CameraPose low = pose_at(kL1.x(), kL1.y(), 10.0);
  EXPECT_NEAR(detector.detection_probability(high, world), 20.0 / 63.0, 5e-4);
  EXPECT_NEAR(detector.detection_probability(low, world), 5.0 / 6.0, 5e-4);
  EXPECT_NEAR(mean_share(detector, world, high, 63, 200), 20.0 / 63.0,
              four_sigma(20.0 / 63.0, 63 * 200));
  EXPECT_NEAR(mean_share(detector, world, low, 60, 200), 5.0 / 6.0,
              four_sigma(5.0 / 6.0, 60 * 200));
}

TEST(Detector, CarRatesMatchThePaperOutcomes) {
  // Mission mode (16 m, 2 m/s, one or two passes of about 26 frames over the
  // car) recorded a false victim in 1 of 5 surveys; the planner modes, which
  // need 35 of a step's 41 frames positive, never confirmed the car.
  const DetectorProfile r = DetectorProfile::builtin("rgb");
  const double q = r.look_alike(16.0);
  EXPECT_LE(1.0 - std::pow(1.0 - q, 26.0), 0.2);
  EXPECT_GE(1.0 - std::pow(1.0 - q, 52.0), 0.2);
  EXPECT_LT(41.0 * q, 1.0);  // not one positive frame a step, on average
  EXPECT_LT(r.look_alike(10.0), q);
  EXPECT_LT(r.look_alike(6.0), r.look_alike(10.0) + 1e-12);
  // The thermal camera sees a cold car.
  EXPECT_LT(DetectorProfile::builtin("thermal").look_alike(16.0), q / 5.0);

  // The simulated rate over the car at 16 m is the profile's.
  const Detector detector = rgb();
  SimulatedWorld world = calm_world(std::nullopt, 7);
  const CameraPose over_car = pose_at(kCar.x(), kCar.y(), 16.0);
  int car = 0;
  const int frames = 20000;
  for (int i = 0; i < frames; ++i) {
    for (const Detection& d : detector.frame(over_car, world).detections) {
      if (d.source == Detection::Source::look_alike) ++car;
    }
  }
  EXPECT_NEAR(static_cast<double>(car) / frames, q, four_sigma(q, frames));
}

}  // namespace
