#include "abt/sar/victim_search.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>

#include "abt/errors.hpp"
#include "abt/sar/detail/format.hpp"
#include "abt/sar/polygon.hpp"

namespace abt::sar {
namespace {

/// A tolerance for "at the altitude limit": setpoints are sums of steps.
constexpr double kAltitudeSlack = 1e-9;

/// How far, in standard deviations, the change tests reach for the position
/// noise of a step: a draw beyond it on an axis has probability 1.2e-15.
constexpr double kNoiseReach = 8.0;

/// A UAV this share of a sweep_step from the survey path's point is on the
/// path: a sweep flies on from there, else it flies back first.
constexpr double kOnPath = 0.5;

/// Widening of the UAV's radius in the change tests (m), so that the
/// occupancy map's rounding never decides against a flag.
double contact_slack(double resolution) { return 1e-6 * (1.0 + resolution); }

/// Squared distance between the boxes [low, high] and [block_low, block_high];
/// 0 when they meet.
inline double box_distance2(const Eigen::Vector3d& low, const Eigen::Vector3d& high,
                            const Eigen::Vector3d& block_low, const Eigen::Vector3d& block_high) {
  const Eigen::Array3d gap = (block_low - high).array().max((low - block_high).array()).max(0.0);
  return gap.square().sum();
}

void require(bool ok, std::string_view where, const char* field, const std::string& what) {
  if (!ok) detail::raise<InvalidArgument>(std::string(where) + "." + field + ": " + what);
}

/// A Gaussian's weight, cut off at three standard deviations: an observation
/// further from the state than that is one the model does not produce, so a
/// belief that only holds such states is replenished from the observation
/// (generate_particles) rather than resampled from a far-off state.
double gaussian_weight(double difference, double sd) {
  const double u = difference / sd;
  if (std::abs(u) > 3.0) return 0.0;
  return std::exp(-0.5 * u * u);
}

/// sum_{i < n} gamma^i.
double geometric_sum(double gamma, double n) {
  if (n <= 0.0) return 0.0;
  if (gamma >= 1.0) return n;
  return (1.0 - std::pow(gamma, n)) / (1.0 - gamma);
}

}  // namespace

void SearchSettings::validate(std::string_view where) const {
  const auto finite = [](double v) { return std::isfinite(v); };
  require(finite(z_min) && z_min >= 0.0, where, "z_min",
          "must be >= 0, got " + detail::format_number(z_min));
  require(finite(z_max) && z_max > z_min, where, "z_max",
          "must be above z_min (" + detail::format_number(z_min) + "), got " +
              detail::format_number(z_max));
  require(finite(climb_step) && climb_step > 0.0, where, "climb_step",
          "must be positive, got " + detail::format_number(climb_step));
  require(finite(overlap) && overlap >= 0.0 && overlap < 1.0, where, "overlap",
          "must be in [0, 1), got " + detail::format_number(overlap));
  require(finite(threshold) && threshold > 0.0 && threshold <= 1.0, where, "threshold",
          "must be in (0, 1], got " + detail::format_number(threshold));
  require(finite(discount) && discount > 0.0 && discount <= 1.0, where, "discount",
          "must be in (0, 1], got " + detail::format_number(discount));
  require(finite(time_step) && time_step > 0.0, where, "time_step",
          "must be positive, got " + detail::format_number(time_step));
  require(finite(max_time) && max_time > 0.0, where, "max_time",
          "must be positive, got " + detail::format_number(max_time));
  require(finite(yaw), where, "yaw", "must be finite, got " + detail::format_number(yaw));
  require(finite(uav_radius) && uav_radius >= 0.0, where, "uav_radius",
          "must be >= 0, got " + detail::format_number(uav_radius));
  require(finite(clearance) && clearance >= 0.0, where, "clearance",
          "must be >= 0, got " + detail::format_number(clearance));
  require(finite(position_noise) && position_noise >= 0.0, where, "position_noise",
          "must be >= 0, got " + detail::format_number(position_noise));
  require(finite(victim_position_noise) && victim_position_noise >= 0.0, where,
          "victim_position_noise",
          "must be >= 0, got " + detail::format_number(victim_position_noise));
  require(finite(confidence_noise) && confidence_noise > 0.0, where, "confidence_noise",
          "must be positive, got " + detail::format_number(confidence_noise));
  require(finite(position_bucket) && position_bucket > 0.0, where, "position_bucket",
          "must be positive, got " + detail::format_number(position_bucket));
  require(finite(victim_bucket) && victim_bucket > 0.0, where, "victim_bucket",
          "must be positive, got " + detail::format_number(victim_bucket));
  require(finite(confidence_bucket) && confidence_bucket > 0.0 && confidence_bucket <= 1.0, where,
          "confidence_bucket",
          "must be in (0, 1], got " + detail::format_number(confidence_bucket));
  require(finite(sweep_step) && sweep_step >= 0.0, where, "sweep_step",
          "must be >= 0, got " + detail::format_number(sweep_step));
  require(finite(inspection_spread) && inspection_spread >= 0.0, where, "inspection_spread",
          "must be >= 0, got " + detail::format_number(inspection_spread));
  require(finite(miss_probability) && miss_probability >= 0.0 && miss_probability < 1.0, where,
          "miss_probability",
          "must be in [0, 1), got " + detail::format_number(miss_probability));
  confidence_model().validate(where);
  reward.validate(std::string(where) + ".reward");
}

VictimSearchModel::VictimSearchModel(SearchProblem problem) : problem_(std::move(problem)) {
  const SearchSettings& set = problem_.settings;
  set.validate("settings");
  problem_.camera.validate("camera");
  if (problem_.area.size() < 3) {
    detail::raise<InvalidArgument>("area: a survey polygon needs at least 3 corners, got " +
                                   std::to_string(problem_.area.size()));
  }
  area_min_ = problem_.area.front();
  area_max_ = problem_.area.front();
  for (std::size_t i = 0; i < problem_.area.size(); ++i) {
    const Eigen::Vector2d& c = problem_.area[i];
    if (!c.allFinite()) {
      detail::raise<InvalidArgument>("area[" + std::to_string(i) + "]: corner is not finite");
    }
    area_min_ = area_min_.cwiseMin(c);
    area_max_ = area_max_.cwiseMax(c);
  }
  require_simple_polygon(problem_.area, "area");
  survey_span_ = (area_max_ - area_min_).sum();

  const VictimPrior& prior = problem_.prior;
  if (!(prior.absent_probability >= 0.0 && prior.absent_probability < 1.0)) {
    detail::raise<InvalidArgument>("prior.absent_probability: must be in [0, 1), got " +
                                   detail::format_number(prior.absent_probability));
  }
  if (prior.kind == VictimPrior::Kind::footprint && !prior.footprint_at.allFinite()) {
    detail::raise<InvalidArgument>("prior.footprint_at: must be finite");
  }
  if (prior.kind == VictimPrior::Kind::detection) {
    if (!prior.detection.allFinite()) {
      detail::raise<InvalidArgument>("prior.detection: must be finite");
    }
    if (!(std::isfinite(prior.detection_sd) && prior.detection_sd > 0.0)) {
      detail::raise<InvalidArgument>("prior.detection_sd: must be positive, got " +
                                     detail::format_number(prior.detection_sd));
    }
  }
  const Eigen::Vector3d& start = problem_.start;
  if (!start.allFinite()) detail::raise<InvalidArgument>("start: must be finite");
  if (!inside_area(start.head<2>())) {
    detail::raise<InvalidArgument>("start: (" + detail::format_number(start.x()) + ", " +
                                   detail::format_number(start.y()) +
                                   ") is outside the survey area");
  }
  if (start.z() < set.z_min - kAltitudeSlack || start.z() > set.z_max + kAltitudeSlack) {
    detail::raise<InvalidArgument>("start: altitude " + detail::format_number(start.z()) +
                                   " is outside [" + detail::format_number(set.z_min) + ", " +
                                   detail::format_number(set.z_max) + "]");
  }
  if (problem_.start_steps < 0) {
    detail::raise<InvalidArgument>("start_steps: must be >= 0, got " +
                                   std::to_string(problem_.start_steps));
  }
  if (!problem_.sweep.empty()) {
    const std::vector<Eigen::Vector2d>& path = problem_.sweep;
    if (path.size() < 2) {
      detail::raise<InvalidArgument>("sweep: a survey path needs at least 2 points, got " +
                                     std::to_string(path.size()));
    }
    if (!(set.sweep_step > 0.0)) {
      detail::raise<InvalidArgument>(
          "settings.sweep_step: must be positive with a survey path, got " +
          detail::format_number(set.sweep_step));
    }
    sweep_length_.push_back(0.0);
    for (std::size_t i = 0; i < path.size(); ++i) {
      if (!path[i].allFinite() || !inside_area(path[i])) {
        detail::raise<InvalidArgument>("sweep[" + std::to_string(i) + "]: " +
                                       detail::format_point(path[i]) +
                                       " is not a point of the survey area");
      }
      if (i > 0) sweep_length_.push_back(sweep_length_.back() + (path[i] - path[i - 1]).norm());
    }
  }
  if (!problem_.seen) problem_.seen = std::make_shared<const FootprintMap>(problem_.area, 0.5);
  explored_ = set.coverage_ends_search() &&
              problem_.seen->seen_cells() == problem_.seen->area_cells();
  confidence_ = set.confidence_model();
  extent_at_top_ = footprint_extent(problem_.camera, set.z_max);
  yaw_cos_ = std::cos(set.yaw);
  yaw_sin_ = std::sin(set.yaw);
  unit_footprint_ = project_footprint(problem_.camera, {0.0, 0.0, 1.0}, set.yaw);
  unit_low_ = unit_footprint_.corners[0];
  unit_high_ = unit_footprint_.corners[0];
  for (const Eigen::Vector2d& c : unit_footprint_.corners) {
    unit_low_ = unit_low_.cwiseMin(c);
    unit_high_ = unit_high_.cwiseMax(c);
  }
  // l_FOV along the body axes, per metre of height: the footprint at yaw 0 is
  // in body coordinates, the camera's own mounting yaw included.
  const Footprint body = project_footprint(problem_.camera, {0.0, 0.0, 1.0}, 0.0);
  Eigen::Vector2d low = body.corners[0];
  Eigen::Vector2d high = body.corners[0];
  for (const Eigen::Vector2d& c : body.corners) {
    low = low.cwiseMin(c);
    high = high.cwiseMax(c);
  }
  unit_span_ = high - low;
}

bool VictimSearchModel::inside_area(const Eigen::Vector2d& point) const {
  if (point.x() < area_min_.x() || point.y() < area_min_.y() || point.x() > area_max_.x() ||
      point.y() > area_max_.y()) {
    return false;
  }
  return angle_sum_contains(problem_.area, point);
}

Footprint VictimSearchModel::footprint_at(const Eigen::Vector3d& uav) const {
  // On flat ground the footprint scales with the height: the corners at 1 m,
  // times z, about the point below the UAV (the same as project_footprint,
  // without its trigonometry in the planner's inner loop).
  Footprint f;
  for (std::size_t i = 0; i < f.corners.size(); ++i) {
    f.corners[i] = uav.head<2>() + uav.z() * unit_footprint_.corners[i];
  }
  return f;
}

Eigen::Vector3d VictimSearchModel::displacement(Move a, double z) const {
  const SearchSettings& set = problem_.settings;
  const double keep = (1.0 - set.overlap) * z;
  Eigen::Vector2d step_body = Eigen::Vector2d::Zero();
  switch (a) {
    case Move::up:
      return {0.0, 0.0, set.climb_step};
    case Move::down:
      return {0.0, 0.0, -set.climb_step};
    case Move::hover:
    case Move::sweep:  // its setpoint depends on the path flown: sweep_move()
      return Eigen::Vector3d::Zero();
    case Move::forward:
      step_body.y() = unit_span_.y() * keep;
      break;
    case Move::backward:
      step_body.y() = -unit_span_.y() * keep;
      break;
    case Move::right:
      step_body.x() = unit_span_.x() * keep;
      break;
    case Move::left:
      step_body.x() = -unit_span_.x() * keep;
      break;
  }
  const double c = yaw_cos_;
  const double s = yaw_sin_;
  return {c * step_body.x() - s * step_body.y(), s * step_body.x() + c * step_body.y(), 0.0};
}

Eigen::Vector3d VictimSearchModel::setpoint(const Eigen::Vector3d& uav, Move a) const {
  const SearchSettings& set = problem_.settings;
  if (a == Move::sweep) return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  Eigen::Vector3d target = uav + displacement(a, uav.z());
  if (a == Move::up || a == Move::down) {
    // A climb that would cross a limit stops at it; at the limit it is refused.
    const bool at_limit = a == Move::up ? uav.z() >= set.z_max - kAltitudeSlack
                                        : uav.z() <= set.z_min + kAltitudeSlack;
    if (at_limit) return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    target.z() = std::clamp(target.z(), set.z_min, set.z_max);
    return target;
  }
  if (!inside_area(target.head<2>())) {
    return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  }
  return target;
}

bool VictimSearchModel::obstacle_ahead(const Eigen::Vector3d& uav, Move a,
                                       double sweep_at) const {
  if (problem_.occupancy.empty()) return false;
  const Eigen::Vector3d to = a == Move::sweep && !sweep_length_.empty()
                                 ? sweep_move(uav, sweep_at).setpoint
                                 : uav + displacement(a, uav.z());
  return problem_.occupancy.path_blocked(uav, to, keep_off(uav));
}

double VictimSearchModel::keep_off(const Eigen::Vector3d& from) const {
  const SearchSettings& set = problem_.settings;
  if (!(set.clearance > 0.0)) return set.uav_radius;
  const double wide = set.uav_radius + set.clearance;
  return problem_.occupancy.collides(from, wide) ? set.uav_radius : wide;
}

Eigen::Vector3d VictimSearchModel::sweep_point(double at) const {
  const std::vector<Eigen::Vector2d>& path = problem_.sweep;
  const double z = problem_.settings.z_max;
  if (at <= 0.0) return {path.front().x(), path.front().y(), z};
  const auto next = std::upper_bound(sweep_length_.begin(), sweep_length_.end(), at);
  if (next == sweep_length_.end()) return {path.back().x(), path.back().y(), z};
  const auto i = static_cast<std::size_t>(next - sweep_length_.begin());
  const double leg = sweep_length_[i] - sweep_length_[i - 1];
  const double f = leg > 0.0 ? (at - sweep_length_[i - 1]) / leg : 1.0;
  const Eigen::Vector2d p = path[i - 1] + f * (path[i] - path[i - 1]);
  return {p.x(), p.y(), z};
}

VictimSearchModel::SweepMove VictimSearchModel::sweep_move(const Eigen::Vector3d& uav,
                                                           double sweep_at) const {
  if (sweep_length_.empty()) {
    detail::raise<LogicError>("VictimSearchModel::sweep_move: the problem has no survey path");
  }
  const double step = problem_.settings.sweep_step;
  const Eigen::Vector3d on_path = sweep_point(sweep_at);
  const Eigen::Vector2d back = on_path.head<2>() - uav.head<2>();
  const double away = back.norm();
  if (away <= kOnPath * step) {
    const double to = std::min(sweep_at + step, sweep_length_.back());
    return {sweep_point(to), to};
  }
  const Eigen::Vector2d p = uav.head<2>() + (std::min(step, away) / away) * back;
  return {{p.x(), p.y(), on_path.z()}, sweep_at};
}

bool VictimSearchModel::sees(const Eigen::Vector3d& from, const Eigen::Vector3d& to, Move a,
                             const Eigen::Vector2d& victim) const {
  if (footprint_at(to).contains(victim)) return true;
  if (a != Move::sweep) return false;
  // The footprints along the way, a quarter of the shorter side apart at the
  // lower end's altitude, so that no strip between two of them is unseen.
  const double low = std::min(from.z(), to.z());
  const double spacing = 0.25 * low * std::min(unit_span_.x(), unit_span_.y());
  const double length = (to - from).head<2>().norm();
  const int samples = spacing > 0.0 ? static_cast<int>(std::ceil(length / spacing)) : 0;
  for (int i = 0; i < samples; ++i) {
    const double f = static_cast<double>(i) / static_cast<double>(samples);
    if (footprint_at(from + f * (to - from)).contains(victim)) return true;
  }
  return false;
}

double VictimSearchModel::sweep_reaches(const Eigen::Vector2d& victim, double from) const {
  // The footprint at z_max over a path point p holds v when v - p lies in the
  // footprint about the UAV: a convex quadrilateral, so along a straight leg
  // the points that see v are one interval, clipped edge by edge.
  const std::vector<Eigen::Vector2d>& path = problem_.sweep;
  const double z = problem_.settings.z_max;
  std::array<Eigen::Vector2d, 4> shape;
  for (std::size_t k = 0; k < shape.size(); ++k) shape[k] = z * unit_footprint_.corners[k];
  // The winding of the corners, so that "inside" is the same side of each edge.
  const Eigen::Vector2d e0 = shape[1] - shape[0];
  const Eigen::Vector2d e1 = shape[2] - shape[1];
  const double winding = e0.x() * e1.y() - e0.y() * e1.x() >= 0.0 ? 1.0 : -1.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    if (sweep_length_[i] < from) continue;
    const Eigen::Vector2d a = path[i - 1];
    const Eigen::Vector2d d = path[i] - path[i - 1];
    const double leg = sweep_length_[i] - sweep_length_[i - 1];
    double t_low = std::max(0.0, leg > 0.0 ? (from - sweep_length_[i - 1]) / leg : 0.0);
    double t_high = 1.0;
    // Inside edge k: cross(c_{k+1} - c_k, (v - a - t d) - c_k) * winding >= 0,
    // linear in t: alpha - t beta >= 0.
    for (std::size_t k = 0; k < shape.size() && t_low <= t_high; ++k) {
      const Eigen::Vector2d edge = shape[(k + 1) % shape.size()] - shape[k];
      const Eigen::Vector2d rel = victim - a - shape[k];
      const double alpha = winding * (edge.x() * rel.y() - edge.y() * rel.x());
      const double beta = winding * (edge.x() * d.y() - edge.y() * d.x());
      if (std::abs(beta) < 1e-12) {
        if (alpha < 0.0) t_high = -1.0;
      } else if (beta > 0.0) {
        t_high = std::min(t_high, alpha / beta);
      } else {
        t_low = std::max(t_low, alpha / beta);
      }
    }
    if (t_low <= t_high) return sweep_length_[i - 1] + t_low * leg;
  }
  return -1.0;
}

