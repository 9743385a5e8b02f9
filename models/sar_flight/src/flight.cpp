#include "abt/sar/flight/flight.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <utility>

#include "abt/errors.hpp"
#include "abt/sar/detail/format.hpp"
#include "abt/sar/flight/lawnmower.hpp"
#include "abt/sar/image.hpp"

namespace abt::sar {

namespace {

constexpr std::array<std::string_view, 3> kModeNames = {"mission", "offboard", "hybrid"};

void require(bool ok, std::string_view where, const char* field, const std::string& what) {
  if (!ok) detail::raise<InvalidArgument>(std::string(where) + "." + field + ": " + what);
}

}  // namespace

std::vector<VictimReport> cluster_detections(std::span<const DetectionRecord> detections,
                                             double radius, std::size_t min_frames, double time) {
  struct Cluster {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    double score = 0.0;
    std::size_t frames = 0;
    [[nodiscard]] Eigen::Vector2d mean() const { return sum / static_cast<double>(frames); }
  };
  std::vector<Cluster> clusters;
  for (const DetectionRecord& d : detections) {
    Cluster* home = nullptr;
    for (Cluster& c : clusters) {
      if ((c.mean() - d.ground).norm() <= radius) {
        home = &c;
        break;
      }
    }
    if (home == nullptr) home = &clusters.emplace_back();
    home->sum += d.ground;
    home->score += d.score;
    ++home->frames;
  }
  std::vector<VictimReport> reports;
  for (const Cluster& c : clusters) {
    if (c.frames < min_frames) continue;
    reports.push_back({time, c.mean(), c.score / static_cast<double>(c.frames), c.frames});
  }
  return reports;
}

std::vector<Eigen::Vector3d> survey_lawnmower(const Scenario& scenario) {
  LawnmowerSettings settings;
  settings.altitude = scenario.survey.altitude;
  settings.overlap = scenario.survey.overlap;
  settings.yaw = scenario.settings.yaw;
  return lawnmower(scenario.area, scenario.camera, settings, scenario.start.head<2>());
}

std::string_view to_string(FlightMode mode) { return kModeNames[static_cast<std::size_t>(mode)]; }

FlightMode parse_flight_mode(std::string_view text) {
  for (std::size_t i = 0; i < kModeNames.size(); ++i) {
    if (text == kModeNames[i]) return static_cast<FlightMode>(i);
  }
  detail::raise<InvalidArgument>("unknown flight mode \"" + std::string(text) +
                                 "\"; expected mission, offboard or hybrid");
}

void FlightSettings::validate(std::string_view where) const {
  detector.validate(std::string(where) + ".detector");
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  require(positive(acceptance_radius), where, "acceptance_radius",
          "must be positive, got " + detail::format_number(acceptance_radius));
  require(inspection_absent_probability >= 0.0 && inspection_absent_probability < 1.0, where,
          "inspection_absent_probability",
          "must be in [0, 1), got " + detail::format_number(inspection_absent_probability));
  require(discard_belief > 0.0 && discard_belief <= 1.0, where, "discard_belief",
          "must be in (0, 1], got " + detail::format_number(discard_belief));
  require(max_inspection_steps > 0, where, "max_inspection_steps", "must be at least 1");
  require(positive(cluster_radius), where, "cluster_radius",
          "must be positive, got " + detail::format_number(cluster_radius));
  require(min_cluster_frames > 0, where, "min_cluster_frames", "must be at least 1");
  require(planner.particles > 0, where, "planner.particles", "must be at least 1");
  require(planner.max_depth > 0, where, "planner.max_depth", "must be at least 1");
  require(std::isfinite(planner.exploration) && planner.exploration >= 0.0, where,
          "planner.exploration", "must be >= 0, got " + detail::format_number(planner.exploration));
  require(std::isfinite(planner.default_margin) && planner.default_margin >= 0.0, where,
          "planner.default_margin",
          "must be >= 0, got " + detail::format_number(planner.default_margin));
  require(planner.step_episodes > 0 || planner.step_wall.count() > 0, where,
          "planner.step_episodes", "a step needs an episode or a wall-clock budget");
  require(planner.boot_episodes > 0 || planner.boot_wall.count() > 0, where,
          "planner.boot_episodes", "the boot needs an episode or a wall-clock budget");
}

ObservationServer::ObservationServer(Camera camera, double yaw, double zeta_min, bool in_view)
    : camera_(std::move(camera)), yaw_(yaw), zeta_min_(zeta_min), in_view_(in_view) {}

void ObservationServer::add(const Frame& frame, const Eigen::Vector3d& reported) {
  ++frames_;
  if (frame.detections.empty()) {
    if (in_view_) poses_.push_back(reported);
    return;
  }
  CameraPose pose;
  pose.position = reported;
  pose.yaw = yaw_;
  const Detection* best = nullptr;
  Eigen::Vector2d best_ground = Eigen::Vector2d::Zero();
  for (const Detection& d : frame.detections) {
    const std::optional<Eigen::Vector2d> ground = ground_from_image(camera_, pose, d.pixel);
    if (!ground) continue;
    detections_.push_back({frame.time, *ground, d.score, d.source});
    if (best == nullptr || d.score > best->score) {
      best = &d;
      best_ground = *ground;
    }
  }
  if (best == nullptr) return;
  ++positive_;
  best_sum_ += best_ground;
}

SearchObservation ObservationServer::observe(const Eigen::Vector3d& reported,
                                             bool obstacle_ahead) const {
  SearchObservation o;
  o.x = reported.x();
  o.y = reported.y();
  o.z = reported.z();
  o.obstacle_ahead = obstacle_ahead;
  if (frames_ == 0 || positive_ == 0) return o;
  const Eigen::Vector2d mean = best_sum_ / static_cast<double>(positive_);
  auto looked = static_cast<double>(frames_);
  if (in_view_) {
    std::size_t in_view = positive_;
    for (const Eigen::Vector3d& pose : poses_) {
      if (project_footprint(camera_, pose, yaw_).contains(mean)) ++in_view;
    }
    looked = std::max(static_cast<double>(in_view), kLeastInView * looked);
  }
  const double share = static_cast<double>(positive_) / looked;
  if (share < zeta_min_) return o;
  o.detected = true;
  o.confidence = share;
  o.victim_x = mean.x();
  o.victim_y = mean.y();
  return o;
}

void ObservationServer::clear() {
  frames_ = 0;
  positive_ = 0;
  poses_.clear();
  best_sum_.setZero();
  detections_.clear();
}

}  // namespace abt::sar
