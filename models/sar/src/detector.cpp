#include "abt/sar/detector.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "abt/errors.hpp"
#include "abt/sar/detail/format.hpp"
#include "abt/sar/world.hpp"
#include "yaml_field.hpp"

namespace abt::sar {

// Generated from models/sar/detectors/*.yaml by the build.
extern const char* const kRgbDetectorYaml;
extern const char* const kThermalDetectorYaml;

namespace {

using detail::Field;

constexpr double kDegree = std::numbers::pi / 180.0;

/// The pinhole camera of one pose. Camera frame: x to the image's right, y
/// to its top (forward), the optical axis along -z, so that at nadir it is
/// the body frame. The camera's mounting (pitch, then roll, then yaw about
/// its own axes) takes it to the body; the shake (the same tilts, of the
/// body) and the UAV's yaw take the body to the world. A tilt forward by a is
/// a turn about x by +a, a tilt to the right by b a turn about y by -b: with
/// them a ray at the image's top edge meets the ground at
/// z tan(a + atan(h / 2f)), as in Eqs. footprint-1/2.
class Pinhole {
 public:
  Pinhole(const Camera& camera, const CameraPose& pose, std::string_view where)
      : camera_(camera), position_(pose.position) {
    if (!pose.position.allFinite() || !std::isfinite(pose.yaw) ||
        !std::isfinite(pose.shake_pitch) || !std::isfinite(pose.shake_roll)) {
      detail::raise<InvalidArgument>(
          std::string(where) + ": the camera pose must be finite, got position " +
          detail::format_point(pose.position) + ", yaw " + detail::format_number(pose.yaw) +
          ", shake " + detail::format_number(pose.shake_pitch) + " / " +
          detail::format_number(pose.shake_roll));
    }
    const auto tilt = [](double forward, double right) {
      return Eigen::AngleAxisd(-right, Eigen::Vector3d::UnitY()) *
             Eigen::AngleAxisd(forward, Eigen::Vector3d::UnitX());
    };
    const Eigen::AngleAxisd mount_yaw(camera.yaw_deg * kDegree, Eigen::Vector3d::UnitZ());
    const Eigen::AngleAxisd uav_yaw(pose.yaw, Eigen::Vector3d::UnitZ());
    to_world_ = (uav_yaw * tilt(pose.shake_pitch, pose.shake_roll) * mount_yaw *
                 tilt(camera.pitch_deg * kDegree, camera.roll_deg * kDegree))
                    .toRotationMatrix();
  }

  /// The pixel of a ground point, inside the image or not; nullopt behind
  /// the camera (or level with it).
  [[nodiscard]] std::optional<Eigen::Vector2d> image(const Eigen::Vector2d& ground) const {
    const Eigen::Vector3d ray =
        to_world_.transpose() * (Eigen::Vector3d(ground.x(), ground.y(), 0.0) - position_);
    if (!(ray.z() < 0.0)) return std::nullopt;
    const double depth = -ray.z();
    const double f = camera_.focal_length_mm;
    return Eigen::Vector2d(
        camera_.width_px * (0.5 + ray.x() / depth * f / camera_.sensor_width_mm),
        camera_.height_px * (0.5 - ray.y() / depth * f / camera_.sensor_height_mm));
  }

  /// The ground point (z = 0) seen at a pixel; nullopt when the ray does not
  /// go down to the ground from above it.
  [[nodiscard]] std::optional<Eigen::Vector2d> ground(const Eigen::Vector2d& pixel) const {
    const double f = camera_.focal_length_mm;
    const Eigen::Vector3d ray =
        to_world_ *
        Eigen::Vector3d((pixel.x() / camera_.width_px - 0.5) * camera_.sensor_width_mm / f,
                        (0.5 - pixel.y() / camera_.height_px) * camera_.sensor_height_mm / f, -1.0);
    if (!(position_.z() > 0.0) || !(ray.z() < 0.0)) return std::nullopt;
    return (position_ + (position_.z() / -ray.z()) * ray).head<2>();
  }

