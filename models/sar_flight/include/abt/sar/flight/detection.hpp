#pragma once
/// What the UAV's person detector gives the flight layer: frames, each with
/// its detections (a pixel and a score), and the detector's profile: the
/// payload it runs on (the camera preset and the frames it processes a
/// second) and how well it detects, by height, occlusion and shake (the
/// simulated detector, abt/sar/sim/detector.hpp, draws its frames from it).
/// The paper's RGB (MobileNet SSD) and thermal (TinyYoloV2) detectors ship as
/// YAML files in models/sar_flight/detectors/, compiled in; their comments say
/// why each number is what it is.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "abt/sar/camera.hpp"
#include "abt/sar/confidence.hpp"  // HeightCurve

namespace abt::sar {

struct DetectorProfile {
  std::string name;            ///< e.g. "rgb-mobilenet-ssd"
  std::string camera;          ///< the camera preset it runs on: "rgb" or "thermal"
  double frame_rate = 5.0;     ///< frames processed per second
  /// P(victim detected in a frame | fully visible, no shake) by height.
  HeightCurve detection;
  /// Detection probability is multiplied by visibility^occlusion_exponent.
  double occlusion_exponent = 1.5;
  /// ... and by exp(-(shake / shake_scale)^2), shake in degrees.
  double shake_scale_deg = 2.0;
  /// P(a look-alike under the camera is reported as a person in a frame) by height.
  HeightCurve look_alike;
  /// P(a frame holds a spurious detection at a random pixel).
  double spurious_rate = 0.002;
  double pixel_noise = 4.0;       ///< sd of a detection's box centre (px)
  double true_score_mean = 0.7;   ///< detection scores, clamped to [score_threshold, 1]
  double false_score_mean = 0.55;
  double score_sd = 0.1;
  double score_threshold = 0.5;   ///< the detector's output threshold
  /// The share of a planner step's frames that confirms a victim with this
  /// detector under the `revised` planner preset (preset.hpp), in (0, 1];
  /// the paper's zeta (0.85) unless the profile gives its own.
  double confirmation_threshold = 0.85;
  /// The planner's chance that a step with the victim under the camera
  /// reports no detection with this detector (SearchSettings::
  /// miss_probability under the `revised` preset), in [0, 1); 0, the
  /// paper's model, unless the profile gives its own.
  double miss_probability = 0.0;
  /// The share of a planner step's frames that the planner's model predicts
  /// over a victim in view, by height (ConfidenceModel::by_height under the
  /// `revised` preset), values in [0, 1]; empty, the paper's Eq. zeta,
  /// unless the profile gives its own. `sar-mission evaluate` measures it
  /// (its table of the confidence over the victim by height).
  HeightCurve planner_confidence;

  /// Throws abt::InvalidArgument naming the field after `where`: a non-
  /// positive frame rate or shake scale, a probability outside [0, 1], curve
  /// heights not increasing, an empty curve, a negative or non-finite value,
  /// an empty name or camera, a confirmation threshold outside (0, 1], a
  /// miss probability outside [0, 1), a planner confidence curve with
  /// heights not increasing or values outside [0, 1].
  void validate(std::string_view where = "detector") const;

  /// The shipped profiles: "rgb" (MobileNet SSD on the RGB camera) and
  /// "thermal" (TinyYoloV2 on the thermal camera). Throws
  /// abt::InvalidArgument listing the names for an unknown one.
  [[nodiscard]] static DetectorProfile builtin(std::string_view name);
};

/// The camera preset a profile runs on (Camera::rgb() or Camera::thermal()
/// for `camera` "rgb" or "thermal"); nullopt for any other name, which leaves
/// the scenario's own camera in use.
[[nodiscard]] std::optional<Camera> preset_camera(const DetectorProfile& profile);

/// Reads a profile from YAML (the format of models/sar_flight/detectors/*.yaml);
/// errors name the file, line and key, as scenario files do.
[[nodiscard]] DetectorProfile load_detector_profile(const std::filesystem::path& path);
[[nodiscard]] DetectorProfile parse_detector_profile(std::string_view yaml,
                                                     std::string_view source);

/// One detection in a frame.
struct Detection {
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  double score = 0.0;
  /// The truth, for evaluation only: the victim, or what was mistaken for it.
  enum class Source : std::uint8_t { victim, look_alike, spurious } source = Source::victim;
};

struct Frame {
  double time = 0.0;
  std::vector<Detection> detections;  ///< empty: nothing detected
};

}  // namespace abt::sar
