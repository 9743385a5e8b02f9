#include "abt/sar/detector.hpp"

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
#include "abt/sar/scenario.hpp"
#include "abt/sar/world.hpp"
#include "sar_test_support.hpp"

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
  static const OccupancyMap map = abt::sar::default_scenario().occupancy;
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

// ---------------------------------------------------------------- projection

/// The image corners in Footprint's order: back-left, back-right,
/// front-right, front-left (v = 0 is the image's forward edge).
std::array<Vector2d, 4> image_corners(const Camera& camera) {
  const double w = camera.width_px;
  const double h = camera.height_px;
  return {Vector2d(0.0, h), Vector2d(w, h), Vector2d(w, 0.0), Vector2d(0.0, 0.0)};
}

TEST(Projection, NadirImageCornersLandOnTheFootprintCorners) {
  Camera turned = Camera::rgb();
  turned.yaw_deg = 30.0;
  for (const Camera& camera : {Camera::rgb(), Camera::thermal(), turned}) {
    for (const double yaw : {0.0, 0.7, -2.5}) {
      for (const Vector3d& position : {Vector3d(0.0, 0.0, 16.0), Vector3d(12.0, 30.0, 5.25)}) {
        CameraPose pose;
        pose.position = position;
        pose.yaw = yaw;
        const abt::sar::Footprint footprint = abt::sar::project_footprint(camera, position, yaw);
        const std::array<Vector2d, 4> pixels = image_corners(camera);
        for (std::size_t i = 0; i < 4; ++i) {
          const std::optional<Vector2d> ground =
              abt::sar::ground_from_image(camera, pose, pixels[i]);
          ASSERT_TRUE(ground.has_value());
          EXPECT_NEAR((*ground - footprint.corners[i]).norm(), 0.0, 1e-9)
              << camera.name << " yaw " << yaw << " corner " << i;
          // Just inside the corner is in the image, just outside is not.
          const Vector2d centre = footprint.centre();
          const auto inward = abt::sar::project_to_image(
              camera, pose, centre + 0.999 * (footprint.corners[i] - centre));
          ASSERT_TRUE(inward.has_value());
          EXPECT_NEAR((*inward - pixels[i]).norm(), 0.0, 0.001 * camera.width_px);
          EXPECT_FALSE(abt::sar::project_to_image(camera, pose,
                                                  centre + 1.001 * (footprint.corners[i] - centre))
                           .has_value());
        }
        const auto middle = abt::sar::project_to_image(camera, pose, footprint.centre());
        ASSERT_TRUE(middle.has_value());
        EXPECT_NEAR(middle->x(), 0.5 * camera.width_px, 1e-9);
        EXPECT_NEAR(middle->y(), 0.5 * camera.height_px, 1e-9);
      }
    }
  }
}

TEST(Projection, ImageAxesAreTheBodyAxes) {
  const Camera camera = Camera::rgb();
  CameraPose pose = pose_at(0.0, 0.0, 16.0);
  // Right of the UAV is right in the image; forward is up (smaller v).
  EXPECT_GT(abt::sar::project_to_image(camera, pose, {1.0, 0.0})->x(), 320.0);
  EXPECT_LT(abt::sar::project_to_image(camera, pose, {0.0, 1.0})->y(), 240.0);
  // Yawed a quarter turn counter-clockwise the UAV faces west: its right is north.
  pose.yaw = std::numbers::pi / 2.0;
  EXPECT_GT(abt::sar::project_to_image(camera, pose, {0.0, 1.0})->x(), 320.0);
  EXPECT_NEAR(abt::sar::project_to_image(camera, pose, {0.0, 1.0})->y(), 240.0, 1e-9);
}

TEST(Projection, RoundTripsToANanometre) {
  Camera camera = Camera::rgb();
  camera.pitch_deg = 15.0;
  camera.roll_deg = -8.0;
  camera.yaw_deg = 40.0;
  abt::Rng rng(2024);
  for (int i = 0; i < 500; ++i) {
    CameraPose pose;
    pose.position = {abt::uniform_real(rng, -50.0, 50.0), abt::uniform_real(rng, -50.0, 50.0),
                     abt::uniform_real(rng, 2.0, 40.0)};
    pose.yaw = abt::uniform_real(rng, -4.0, 4.0);
    pose.shake_pitch = abt::uniform_real(rng, -3.0, 3.0) * kDeg;
    pose.shake_roll = abt::uniform_real(rng, -3.0, 3.0) * kDeg;
    const Vector2d pixel(abt::uniform_real(rng, 0.0, 640.0), abt::uniform_real(rng, 0.0, 480.0));
    const std::optional<Vector2d> ground = abt::sar::ground_from_image(camera, pose, pixel);
    ASSERT_TRUE(ground.has_value());
    const std::optional<Vector2d> back = abt::sar::project_to_image(camera, pose, *ground);
    ASSERT_TRUE(back.has_value());
    EXPECT_NEAR((*back - pixel).norm(), 0.0, 1e-9) << "pose " << i;
    const std::optional<Vector2d> again = abt::sar::ground_from_image(camera, pose, *back);
    EXPECT_NEAR((*again - *ground).norm(), 0.0, 1e-9) << "pose " << i;
  }
}