  [[nodiscard]] bool inside(const Eigen::Vector2d& pixel) const {
    return pixel.x() >= 0.0 && pixel.x() <= camera_.width_px && pixel.y() >= 0.0 &&
           pixel.y() <= camera_.height_px;
  }

  /// The nearest pixel of the image: a box cut by the border has its centre inside.
  [[nodiscard]] Eigen::Vector2d clamp(const Eigen::Vector2d& pixel) const {
    return {std::clamp(pixel.x(), 0.0, static_cast<double>(camera_.width_px)),
            std::clamp(pixel.y(), 0.0, static_cast<double>(camera_.height_px))};
  }

  /// The pixel of a ground point when it is in the image.
  [[nodiscard]] std::optional<Eigen::Vector2d> project(const Eigen::Vector2d& ground) const {
    std::optional<Eigen::Vector2d> pixel = image(ground);
    if (pixel && !inside(*pixel)) pixel.reset();
    return pixel;
  }

 private:
  const Camera& camera_;
  Eigen::Vector3d position_;
  Eigen::Matrix3d to_world_;
};

/// Detection's law for a victim in the image: the height curve, occlusion
/// and the shake of the frame.
double victim_probability(const DetectorProfile& profile, const CameraPose& truth,
                          const SimulatedWorld& world) {
  const double shake_deg = std::hypot(truth.shake_pitch, truth.shake_roll) / kDegree;
  const double blur = shake_deg / profile.shake_scale_deg;
  return profile.detection(truth.position.z()) *
         std::pow(world.victim_visibility(truth.position), profile.occlusion_exponent) *
         std::exp(-blur * blur);
}

/// A detection's score about `mean`, within what the detector outputs.
double draw_score(const DetectorProfile& profile, double mean, Rng& rng) {
  return std::clamp(mean + profile.score_sd * standard_normal(rng), profile.score_threshold, 1.0);
}

/// The rules of a profile, written once for validate() and the YAML reader:
/// `fail(field, message)` reports the first broken one (and throws).
template <class Fail>
void check_profile(const DetectorProfile& p, Fail&& fail) {
  const auto text = [&](const char* field, const std::string& value) {
    if (value.empty()) fail(field, "must not be empty");
  };
  const auto positive = [&](const char* field, double value) {
    if (!std::isfinite(value) || !(value > 0.0)) {
      fail(field, "must be finite and positive, got " + detail::format_number(value));
    }
  };
  const auto non_negative = [&](const char* field, double value) {
    if (!std::isfinite(value) || !(value >= 0.0)) {
      fail(field, "must be finite and non-negative, got " + detail::format_number(value));
    }
  };
  const auto probability = [&](const std::string& field, double value, const char* what) {
    if (!(value >= 0.0 && value <= 1.0)) {
      fail(field, std::string(what) + "must be in [0, 1], got " + detail::format_number(value));
    }
  };
  const auto curve = [&](const char* field, const HeightCurve& c) {
    if (c.points.empty()) fail(field, "must have at least one (height, value) point");
    for (std::size_t i = 0; i < c.points.size(); ++i) {
      const std::string at = std::string(field) + "[" + std::to_string(i) + "]";
      const auto [height, value] = c.points[i];
      if (!std::isfinite(height) || height < 0.0) {
        fail(at, "height must be finite and non-negative, got " + detail::format_number(height));
      }
      if (i > 0 && !(height > c.points[i - 1].first)) {
        fail(at, "heights must increase, got " + detail::format_number(height) + " after " +
                     detail::format_number(c.points[i - 1].first));
      }
      probability(at, value, "value ");
    }
  };
  text("name", p.name);
  text("camera", p.camera);
  positive("frame_rate", p.frame_rate);
  curve("detection", p.detection);
  non_negative("occlusion_exponent", p.occlusion_exponent);
  positive("shake_scale_deg", p.shake_scale_deg);
  curve("look_alike", p.look_alike);
  probability("spurious_rate", p.spurious_rate, "");
  non_negative("pixel_noise", p.pixel_noise);
  probability("true_score_mean", p.true_score_mean, "");
  probability("false_score_mean", p.false_score_mean, "");
  non_negative("score_sd", p.score_sd);
  probability("score_threshold", p.score_threshold, "");
}

/// A list of [height, value] pairs.
HeightCurve read_curve(const Field& f) {
  HeightCurve c;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const Field pair = f.item(i);
    if (!pair.node().IsSequence() || pair.node().size() != 2) {
      pair.fail("must be a [height, value] pair");
    }
    c.points.emplace_back(pair.item(0).as_number(), pair.item(1).as_number());
  }
  return c;
}

/// Where the file gives the field a rule of check_profile names
/// ("frame_rate", "detection[2]"); nothing for a field left at its default.
std::optional<Field> locate(const Field& doc, const std::string& field) {
  const std::size_t bracket = field.find('[');
  std::optional<Field> f = doc.get(field.substr(0, bracket));
  if (!f || bracket == std::string::npos) return f;
  const std::size_t index = std::stoul(field.substr(bracket + 1));
  if (!f->node().IsSequence() || index >= f->node().size()) return std::nullopt;
  return f->item(index);
}

DetectorProfile read_profile(const Field& doc) {
  if (!doc.node().IsMap()) {
    detail::raise<InvalidArgument>(doc.source() +
                                   ": a detector profile must be a YAML mapping of keys to "
                                   "values (see models/sar/detectors/rgb.yaml)");
  }
  DetectorProfile p;
  const std::array<std::pair<const char*, double*>, 9> numbers = {{
      {"frame_rate", &p.frame_rate},
      {"occlusion_exponent", &p.occlusion_exponent},
      {"shake_scale_deg", &p.shake_scale_deg},
      {"spurious_rate", &p.spurious_rate},
      {"pixel_noise", &p.pixel_noise},
      {"true_score_mean", &p.true_score_mean},
      {"false_score_mean", &p.false_score_mean},
      {"score_sd", &p.score_sd},
      {"score_threshold", &p.score_threshold},
  }};
  doc.only_keys({"name", "camera", "detection", "look_alike", "frame_rate", "occlusion_exponent",
                 "shake_scale_deg", "spurious_rate", "pixel_noise", "true_score_mean",
                 "false_score_mean", "score_sd", "score_threshold"});
  p.name = doc.at("name").as_string();
  p.camera = doc.at("camera").as_string();
  p.detection = read_curve(doc.at("detection"));
  p.look_alike = read_curve(doc.at("look_alike"));
  const auto any = [](double) { return true; };
  for (const auto& [key, value] : numbers) doc.number_into(key, *value, any, "");
  check_profile(p, [&](const std::string& field, const std::string& message) {
    if (const std::optional<Field> f = locate(doc, field)) f->fail(message);
    detail::raise<InvalidArgument>(doc.source() + ": " + field + ": " + message);
  });
  return p;
}

}  // namespace