double VictimSearchModel::modelled_confidence(const State& s) const {
  return confidence_.predict(std::abs(s.x - s.victim_x) + std::abs(s.y - s.victim_y), s.z);
}

VictimSearchModel::State VictimSearchModel::with_detection(State s) const {
  s.detected = s.victim_present && !s.crashed &&
               footprint_at({s.x, s.y, s.z}).contains({s.victim_x, s.victim_y});
  s.confidence = s.detected ? modelled_confidence(s) : 0.0;
  return s;
}

Eigen::Vector2d VictimSearchModel::sample_victim(Rng& rng) const {
  const VictimPrior& prior = problem_.prior;
  if (prior.kind == VictimPrior::Kind::detection) {
    const double dx = prior.detection_sd * standard_normal(rng);
    return prior.detection + Eigen::Vector2d(dx, prior.detection_sd * standard_normal(rng));
  }
  if (prior.kind == VictimPrior::Kind::footprint) {
    // The footprint is a parallelogram: corner 0 plus a share of two edges.
    const Footprint f = footprint_at(problem_.prior.footprint_at);
    const double u = uniform01(rng);
    const double v = uniform01(rng);
    return f.corners[0] + u * (f.corners[1] - f.corners[0]) + v * (f.corners[3] - f.corners[0]);
  }
  // Rejection from the bounding box; the map's constructor has checked that
  // the polygon holds at least one cell, so this ends. Ground the camera has
  // seen holds the victim only if it was missed there: kept with the miss
  // probability (never under the paper's model, unless all of it is seen).
  const bool all_seen = problem_.seen->seen_cells() == problem_.seen->area_cells();
  const double keep_seen = all_seen ? 1.0 : problem_.settings.miss_probability;
  constexpr int kTries = 1 << 20;
  for (int i = 0; i < kTries; ++i) {
    const Eigen::Vector2d p{uniform_real(rng, area_min_.x(), area_max_.x()),
                            uniform_real(rng, area_min_.y(), area_max_.y())};
    if (!angle_sum_contains(problem_.area, p)) continue;
    if (keep_seen < 1.0 && problem_.seen->seen_at(p) && !(uniform01(rng) < keep_seen)) continue;
    return p;
  }
  detail::raise<ModelError>("VictimSearchModel: no victim position inside the area after " +
                            std::to_string(kTries) + " draws");
}