TEST(Projection, TiltMatchesTheFootprintAlongTheTilt) {
  // Eqs. footprint-1/2 are exact along the tilt (camera.hpp).
  Camera pitched = Camera::rgb();
  pitched.pitch_deg = 20.0;
  const CameraPose pose = pose_at(0.0, 0.0, 16.0);
  const abt::sar::FootprintExtent along_y = abt::sar::footprint_extent(pitched, 16.0);
  EXPECT_NEAR(abt::sar::ground_from_image(pitched, pose, {320.0, 0.0})->y(), along_y.front, 1e-9);
  EXPECT_NEAR(abt::sar::ground_from_image(pitched, pose, {320.0, 480.0})->y(), along_y.back, 1e-9);
  EXPECT_NEAR(abt::sar::ground_from_image(pitched, pose, {320.0, 0.0})->x(), 0.0, 1e-9);

  Camera rolled = Camera::thermal();
  rolled.roll_deg = 15.0;
  const abt::sar::FootprintExtent along_x = abt::sar::footprint_extent(rolled, 16.0);
  EXPECT_NEAR(abt::sar::ground_from_image(rolled, pose, {640.0, 256.0})->x(), along_x.right, 1e-9);
  EXPECT_NEAR(abt::sar::ground_from_image(rolled, pose, {0.0, 256.0})->x(), along_x.left, 1e-9);
}

TEST(Projection, ShakeTiltsTheBody) {
  // A shake forward looks where a camera pitched as far looks, and to the
  // body's forward whatever the camera's mounting yaw.
  Camera pitched = Camera::rgb();
  pitched.pitch_deg = 2.0;
  CameraPose shaken = pose_at(3.0, 4.0, 16.0);
  shaken.shake_pitch = 2.0 * kDeg;
  const Vector2d centre(320.0, 240.0);
  const Vector2d seen = *abt::sar::ground_from_image(Camera::rgb(), shaken, centre);
  EXPECT_NEAR(
      (seen - *abt::sar::ground_from_image(pitched, pose_at(3.0, 4.0, 16.0), centre)).norm(), 0.0,
      1e-9);
  EXPECT_NEAR(seen.y(), 4.0 + 16.0 * std::tan(2.0 * kDeg), 1e-9);
  Camera turned = Camera::rgb();
  turned.yaw_deg = 90.0;
  EXPECT_NEAR((*abt::sar::ground_from_image(turned, shaken, centre) - seen).norm(), 0.0, 1e-9);
  // A shake to the right looks right.
  CameraPose rolled = pose_at(0.0, 0.0, 10.0);
  rolled.shake_roll = 1.0 * kDeg;
  EXPECT_NEAR(abt::sar::ground_from_image(Camera::rgb(), rolled, centre)->x(),
              10.0 * std::tan(1.0 * kDeg), 1e-9);
}

TEST(Projection, OutsideBehindAndBadInput) {
  const Camera camera = Camera::rgb();
  EXPECT_FALSE(abt::sar::project_to_image(camera, pose_at(0.0, 0.0, 16.0), {4.0, 0.0}));
  EXPECT_FALSE(abt::sar::project_to_image(camera, pose_at(0.0, 0.0, 0.0), {0.0, 0.0}));
  EXPECT_FALSE(abt::sar::project_to_image(camera, pose_at(0.0, 0.0, -1.0), {0.0, 0.0}));
  EXPECT_FALSE(abt::sar::ground_from_image(camera, pose_at(0.0, 0.0, -1.0), {320.0, 240.0}));
  // On a camera pitched well forward, a pixel far off the top edge looks
  // above the horizon.
  Camera pitched = camera;
  pitched.pitch_deg = 60.0;
  EXPECT_TRUE(abt::sar::ground_from_image(pitched, pose_at(0.0, 0.0, 16.0), {320.0, 0.0}));
  EXPECT_FALSE(abt::sar::ground_from_image(pitched, pose_at(0.0, 0.0, 16.0), {320.0, -5000.0}));
  EXPECT_EQ(error_of([&] {
              (void)abt::sar::project_to_image(camera, pose_at(0.0, 0.0, 16.0), {NAN, 0.0});
            }),
            "project_to_image: the ground point must be finite, got (nan, 0)");
  CameraPose bad = pose_at(0.0, 0.0, 16.0);
  bad.yaw = INFINITY;
  EXPECT_EQ(error_of([&] {
              (void)abt::sar::ground_from_image(camera, bad, {1.0, 1.0});
            }),
            "ground_from_image: the camera pose must be finite, got position (0, 0, 16), yaw inf, "
            "shake 0 / 0");
}

