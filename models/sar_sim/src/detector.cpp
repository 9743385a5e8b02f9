#include "abt/sar/sim/detector.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <utility>

#include "abt/random.hpp"
#include "abt/sar/image.hpp"
#include "abt/sar/sim/world.hpp"

namespace abt::sar {

namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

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

}  // namespace

Detector::Detector(DetectorProfile profile, Camera camera)
    : profile_(std::move(profile)), camera_(std::move(camera)) {
  profile_.validate("detector");
  camera_.validate("detector.camera");
}

double Detector::detection_probability(const CameraPose& truth, const SimulatedWorld& world) const {
  const CameraView view(camera_, truth, "Detector::detection_probability");
  if (!world.victim() || !view.project(*world.victim())) return 0.0;
  return victim_probability(profile_, truth, world);
}

Frame Detector::frame(const CameraPose& truth, SimulatedWorld& world) const {
  const CameraView view(camera_, truth, "Detector::frame");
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

}  // namespace abt::sar