VictimSearchModel::State VictimSearchModel::sample_initial_state(Rng& rng) const {
  State s;
  s.x = problem_.start.x();
  s.y = problem_.start.y();
  s.z = problem_.start.z();
  s.steps = problem_.start_steps;
  s.victim_present = !bernoulli(rng, problem_.prior.absent_probability);
  const Eigen::Vector2d victim = sample_victim(rng);
  if (s.victim_present) {
    s.victim_x = victim.x();
    s.victim_y = victim.y();
  }
  return with_detection(s);
}

bool VictimSearchModel::ends(const State& s) const {
  const SearchSettings& set = problem_.settings;
  return s.crashed || (s.detected && s.confidence >= set.threshold) ||
         static_cast<double>(s.steps) * set.time_step >= set.max_time;
}

bool VictimSearchModel::is_terminal(const State& s) const { return ends(s) || explored_; }

VictimSearchModel::Observation VictimSearchModel::observe(const State& next, Move a,
                                                          Rng& rng) const {
  const SearchSettings& set = problem_.settings;
  Observation o;
  o.x = next.x;
  o.y = next.y;
  o.z = next.z;
  o.detected = next.detected;
  if (next.detected) {
    o.victim_x = next.victim_x + set.victim_position_noise * standard_normal(rng);
    o.victim_y = next.victim_y + set.victim_position_noise * standard_normal(rng);
    o.confidence = next.confidence;
  }
  o.obstacle_ahead = next.crashed || obstacle_ahead({next.x, next.y, next.z}, a, next.sweep_at);
  return o;
}