// -------------------------------------------------------------- height curve

TEST(HeightCurve, InterpolatesAndClamps) {
  const HeightCurve curve{{{5.0, 1.0}, {10.0, 0.5}, {20.0, 0.0}}};
  EXPECT_EQ(curve(0.0), 1.0);
  EXPECT_EQ(curve(5.0), 1.0);
  EXPECT_DOUBLE_EQ(curve(7.5), 0.75);
  EXPECT_EQ(curve(10.0), 0.5);
  EXPECT_DOUBLE_EQ(curve(12.5), 0.375);
  EXPECT_EQ(curve(20.0), 0.0);
  EXPECT_EQ(curve(100.0), 0.0);
  const HeightCurve single{{{3.0, 0.2}}};
  EXPECT_EQ(single(50.0), 0.2);
  EXPECT_EQ(single(1.0), 0.2);
  EXPECT_EQ(HeightCurve()(10.0), 0.0);
}

// ------------------------------------------------------------------ profiles

TEST(DetectorProfile, ShippedProfiles) {
  const DetectorProfile r = DetectorProfile::builtin("rgb");
  const DetectorProfile t = DetectorProfile::builtin("thermal");
  EXPECT_NO_THROW(r.validate());
  EXPECT_NO_THROW(t.validate());
  EXPECT_EQ(r.name, "rgb-mobilenet-ssd");
  EXPECT_EQ(r.camera, "rgb");
  EXPECT_EQ(t.name, "thermal-tinyyolov2");
  EXPECT_EQ(t.camera, "thermal");
  // 19.51 % = 8/41 and 31.75 % = 20/63: 41 and 63 frames in the paper's 4 s step.
  EXPECT_DOUBLE_EQ(r.frame_rate * 4.0, 41.0);
  EXPECT_DOUBLE_EQ(t.frame_rate * 4.0, 63.0);
  EXPECT_EQ(error_of([] { (void)DetectorProfile::builtin("lidar"); }),
            "DetectorProfile::builtin: unknown detector profile 'lidar' (known: rgb, thermal)");
}

TEST(DetectorProfile, ShippedFilesAreTheBuiltIns) {
  for (const char* name : {"rgb", "thermal"}) {
    const DetectorProfile file = abt::sar::load_detector_profile(std::string(ABT_SAR_SCENARIOS) +
                                                                 "/../detectors/" + name + ".yaml");
    const DetectorProfile builtin = DetectorProfile::builtin(name);
    EXPECT_EQ(file.name, builtin.name);
    EXPECT_EQ(file.detection.points, builtin.detection.points);
    EXPECT_EQ(file.look_alike.points, builtin.look_alike.points);
    EXPECT_EQ(file.frame_rate, builtin.frame_rate);
    EXPECT_EQ(file.spurious_rate, builtin.spurious_rate);
  }
}

TEST(DetectorProfile, ValidationNamesTheField) {
  DetectorProfile p = DetectorProfile::builtin("rgb");
  p.frame_rate = 0.0;
  EXPECT_EQ(error_of([&] { p.validate(); }),
            "detector.frame_rate: must be finite and positive, got 0");
  p = DetectorProfile::builtin("rgb");
  p.detection.points[2].first = 6.0;
  EXPECT_EQ(error_of([&] { p.validate("mission.detector"); }),
            "mission.detector.detection[2]: heights must increase, got 6 after 7");
  p = DetectorProfile::builtin("rgb");
  p.look_alike.points[1].second = 1.5;
  EXPECT_EQ(error_of([&] { p.validate(); }),
            "detector.look_alike[1]: value must be in [0, 1], got 1.5");
  p = DetectorProfile::builtin("rgb");
  p.look_alike.points.clear();
  EXPECT_EQ(error_of([&] { p.validate(); }),
            "detector.look_alike: must have at least one (height, value) point");
  p = DetectorProfile::builtin("rgb");
  p.spurious_rate = -0.1;
  EXPECT_EQ(error_of([&] { p.validate(); }), "detector.spurious_rate: must be in [0, 1], got -0.1");
  p = DetectorProfile::builtin("rgb");
  p.shake_scale_deg = 0.0;
  EXPECT_EQ(error_of([&] { p.validate(); }),
            "detector.shake_scale_deg: must be finite and positive, got 0");
  p = DetectorProfile::builtin("rgb");
  p.score_sd = NAN;
  EXPECT_EQ(error_of([&] { p.validate(); }),
            "detector.score_sd: must be finite and non-negative, got nan");
  p = DetectorProfile::builtin("rgb");
  p.camera.clear();
  EXPECT_EQ(error_of([&] { p.validate(); }), "detector.camera: must not be empty");

  Camera camera = Camera::rgb();
  camera.focal_length_mm = -1.0;
  EXPECT_EQ(error_of([&] { Detector(DetectorProfile::builtin("rgb"), camera); }),
            "detector.camera.focal_length_mm: must be positive, got -1");
  p = DetectorProfile::builtin("rgb");
  p.pixel_noise = -1.0;
  EXPECT_EQ(error_of([&] { Detector(p, Camera::rgb()); }),
            "detector.pixel_noise: must be finite and non-negative, got -1");
}