std::optional<Eigen::Vector2d> project_to_image(const Camera& camera, const CameraPose& pose,
                                                const Eigen::Vector2d& ground) {
  if (!ground.allFinite()) {
    detail::raise<InvalidArgument>("project_to_image: the ground point must be finite, got " +
                                   detail::format_point(ground));
  }
  return Pinhole(camera, pose, "project_to_image").project(ground);
}

std::optional<Eigen::Vector2d> ground_from_image(const Camera& camera, const CameraPose& pose,
                                                 const Eigen::Vector2d& pixel) {
  if (!pixel.allFinite()) {
    detail::raise<InvalidArgument>("ground_from_image: the pixel must be finite, got " +
                                   detail::format_point(pixel));
  }
  return Pinhole(camera, pose, "ground_from_image").ground(pixel);
}

double HeightCurve::operator()(double height) const {
  if (points.empty()) return 0.0;
  if (!(height > points.front().first)) return points.front().second;
  if (!(height < points.back().first)) return points.back().second;
  const auto upper = std::upper_bound(points.begin(), points.end(), height,
                                      [](double h, const auto& point) { return h < point.first; });
  const auto& [h1, v1] = *upper;
  const auto& [h0, v0] = *(upper - 1);
  return v0 + (v1 - v0) * (height - h0) / (h1 - h0);
}