VictimSearchModel::State VictimSearchModel::next_state(const State& s, Move a, Rng& rng) const {
  const SearchSettings& set = problem_.settings;
  State next = s;
  next.steps = s.steps + 1;
  const Eigen::Vector3d here{s.x, s.y, s.z};
  Eigen::Vector3d target;
  if (a == Move::sweep && !sweep_length_.empty()) {
    const SweepMove move = sweep_move(here, s.sweep_at);
    target = move.setpoint;
    next.sweep_at = move.sweep_at;
    next.out_of_region = false;
  } else {
    target = setpoint(here, a);
    next.out_of_region = !target.allFinite();
    if (next.out_of_region) target = here;  // the geofence holds the UAV
  }
  if (set.position_noise > 0.0) {
    target.x() += set.position_noise * standard_normal(rng);
    target.y() += set.position_noise * standard_normal(rng);
    target.z() += set.position_noise * standard_normal(rng);
  }
  target.z() = std::clamp(target.z(), set.z_min, set.z_max);
  next.x = target.x();
  next.y = target.y();
  next.z = target.z();
  next.crashed =
      !problem_.occupancy.empty() && problem_.occupancy.path_blocked(here, target, keep_off(here));
  next = arrive(next, here, a);
  if (next.detected && set.miss_probability > 0.0 && uniform01(rng) < set.miss_probability) {
    next.detected = false;
    next.confidence = 0.0;
  }
  return next;
}

VictimSearchModel::State VictimSearchModel::arrive(State s, const Eigen::Vector3d& from,
                                                   Move a) const {
  s = with_detection(s);
  if (a == Move::sweep && !s.detected && s.victim_present && !s.crashed &&
      sees(from, {s.x, s.y, s.z}, a, {s.victim_x, s.victim_y})) {
    // Seen on the way and left behind: detected, at the confidence of here.
    s.detected = true;
    s.confidence = modelled_confidence(s);
  }
  return s;
}

