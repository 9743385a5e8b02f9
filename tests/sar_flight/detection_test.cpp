#include "abt/sar/flight/detection.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "abt/errors.hpp"
#include "sar/sar_test_support.hpp"

namespace {

using abt::sar::DetectorProfile;
using abt::sar::test::error_of;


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
    const DetectorProfile file = abt::sar::load_detector_profile(std::string(ABT_SAR_FLIGHT_DIR) +
                                                                 "/detectors/" + name + ".yaml");
    const DetectorProfile builtin = DetectorProfile::builtin(name);
    EXPECT_EQ(file.name, builtin.name);
    EXPECT_EQ(file.detection.points, builtin.detection.points);
    EXPECT_EQ(file.look_alike.points, builtin.look_alike.points);
    EXPECT_EQ(file.frame_rate, builtin.frame_rate);
    EXPECT_EQ(file.spurious_rate, builtin.spurious_rate);
    EXPECT_EQ(file.confirmation_threshold, builtin.confirmation_threshold);
    EXPECT_EQ(file.miss_probability, builtin.miss_probability);
    EXPECT_EQ(file.planner_confidence.points, builtin.planner_confidence.points);
  }
}

TEST(DetectorProfile, ShippedConfirmationThresholdsFollowTheirRule) {
  // The profiles' rule: what the detector gives over a victim in full view
  // at its best height, in the trials' strongest wind (24 km/h: a frame
  // keeps 70 % of its chance with the RGB shake scale, 56 % with the
  // thermal one), rounded down to a tenth.
  const auto rule = [](const DetectorProfile& p, double kept) {
    double best = 0.0;
    for (const auto& point : p.detection.points) best = std::max(best, point.second);
    return std::floor(best * kept * 10.0 + 1e-9) / 10.0;
  };
  const DetectorProfile rgb = DetectorProfile::builtin("rgb");
  const DetectorProfile thermal = DetectorProfile::builtin("thermal");
  EXPECT_DOUBLE_EQ(rgb.confirmation_threshold, 0.6);
  EXPECT_DOUBLE_EQ(rgb.confirmation_threshold, rule(rgb, 0.70));
  EXPECT_DOUBLE_EQ(thermal.confirmation_threshold, 0.5);
  EXPECT_DOUBLE_EQ(thermal.confirmation_threshold, rule(thermal, 0.56));
  // A profile that gives none keeps the paper's zeta.
  EXPECT_EQ(DetectorProfile{}.confirmation_threshold, 0.85);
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
  p = DetectorProfile::builtin("rgb");
  p.confirmation_threshold = 0.0;
  EXPECT_EQ(error_of([&] { p.validate(); }),
            "detector.confirmation_threshold: must be in (0, 1], got 0");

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
  EXPECT_EQ(p.miss_probability, 0.0);  // the paper's model
  EXPECT_TRUE(p.planner_confidence.points.empty());  // Eq. zeta
  const DetectorProfile curve = abt::sar::parse_detector_profile(
      minimal_profile() + "planner_confidence: [[10, 0.7], [16, 0.3]]\n", "test.yaml");
  EXPECT_DOUBLE_EQ(curve.planner_confidence(13.0), 0.5);
}

TEST(DetectorProfile, YamlErrorsNameLineColumnAndKey) {
  EXPECT_EQ(parse_error(minimal_profile() + "frame_rate: 12\n"),
            "test.yaml:9:1: frame_rate: the key is given twice in one mapping (first on line 3)");
  EXPECT_EQ(parse_error(minimal_profile() + "spurious_rate: 2\n"),
            "test.yaml:9:16: spurious_rate: must be in [0, 1], got 2");
  EXPECT_EQ(parse_error(minimal_profile() + "confirmation_threshold: 1.2\n"),
            "test.yaml:9:25: confirmation_threshold: must be in (0, 1], got 1.2");
  EXPECT_EQ(parse_error(minimal_profile() + "miss_probability: 1\n"),
            "test.yaml:9:19: miss_probability: must be in [0, 1), got 1");
  EXPECT_EQ(parse_error(minimal_profile() + "planner_confidence: [[10, 0.7], [16, 1.5]]\n"),
            "test.yaml:9:33: planner_confidence[1]: value must be in [0, 1], got 1.5");
  EXPECT_EQ(parse_error(minimal_profile() + "planner_confidence: []\n"),
            "test.yaml:9:21: planner_confidence: must have at least one (height, value) point");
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
            "models/sar_flight/detectors/rgb.yaml)");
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
}  // namespace