/// A small valid profile, one key a line, so that the tests below know the
/// line and column of every value.
std::string minimal_profile() {
  return "name: test\n"       // line 1
         "camera: rgb\n"      // line 2
         "frame_rate: 10\n"   // line 3
         "detection:\n"       // line 4
         "  - [5, 0.9]\n"     // line 5
         "  - [16, 0.4]\n"    // line 6
         "look_alike:\n"      // line 7
         "  - [16, 0.01]\n";  // line 8
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  text.replace(text.find(from), from.size(), to);
  return text;
}

std::string parse_error(const std::string& yaml) {
  return error_of([&] { (void)abt::sar::parse_detector_profile(yaml, "test.yaml"); });
}

TEST(DetectorProfile, ParsesAndKeepsDefaults) {
  const DetectorProfile p = abt::sar::parse_detector_profile(minimal_profile(), "test.yaml");
  EXPECT_EQ(p.name, "test");
  EXPECT_EQ(p.frame_rate, 10.0);
  EXPECT_DOUBLE_EQ(p.detection(10.5), 0.65);
  EXPECT_EQ(p.look_alike(3.0), 0.01);
  const DetectorProfile defaults;
  EXPECT_EQ(p.occlusion_exponent, defaults.occlusion_exponent);
  EXPECT_EQ(p.score_threshold, defaults.score_threshold);
}

TEST(DetectorProfile, YamlErrorsNameLineColumnAndKey) {
  EXPECT_EQ(parse_error(minimal_profile() + "spurious_rate: 2\n"),
            "test.yaml:9:16: spurious_rate: must be in [0, 1], got 2");
  EXPECT_EQ(parse_error(replaced(minimal_profile(), "[16, 0.4]", "[4, 0.4]")),
            "test.yaml:6:5: detection[1]: heights must increase, got 4 after 5");
  EXPECT_EQ(parse_error(replaced(minimal_profile(), "frame_rate: 10", "frame_rate: fast")),
            "test.yaml:3:13: frame_rate: must be a number, got 'fast'");
  EXPECT_EQ(parse_error(replaced(minimal_profile(), "[5, 0.9]", "[5, 0.9, 1]")),
            "test.yaml:5:5: detection[0]: must be a [height, value] pair");
  EXPECT_EQ(parse_error(replaced(minimal_profile(), "  - [16, 0.01]\n", "")),
            "test.yaml:1:1: missing key 'look_alike'");
  EXPECT_EQ(parse_error("- a list\n"),
            "test.yaml: a detector profile must be a YAML mapping of keys to values (see "
            "models/sar/detectors/rgb.yaml)");
  const std::string unknown = parse_error(minimal_profile() + "frame_rte: 5\n");
  EXPECT_EQ(unknown.rfind("test.yaml:9:1: frame_rte: unknown key (known here: name, camera,", 0),
            0u)
      << unknown;
  const std::string syntax = parse_error("name: [unclosed\ncamera: rgb\n");
  // yaml-cpp's own words follow; the place is where it gave up (line 2).
  EXPECT_EQ(syntax.rfind("test.yaml:2:", 0), 0u) << syntax;
  EXPECT_NE(syntax.find(": not valid YAML: "), std::string::npos) << syntax;
}

class DetectorProfileFiles : public abt::sar::test::ScratchDirectory {};

TEST_F(DetectorProfileFiles, FileErrorsNameThePath) {
  const auto path = write("bad.yaml", replaced(minimal_profile(), "camera: rgb", "camera: [rgb]"));
  EXPECT_EQ(error_of([&] { (void)abt::sar::load_detector_profile(path); }),
            path.string() + ":2:9: camera: must be a text value");
  const auto missing = dir_ / "none.yaml";
  EXPECT_EQ(error_of([&] { (void)abt::sar::load_detector_profile(missing); }),
            missing.string() + ": cannot open the detector profile");
  const auto good = write("good.yaml", minimal_profile());
  EXPECT_EQ(abt::sar::load_detector_profile(good).name, "test");
}

// ---------------------------------------------------------------- mechanisms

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