double VictimSearchModel::reward(const State& /*s*/, Move a, const State& next) const {
  const SearchSettings& set = problem_.settings;
  RewardInputs in;
  in.crashed = next.crashed;
  in.out_of_region = next.out_of_region;
  in.detected = next.detected;
  in.altitude = next.z;
  in.z_min = set.z_min;
  in.z_max = set.z_max;
  in.confidence = next.confidence;
  in.threshold = set.threshold;
  in.action_is_down = a == Move::down;
  in.survey_span = survey_span_;
  if (!next.crashed && !next.out_of_region && !next.detected) {
    // Only the exploration branch reads these. Without a victim there is no
    // distance to pay for; with a survey path neither: averaged over a
    // belief spread across the area, line 14 draws the UAV off the path to
    // the belief's middle, and the heuristic values the search instead.
    in.victim_distance = next.victim_present && sweep_length_.empty()
                             ? std::abs(next.x - next.victim_x) + std::abs(next.y - next.victim_y)
                             : 0.0;
    in.overlap = problem_.seen->overlap(footprint_at({next.x, next.y, next.z}));
  }
  return sar::reward(set.reward, in);
}

Step<VictimSearchModel::State, VictimSearchModel::Observation> VictimSearchModel::step(
    const State& s, Move a, Rng& rng) const {
  State next = next_state(s, a, rng);
  Observation o = observe(next, a, rng);
  const double r = reward(s, a, next);
  const bool terminal = is_terminal(next);
  return {std::move(next), std::move(o), r, terminal};
}

// ---- model changes ----

void VictimSearchModel::apply_change(const Change& change) {
  if (const auto* obstacle = std::get_if<ObstacleFound>(&change)) {
    add_obstacle(*obstacle);
  } else {
    add_seen(std::get<GroundSeen>(change));
  }
}

void VictimSearchModel::add_obstacle(const ObstacleFound& change) {
  const Box& box = change.box;
  const std::string where =
      "ObstacleFound" + (box.name.empty() ? std::string() : " '" + box.name + "'") + ".box";
  // Validates the corners and the map's range before anything changes.
  (void)problem_.occupancy.box_voxels(box, where);
  // The UAV flies inside the area (noise may carry it a few centimetres
  // out); a box that cannot come within its radius of the area's bounding
  // box is a mistake of the caller's frame, not an obstacle of this search.
  const double reach = problem_.settings.uav_radius;
  const bool away = box.max.x() < area_min_.x() - reach || box.min.x() > area_max_.x() + reach ||
                    box.max.y() < area_min_.y() - reach || box.min.y() > area_max_.y() + reach;
  if (away) {
    detail::raise<InvalidArgument>(
        where + ": " + detail::format_point(box.min) + " to " + detail::format_point(box.max) +
        " lies outside the survey area (x in [" + detail::format_number(area_min_.x()) + ", " +
        detail::format_number(area_max_.x()) + "], y in [" + detail::format_number(area_min_.y()) +
        ", " + detail::format_number(area_max_.y()) + "]) widened by the UAV's radius");
  }
  // A new map: copies of this model keep the tree they share.
  problem_.occupancy = problem_.occupancy.with_box(box, where);
}

void VictimSearchModel::add_seen(const GroundSeen& change) {
  const Footprint& f = change.footprint;
  for (std::size_t i = 0; i < f.corners.size(); ++i) {
    if (!f.corners[i].allFinite()) {
      detail::raise<InvalidArgument>("GroundSeen.footprint.corners[" + std::to_string(i) +
                                     "]: must be finite, got " +
                                     detail::format_point(f.corners[i]));
    }
  }
  if (problem_.seen->cells_under(f) == 0) {
    detail::raise<InvalidArgument>(
        "GroundSeen.footprint: " + detail::format_point(f.corners[0]) + ", " +
        detail::format_point(f.corners[1]) + ", " + detail::format_point(f.corners[2]) + ", " +
        detail::format_point(f.corners[3]) + " covers no cell of the survey area");
  }
  // Copy on write: the map the model was given (and copies of the model)
  // keep what they had.
  auto seen = std::make_shared<FootprintMap>(*problem_.seen);
  seen->mark_seen(f);
  const bool explored = problem_.settings.coverage_ends_search() &&
                        seen->seen_cells() == seen->area_cells();
  problem_.seen = std::move(seen);
  explored_ = explored;
}

Affected VictimSearchModel::affected(const Change& change, const State& s) const {
  if (const auto* obstacle = std::get_if<ObstacleFound>(&change)) {
    return obstacle_affects(*obstacle, s);
  }
  return seen_affects(std::get<GroundSeen>(change), s);
}

Affected VictimSearchModel::obstacle_affects(const ObstacleFound& change, const State& s) const {
  const SearchSettings& set = problem_.settings;
  // The new voxels fill this block exactly, so the distance to it is the
  // distance to the nearest new voxel.
  const VoxelBlock block = problem_.occupancy.box_voxels(change.box, "ObstacleFound.box");
  const double r = set.uav_radius + contact_slack(problem_.occupancy.resolution());
  const double r2 = r * r;
  // Moves keep off by up to the clearance more (keep_off()).
  const double reach = r + set.clearance;
  const double reach2 = reach * reach;
  const Eigen::Vector3d p{s.x, s.y, s.z};
  // The displacements of the six moves (hover is the point itself).
  const Eigen::Vector3d forward = displacement(Move::forward, s.z);
  const Eigen::Vector3d right = displacement(Move::right, s.z);
  const Eigen::Vector3d climb{0.0, 0.0, set.climb_step};
  const double margin = kNoiseReach * set.position_noise;
  // Most states are far from the change: the box around every move and the
  // noise, and nothing else, rules them out.
  const Eigen::Vector3d all = forward.cwiseAbs().cwiseMax(right.cwiseAbs()).cwiseMax(climb) +
                              Eigen::Vector3d::Constant(margin);
  // A sweep flies from p to its setpoint, which may lie farther.
  const bool sweep = !sweep_length_.empty();
  const Eigen::Vector3d sweep_to = sweep ? sweep_move(p, s.sweep_at).setpoint : p;
  const Eigen::Vector3d widen_all = Eigen::Vector3d::Constant(margin);
  const bool near_moves = box_distance2(p - all, p + all, block.min, block.max) <= reach2;
  const bool near_sweep =
      sweep && box_distance2(p.cwiseMin(sweep_to) - widen_all, p.cwiseMax(sweep_to) + widen_all,
                             block.min, block.max) <= reach2;
  if (!near_moves && !near_sweep) return Affected::none;

  // Every arrival here flies a path that ends within the radius: a crash.
  if (!s.crashed && box_distance2(p, p, block.min, block.max) <= r2) return Affected::deleted;
  const std::array<Eigen::Vector3d, 7> moves = {forward, -forward, right,        -right,
                                                 climb,   -climb,   sweep_to - p};
  // Whether some move's segment, its bounding box widened by `widening`,
  // comes within reach of the block.
  const auto reaches = [&](double widening) {
    const Eigen::Vector3d widen = Eigen::Vector3d::Constant(widening);
    for (const Eigen::Vector3d& d : moves) {
      const Eigen::Vector3d end = p + d;
      if (box_distance2(p.cwiseMin(end) - widen, p.cwiseMax(end) + widen, block.min, block.max) <=
          reach2) {
        return true;
      }
    }
    return false;
  };
  Affected flags = Affected::none;
  // o_obs of an arrival in s: the action's full displacement, no noise (a
  // crashed arrival reports an obstacle whatever the map).
  if (!s.crashed && reaches(0.0)) flags |= Affected::observation;
  // A step from s: the setpoint (or s itself, held) plus the noise, its
  // altitude clamped towards s's; the path may now crash, paid r_crash.
  if (!is_terminal(s) && reaches(margin)) {
    flags |= Affected::transition | Affected::reward;
  }
  return flags;
}