void DetectorProfile::validate(std::string_view where) const {
  check_profile(*this, [&](const std::string& field, const std::string& message) {
    detail::raise<InvalidArgument>(std::string(where) + "." + field + ": " + message);
  });
}

DetectorProfile DetectorProfile::builtin(std::string_view name) {
  // Parsed once; a copy each time.
  if (name == "rgb") {
    static const DetectorProfile rgb =
        parse_detector_profile(kRgbDetectorYaml, "<built-in detectors/rgb.yaml>");
    return rgb;
  }
  if (name == "thermal") {
    static const DetectorProfile thermal =
        parse_detector_profile(kThermalDetectorYaml, "<built-in detectors/thermal.yaml>");
    return thermal;
  }
  detail::raise<InvalidArgument>("DetectorProfile::builtin: unknown detector profile '" +
                                 std::string(name) + "' (known: rgb, thermal)");
}

DetectorProfile parse_detector_profile(std::string_view yaml, std::string_view source) {
  const std::string src(source);
  const Field doc(detail::load_yaml(yaml, src), src, "");
  try {
    return read_profile(doc);
  } catch (const YAML::Exception& e) {
    detail::raise<InvalidArgument>(src + ": " + e.what());
  }
}

DetectorProfile load_detector_profile(const std::filesystem::path& path) {
  return parse_detector_profile(detail::read_text_file(path, "detector profile"), path.string());
}

Detector::Detector(DetectorProfile profile, Camera camera)
    : profile_(std::move(profile)), camera_(std::move(camera)) {
  profile_.validate("detector");
  camera_.validate("detector.camera");
}

double Detector::detection_probability(const CameraPose& truth, const SimulatedWorld& world) const {
  const Pinhole view(camera_, truth, "Detector::detection_probability");
  if (!world.victim() || !view.project(*world.victim())) return 0.0;
  return victim_probability(profile_, truth, world);
}

Frame Detector::frame(const CameraPose& truth, SimulatedWorld& world) const {
  const Pinhole view(camera_, truth, "Detector::frame");
  Rng& rng = world.rng();
  Frame frame;
  frame.time = world.time();
  const double height = truth.position.z();
  if (world.victim()) {
    if (const std::optional<Eigen::Vector2d> pixel = view.project(*world.victim())) {
      if (bernoulli(rng, victim_probability(profile_, truth, world))) {
        const Eigen::Vector2d noise(standard_normal(rng), standard_normal(rng));
        frame.detections.push_back({view.clamp(*pixel + profile_.pixel_noise * noise),
                                    draw_score(profile_, profile_.true_score_mean, rng),
                                    Detection::Source::victim});
      }
    }
  }
  for (const LookAlike& object : world.settings().look_alikes) {
    const std::optional<Eigen::Vector2d> centre = view.project(object.centre);
    if (!centre || !bernoulli(rng, profile_.look_alike(height))) continue;
    // A point of the disc, uniform over its area; should the disc reach
    // behind the camera, the centre's pixel stands in for it.
    const double r = object.radius * std::sqrt(uniform01(rng));
    const double angle = 2.0 * std::numbers::pi * uniform01(rng);
    const Eigen::Vector2d point =
        object.centre + r * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    frame.detections.push_back({view.clamp(view.image(point).value_or(*centre)),
                                draw_score(profile_, profile_.false_score_mean, rng),
                                Detection::Source::look_alike});
  }
  if (bernoulli(rng, profile_.spurious_rate)) {
    const Eigen::Vector2d pixel(uniform_real(rng, 0.0, camera_.width_px),
                                uniform_real(rng, 0.0, camera_.height_px));
    frame.detections.push_back(
        {pixel, draw_score(profile_, profile_.false_score_mean, rng), Detection::Source::spurious});
  }
  return frame;
}

std::optional<Camera> preset_camera(const DetectorProfile& profile) {
  if (profile.camera == "rgb") return Camera::rgb();
  if (profile.camera == "thermal") return Camera::thermal();
  return std::nullopt;
}

}  // namespace abt::sar
