#include "abt/sar/flight/detection.hpp"

#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "abt/errors.hpp"
#include "abt/sar/detail/format.hpp"
#include "yaml_field.hpp"

namespace abt::sar {

// Generated from models/sar_flight/detectors/*.yaml by the build.
extern const char* const kRgbDetectorYaml;
extern const char* const kThermalDetectorYaml;

namespace {

using detail::Field;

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
  if (!p.planner_confidence.points.empty()) curve("planner_confidence", p.planner_confidence);
  probability("spurious_rate", p.spurious_rate, "");
  non_negative("pixel_noise", p.pixel_noise);
  probability("true_score_mean", p.true_score_mean, "");
  probability("false_score_mean", p.false_score_mean, "");
  non_negative("score_sd", p.score_sd);
  probability("score_threshold", p.score_threshold, "");
  if (!(p.confirmation_threshold > 0.0 && p.confirmation_threshold <= 1.0)) {
    fail("confirmation_threshold",
         "must be in (0, 1], got " + detail::format_number(p.confirmation_threshold));
  }
  if (!(p.miss_probability >= 0.0 && p.miss_probability < 1.0)) {
    fail("miss_probability",
         "must be in [0, 1), got " + detail::format_number(p.miss_probability));
  }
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
                                   "values (see models/sar_flight/detectors/rgb.yaml)");
  }
  DetectorProfile p;
  const std::array<std::pair<const char*, double*>, 11> numbers = {{
      {"frame_rate", &p.frame_rate},
      {"occlusion_exponent", &p.occlusion_exponent},
      {"shake_scale_deg", &p.shake_scale_deg},
      {"spurious_rate", &p.spurious_rate},
      {"pixel_noise", &p.pixel_noise},
      {"true_score_mean", &p.true_score_mean},
      {"false_score_mean", &p.false_score_mean},
      {"score_sd", &p.score_sd},
      {"score_threshold", &p.score_threshold},
      {"confirmation_threshold", &p.confirmation_threshold},
      {"miss_probability", &p.miss_probability},
  }};
  doc.only_keys({"name", "camera", "detection", "look_alike", "frame_rate", "occlusion_exponent",
                 "shake_scale_deg", "spurious_rate", "pixel_noise", "true_score_mean",
                 "false_score_mean", "score_sd", "score_threshold",
                 "confirmation_threshold", "miss_probability", "planner_confidence"});
  p.name = doc.at("name").as_string();
  p.camera = doc.at("camera").as_string();
  p.detection = read_curve(doc.at("detection"));
  p.look_alike = read_curve(doc.at("look_alike"));
  if (const std::optional<Field> f = doc.get("planner_confidence")) {
    p.planner_confidence = read_curve(*f);
    if (p.planner_confidence.points.empty()) f->fail("must have at least one (height, value) point");
  }
  const auto any = [](double) { return true; };
  for (const auto& [key, value] : numbers) doc.number_into(key, *value, any, "");
  check_profile(p, [&](const std::string& field, const std::string& message) {
    if (const std::optional<Field> f = locate(doc, field)) f->fail(message);
    detail::raise<InvalidArgument>(doc.source() + ": " + field + ": " + message);
  });
  return p;
}

}  // namespace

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

std::optional<Camera> preset_camera(const DetectorProfile& profile) {
  if (profile.camera == "rgb") return Camera::rgb();
  if (profile.camera == "thermal") return Camera::thermal();
  return std::nullopt;
}

}  // namespace abt::sar