Affected VictimSearchModel::seen_affects(const GroundSeen& change, const State& s) const {
  // Terminal by its own flags and time: no step leaves it, before or after.
  if (ends(s)) return Affected::none;
  // The map covers the area now: s is terminal (if the map covered it before
  // the change, s was terminal then too, and a repair finds nothing to do).
  if (explored_) return Affected::transition | Affected::heuristic;

  const SearchSettings& set = problem_.settings;
  // The cells the change marked have centres in its footprint's bounding box
  // (or under its centre, within half a cell); the cells a next footprint's
  // eps reads, likewise. They can meet only if the boxes come within a cell.
  const Footprint& f = change.footprint;
  Eigen::Vector2d changed_low = f.corners[0];
  Eigen::Vector2d changed_high = f.corners[0];
  for (const Eigen::Vector2d& c : f.corners) {
    changed_low = changed_low.cwiseMin(c);
    changed_high = changed_high.cwiseMax(c);
  }
  const double cell = 1.01 * problem_.seen->cell_size();

  // The next positions: one horizontal move, or a climb step (clamped to the
  // limits), plus the noise; their footprints scale with the altitude.
  const double margin = kNoiseReach * set.position_noise;
  const Eigen::Vector3d forward = displacement(Move::forward, s.z);
  const Eigen::Vector3d right = displacement(Move::right, s.z);
  const Eigen::Vector2d reach{std::max(std::abs(forward.x()), std::abs(right.x())) + margin,
                              std::max(std::abs(forward.y()), std::abs(right.y())) + margin};
  const double z_low = std::clamp(s.z - set.climb_step - margin, set.z_min, set.z_max);
  const double z_high = std::clamp(s.z + set.climb_step + margin, set.z_min, set.z_max);
  const Eigen::Vector2d here{s.x, s.y};
  Eigen::Vector2d next_low = here - reach + (z_low * unit_low_).cwiseMin(z_high * unit_low_);
  Eigen::Vector2d next_high = here + reach + (z_low * unit_high_).cwiseMax(z_high * unit_high_);
  if (!sweep_length_.empty()) {
    // A sweep's footprint at its setpoint, at z_max.
    const Eigen::Vector2d to = sweep_move({s.x, s.y, s.z}, s.sweep_at).setpoint.head<2>();
    const Eigen::Vector2d noise = Eigen::Vector2d::Constant(margin);
    next_low = next_low.cwiseMin(to - noise + set.z_max * unit_low_);
    next_high = next_high.cwiseMax(to + noise + set.z_max * unit_high_);
  }
  const bool meets =
      next_low.x() <= changed_high.x() + cell && next_high.x() >= changed_low.x() - cell &&
      next_low.y() <= changed_high.y() + cell && next_high.y() >= changed_low.y() - cell;
  return meets ? Affected::reward : Affected::none;
}

bool VictimSearchModel::clear_at(const Eigen::Vector3d& p) const {
  const double r =
      problem_.settings.uav_radius + 2.0 * contact_slack(problem_.occupancy.resolution());
  return !problem_.occupancy.collides(p, r);
}

VictimSearchModel::State VictimSearchModel::relocate(const State& s, Rng& /*rng*/) const {
  const SearchSettings& set = problem_.settings;
  const Eigen::Vector3d p{s.x, s.y, s.z};
  if (problem_.occupancy.empty() || clear_at(p)) return s;
  const double res = problem_.occupancy.resolution();
  const auto moved = [&](const Eigen::Vector3d& to) {
    State out = s;
    out.x = to.x();
    out.y = to.y();
    out.z = to.z();
    out.crashed = false;
    return with_detection(out);
  };

  // Straight up or down, nearest first, the limits included.
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector3d best_at = p;
  const double z_span = set.z_max - set.z_min;
  for (double dz = res; dz < z_span + res; dz += res) {
    for (const double z : {std::min(s.z + dz, set.z_max), std::max(s.z - dz, set.z_min)}) {
      const Eigen::Vector3d candidate{s.x, s.y, z};
      const double d = std::abs(z - s.z);
      if (d > 0.0 && d < best && clear_at(candidate)) {
        best = d;
        best_at = candidate;
      }
    }
    if (best < std::numeric_limits<double>::infinity()) break;
  }
  // Sideways at this altitude, ring by ring on the map's grid about the
  // UAV, while a ring can still be nearer than the best so far.
  const double extent = (area_max_ - area_min_).maxCoeff() + 2.0 * res;
  const auto rings = static_cast<int>(std::ceil(extent / res));
  const auto consider = [&](int i, int j) {
    const Eigen::Vector3d candidate{s.x + i * res, s.y + j * res, s.z};
    const double d = (candidate - p).norm();
    if (d < best && inside_area(candidate.head<2>()) && clear_at(candidate)) {
      best = d;
      best_at = candidate;
    }
  };
  for (int k = 1; k <= rings && static_cast<double>(k) * res < best; ++k) {
    for (int i = -k; i <= k; ++i) {
      consider(i, -k);
      consider(i, k);
    }
    for (int j = -k + 1; j < k; ++j) {
      consider(-k, j);
      consider(k, j);
    }
  }
  if (best < std::numeric_limits<double>::infinity()) return moved(best_at);
  State crashed = s;
  crashed.crashed = true;
  return with_detection(crashed);
}

