#pragma once
/// A simulated person detector on the UAV's camera, and the camera's pinhole
/// projection between the ground and the image.
///
/// Per frame, a victim under the camera is detected with a probability that
/// falls with the height (the detector needs pixels), with occlusion (the share
/// of the body the camera can see) and with camera shake (motion blur); a
/// look-alike under the camera (the car) is reported as a person with its own
/// height-dependent probability, and any frame may hold a spurious detection
/// anywhere in the image. Each detection has a pixel position (the bounding
/// box centre, with pixel noise) and a score. The numbers are a profile: the
/// paper's RGB (MobileNet SSD) and thermal (TinyYoloV2) detectors ship as
/// YAML files in models/sar/detectors/, compiled in; their comments say why
/// each number is what it is.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "abt/random.hpp"
#include "abt/sar/camera.hpp"

namespace abt::sar {

class SimulatedWorld;

/// The camera's pose: the UAV's position (z the height above flat ground),
/// its yaw (counter-clockwise, as in camera.hpp), and the shake of the frame
/// as small extra pitch and roll (rad) of the body, signed as the camera's
/// pitch and roll (positive looks forward, right). The shake angle the
/// detector degrades with is hypot(shake_pitch, shake_roll).
struct CameraPose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  double shake_pitch = 0.0;
  double shake_roll = 0.0;
};

/// Where a ground point (z = 0) appears in the image: pixel (u, v) with u
/// along the image's x axis (the UAV's right) from the left edge and v along
/// its y axis from the top (forward) edge; nullopt when it falls outside the
/// image or behind the camera. The camera's own pitch, roll and mounting yaw
/// are applied, then the shake. At nadir without shake the image's corners
/// land on project_footprint()'s corners. The camera is assumed valid
/// (Camera::validate()); throws abt::InvalidArgument for a non-finite pose
/// or point.
[[nodiscard]] std::optional<Eigen::Vector2d> project_to_image(const Camera& camera,
                                                              const CameraPose& pose,
                                                              const Eigen::Vector2d& ground);

/// The inverse: the ground point (z = 0) seen at pixel (u, v); nullopt when
/// the ray does not meet the ground.
[[nodiscard]] std::optional<Eigen::Vector2d> ground_from_image(const Camera& camera,
                                                               const CameraPose& pose,
                                                               const Eigen::Vector2d& pixel);

/// A piecewise-linear function of the height: (height m, value) points in
/// increasing height, clamped at both ends. An empty curve is 0 (validate()
/// rejects one).
struct HeightCurve {
  std::vector<std::pair<double, double>> points;
  [[nodiscard]] double operator()(double height) const;
};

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

  /// Throws abt::InvalidArgument naming the field after `where`: a non-
  /// positive frame rate or shake scale, a probability outside [0, 1], curve
  /// heights not increasing, an empty curve, a negative or non-finite value,
  /// an empty name or camera.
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

/// Reads a profile from YAML (the format of models/sar/detectors/*.yaml);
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

class Detector {
 public:
  /// Validates both. Throws abt::InvalidArgument.
  Detector(DetectorProfile profile, Camera camera);

  /// One frame seen from the true camera pose at the world's current time,
  /// with the world's victim, look-alikes, occlusion and shake; random draws
  /// come from the world's generator.
  [[nodiscard]] Frame frame(const CameraPose& truth, SimulatedWorld& world) const;

  /// The per-frame probability of detecting the victim from `truth`
  /// (0 when it is not in the image), for tests and documentation.
  [[nodiscard]] double detection_probability(const CameraPose& truth,
                                             const SimulatedWorld& world) const;

  [[nodiscard]] const DetectorProfile& profile() const { return profile_; }
  [[nodiscard]] const Camera& camera() const { return camera_; }

 private:
  DetectorProfile profile_;
  Camera camera_;
};

}  // namespace abt::sar