double VictimSearchModel::heuristic_value(const State& s) const {
  if (is_terminal(s)) return 0.0;
  const SearchSettings& set = problem_.settings;
  const RewardConstants& k = set.reward;
  const double gamma = set.discount;
  const double remaining =
      std::max(0.0, std::ceil(set.max_time / set.time_step - 1e-9) - static_cast<double>(s.steps));
  const auto lowness = [&](double z) { return 1.0 - (z - set.z_min) / (set.z_max - set.z_min); };

  if (!s.victim_present) return k.action * geometric_sum(gamma, remaining);

  // Over a detected victim: descend k climb steps (stopping early with the
  // confirmation bonus if the modelled confidence reaches zeta), then hover
  // there until t_max; the best k. Algorithm 1 pays r_dtc every detected
  // step, so hovering low without confirming can be worth more than
  // confirming (see docs/SAR.md); the estimate takes whichever is larger.
  const auto detected_value = [&](double z, double horizontal, double steps_left) {
    const auto paid = [&](double altitude) { return k.detection * (1.0 + lowness(altitude)); };
    double best = paid(z) * geometric_sum(gamma, steps_left);  // k = 0
    double sum = 0.0;
    double weight = 1.0;
    double altitude = z;
    for (double j = 1; j <= steps_left && altitude > set.z_min; ++j) {
      altitude = std::max(set.z_min, altitude - set.climb_step);
      if (confidence_.predict(horizontal, altitude) >= set.threshold) {
        best = std::max(best, sum + weight * (paid(altitude) + k.confirmation));
        break;
      }
      sum += weight * paid(altitude);
      weight *= gamma;
      best = std::max(best, sum + weight * paid(altitude) * geometric_sum(gamma, steps_left - j));
    }
    return best;
  };
  if (s.detected) {
    const double horizontal = std::abs(s.x - s.victim_x) + std::abs(s.y - s.victim_y);
    return detected_value(s.z, horizontal, remaining);
  }

  // Not yet seen: fly at the top altitude along the body axes until the
  // victim is inside the footprint, paying the action and distance costs.
  const double c = std::cos(set.yaw);
  const double sn = std::sin(set.yaw);
  const double dx = s.victim_x - s.x;
  const double dy = s.victim_y - s.y;
  const double body_x = std::abs(c * dx + sn * dy);
  const double body_y = std::abs(-sn * dx + c * dy);
  const double keep = 1.0 - set.overlap;
  const double half_w = 0.5 * extent_at_top_.width();
  const double half_l = 0.5 * extent_at_top_.length();
  const double nx = std::max(0.0, std::ceil((body_x - half_w) / (extent_at_top_.width() * keep)));
  const double ny = std::max(0.0, std::ceil((body_y - half_l) / (extent_at_top_.length() * keep)));
  double steps_to_see = nx + ny;
  if (!sweep_length_.empty()) {
    // With a survey path, the value of flying it on until the victim comes
    // into view, where it lies ahead on the path: a policy the UAV can fly
    // without knowing where the victim is, unlike the straight line above,
    // whose mean over a spread belief draws the UAV to the belief's middle.
    // A UAV off the path (after a detour) flies back to it first.
    const double reached = sweep_reaches({s.victim_x, s.victim_y}, s.sweep_at);
    if (reached >= 0.0) {
      const double away = (sweep_point(s.sweep_at).head<2>() - Eigen::Vector2d(s.x, s.y)).norm();
      const double back =
          away <= kOnPath * set.sweep_step ? 0.0 : std::ceil(away / set.sweep_step);
      steps_to_see =
          back + std::max(1.0, std::ceil((reached - s.sweep_at) / set.sweep_step - 1e-9));
    }
  }
  const double n = std::min(steps_to_see, remaining);
  double value = 0.0;
  double weight = 1.0;
  const double d0 = std::abs(dx) + std::abs(dy);
  // Line 14's distance cost on the way (not paid with a survey path).
  const double pull = sweep_length_.empty() ? k.detection : 0.0;
  for (double i = 0; i < n; ++i) {
    const double d = d0 * (1.0 - (i + 1.0) / std::max(n, 1.0));
    value += weight * (k.action - pull * (1.0 - std::pow(0.5, 4.0 * d / survey_span_)));
    weight *= gamma;
  }
  if (n >= remaining) return value;
  return value + weight * detected_value(set.z_max, 0.0, remaining - n);
}

SearchObservationKey VictimSearchModel::observation_key(const Observation& o) const {
  const SearchSettings& set = problem_.settings;
  // Nearest multiple of the bucket, so that a UAV held at z_max by the
  // geofence (16.0, 15.95, ...) stays in one bucket.
  const auto cell = [](double value, double size) {
    return static_cast<std::int32_t>(std::lround(value / size));
  };
  SearchObservationKey key;
  key.x = cell(o.x, set.position_bucket);
  key.y = cell(o.y, set.position_bucket);
  key.z = cell(o.z, set.position_bucket);
  key.detected = o.detected;
  key.obstacle_ahead = o.obstacle_ahead;
  if (o.detected) {
    key.victim_x = cell(o.victim_x, set.victim_bucket);
    key.victim_y = cell(o.victim_y, set.victim_bucket);
    key.confidence = cell(o.confidence, set.confidence_bucket);
  }
  return key;
}

RewardRange VictimSearchModel::reward_range() const {
  const RewardConstants& k = problem_.settings.reward;
  // Exploration: the action cost, up to r_dtc for lowness and for distance
  // (each term is in [0, r_dtc]), and r_fov * eps with eps in [0, 1].
  const double explore_low = k.action - 2.0 * std::abs(k.detection) - std::abs(k.overlap);
  const double explore_high = k.action + 2.0 * std::abs(k.detection) + std::abs(k.overlap);
  const double detect_low = -2.0 * std::abs(k.detection) - std::abs(k.confirmation);
  const double detect_high = 2.0 * std::abs(k.detection) + std::abs(k.confirmation);
  return {std::min({k.crash, k.out_of_region, explore_low, detect_low}),
          std::max({k.crash, k.out_of_region, explore_high, detect_high})};
}

double VictimSearchModel::observation_likelihood(const State& next, Move a,
                                                 const Observation& o) const {
  const SearchSettings& set = problem_.settings;
  if (o.detected != next.detected) return 0.0;
  const bool ahead = next.crashed || obstacle_ahead({next.x, next.y, next.z}, a, next.sweep_at);
  if (ahead != o.obstacle_ahead) return 0.0;
  // The key's cells blur an observation by up to a bucket; the spread is the
  // noise plus half a bucket so that a particle in the next cell still counts.
  const double position_sd = set.position_noise + 0.5 * set.position_bucket;
  double w = gaussian_weight(o.x - next.x, position_sd) *
             gaussian_weight(o.y - next.y, position_sd) *
             gaussian_weight(o.z - next.z, position_sd);
  if (o.detected) {
    const double victim_sd = set.victim_position_noise + 0.5 * set.victim_bucket;
    w *= gaussian_weight(o.victim_x - next.victim_x, victim_sd) *
         gaussian_weight(o.victim_y - next.victim_y, victim_sd) *
         gaussian_weight(o.confidence - next.confidence, set.confidence_noise);
  }
  return w;
}

std::vector<VictimSearchModel::State> VictimSearchModel::generate_particles(
    std::span<const State> previous, Move a, const Observation& o, std::size_t count,
    Rng& rng) const {
  const SearchSettings& set = problem_.settings;
  std::vector<State> out;
  out.reserve(count);
  constexpr int kTries = 64;
  for (std::size_t i = 0; i < count; ++i) {
    const State base = previous.empty() ? sample_initial_state(rng)
                                        : previous[uniform_index(rng, previous.size())];
    State s = base;
    s.steps = base.steps + 1;
    const Eigen::Vector3d from{base.x, base.y, base.z};
    const bool sweep = a == Move::sweep && !sweep_length_.empty();
    s.out_of_region = !sweep && !setpoint(from, a).allFinite();
    if (sweep) s.sweep_at = sweep_move(from, base.sweep_at).sweep_at;
    s.x = o.x + set.position_noise * standard_normal(rng);
    s.y = o.y + set.position_noise * standard_normal(rng);
    s.z = std::clamp(o.z + set.position_noise * standard_normal(rng), set.z_min, set.z_max);
    s.crashed = false;
    const Eigen::Vector3d to{s.x, s.y, s.z};
    bool placed = false;
    bool missed = false;
    for (int t = 0; t < kTries && !placed; ++t) {
      if (o.detected) {
        s.victim_present = true;
        s.victim_x = o.victim_x + set.victim_position_noise * standard_normal(rng);
        s.victim_y = o.victim_y + set.victim_position_noise * standard_normal(rng);
        placed = sees(from, to, a, {s.victim_x, s.victim_y});
        continue;
      }
      // No detection: over the area (the search's prior), a fresh draw from
      // what the seen map leaves of the prior: the victim is static, so that
      // is its belief, and copies of a few previous particles would narrow
      // it step by step until ground never seen holds none. Otherwise (an
      // inspection) the victim of a previous particle (a fresh draw from the
      // prior without one). Either is kept where the camera did not look,
      // and where it did with the chance of a missed detection.
      const State& donor =
          t == 0 || previous.empty() ? base : previous[uniform_index(rng, previous.size())];
      s.victim_present = donor.victim_present;
      if (!donor.victim_present) {
        s.victim_x = 0.0;
        s.victim_y = 0.0;
        placed = true;
        continue;
      }
      const bool fresh = previous.empty() || problem_.prior.kind == VictimPrior::Kind::area;
      const Eigen::Vector2d v =
          fresh ? sample_victim(rng) : Eigen::Vector2d(donor.victim_x, donor.victim_y);
      s.victim_x = v.x();
      s.victim_y = v.y();
      placed = !sees(from, to, a, v);
      if (!placed && set.miss_probability > 0.0 && uniform01(rng) < set.miss_probability) {
        placed = true;
        missed = true;
      }
    }
    if (!placed && !o.detected && problem_.prior.absent_probability > 0.0) {
      // Nowhere left for a victim the camera has not seen: it is not there.
      s.victim_present = false;
      s.victim_x = 0.0;
      s.victim_y = 0.0;
      placed = true;
    }
    if (!placed) continue;
    s = arrive(s, from, a);
    if (missed) {
      s.detected = false;
      s.confidence = 0.0;
    }
    if (s.detected == o.detected) out.push_back(s);
  }
  return out;
}

}  // namespace abt::sar

namespace {

std::size_t hash_one(double value) {
  // + 0.0 makes -0.0 and 0.0 (which compare equal) hash alike.
  return std::hash<std::uint64_t>{}(std::bit_cast<std::uint64_t>(value + 0.0));
}

template <class T>
requires std::is_integral_v<T> std::size_t hash_one(T value) { return std::hash<T>{}(value); }

/// One hash of all the members of a model type.
template <class... T>
std::size_t hash_all(const T&... values) {
  std::size_t seed = 0;
  (abt::hash_combine(seed, hash_one(values)), ...);
  return seed;
}

}  // namespace

std::size_t std::hash<abt::sar::SearchState>::operator()(
    const abt::sar::SearchState& s) const noexcept {
  return hash_all(s.x, s.y, s.z, s.victim_x, s.victim_y, s.confidence, s.steps, s.sweep_at,
                  s.crashed, s.out_of_region, s.detected, s.victim_present);
}

std::size_t std::hash<abt::sar::SearchObservation>::operator()(
    const abt::sar::SearchObservation& o) const noexcept {
  return hash_all(o.x, o.y, o.z, o.detected, o.victim_x, o.victim_y, o.confidence,
                  o.obstacle_ahead);
}

std::size_t std::hash<abt::sar::SearchObservationKey>::operator()(
    const abt::sar::SearchObservationKey& k) const noexcept {
  return hash_all(k.x, k.y, k.z, k.victim_x, k.victim_y, k.confidence, k.detected,
                  k.obstacle_ahead);
}
