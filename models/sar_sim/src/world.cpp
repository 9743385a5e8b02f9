#include "abt/sar/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <string>
#include <utility>

#include "abt/errors.hpp"
#include "abt/sar/detail/format.hpp"

namespace abt::sar {
namespace {

/// The victim's body as the visibility test samples it: a grid of points
/// along its length (y) and width (x), at cell centres so that each stands
/// for the same share of the body, a little above the ground so that the
/// ground itself never blocks a ray.
constexpr int kLengthSamples = 5;
constexpr int kWidthSamples = 3;
constexpr double kBodyHeight = kVictimBodyHeight;

[[noreturn]] void reject(const std::string& field, const std::string& why, double got) {
  detail::raise<InvalidArgument>(field + ": " + why + ", got " + detail::format_number(got));
}

void require_non_negative(const std::string& where, const char* field, double value) {
  if (!std::isfinite(value) || value < 0.0) {
    reject(where + "." + field, "must be finite and non-negative", value);
  }
}

void require_positive(const std::string& where, const char* field, double value) {
  if (!std::isfinite(value) || !(value > 0.0)) {
    reject(where + "." + field, "must be finite and positive", value);
  }
}

void require_finite_point(const std::string& field, const Eigen::Vector2d& point) {
  if (!point.allFinite()) {
    detail::raise<InvalidArgument>(field + ": must be finite, got " + detail::format_point(point));
  }
}

/// One exact step of a zero-mean Ornstein-Uhlenbeck process of stationary
/// standard deviation `sd` and correlation time `tau` over `dt`: the value
/// decays by exp(-dt / tau) and gains the variance that keeps it stationary.
double ou_step(Rng& rng, double value, double sd, double tau, double dt) {
  const double decay = std::exp(-dt / tau);
  const double fresh = std::sqrt(-std::expm1(-2.0 * dt / tau));  // sqrt(1 - decay^2)
  return decay * value + sd * fresh * standard_normal(rng);
}

}  // namespace

void WindSettings::validate(const std::string& where) const {
  require_non_negative(where, "min_speed", min_speed);
  require_non_negative(where, "max_speed", max_speed);
  if (max_speed < min_speed) {
    reject(where + ".max_speed",
           "must be at least min_speed (" + detail::format_number(min_speed) + ")", max_speed);
  }
  require_non_negative(where, "gust_fraction", gust_fraction);
  require_positive(where, "correlation_time", correlation_time);
  require_non_negative(where, "push", push);
  require_non_negative(where, "shake_deg", shake_deg);
}

void GnssSettings::validate(const std::string& where) const {
  require_non_negative(where, "horizontal_sd", horizontal_sd);
  require_non_negative(where, "vertical_sd", vertical_sd);
  require_positive(where, "correlation_time", correlation_time);
}

void WorldSettings::validate(const std::string& where) const {
  for (std::size_t i = 0; i < sites.size(); ++i) {
    const std::string at = where + ".sites[" + std::to_string(i) + "]";
    if (sites[i].name.empty()) detail::raise<InvalidArgument>(at + ".name: must not be empty");
    for (std::size_t j = 0; j < i; ++j) {
      if (sites[j].name == sites[i].name) {
        detail::raise<InvalidArgument>(at + ".name: '" + sites[i].name +
                                       "' is already the name of sites[" + std::to_string(j) + "]");
      }
    }
    require_finite_point(at + ".position", sites[i].position);
  }
  for (std::size_t i = 0; i < look_alikes.size(); ++i) {
    const std::string at = where + ".look_alikes[" + std::to_string(i) + "]";
    require_finite_point(at + ".centre", look_alikes[i].centre);
    require_positive(at, "radius", look_alikes[i].radius);
  }
  wind.validate(where + ".wind");
  gnss.validate(where + ".gnss");
  require_positive(where, "victim_length", victim_length);
  require_positive(where, "victim_width", victim_width);
  require_positive(where, "match_radius", match_radius);
}

const VictimSite& WorldSettings::site(const std::string& name) const {
  const auto found =
      std::find_if(sites.begin(), sites.end(), [&](const VictimSite& s) { return s.name == name; });
  if (found != sites.end()) return *found;
  std::string known;
  for (const VictimSite& s : sites) known += (known.empty() ? "" : ", ") + s.name;
  detail::raise<InvalidArgument>("WorldSettings::site: no victim site called '" + name + "' (" +
                                 (known.empty() ? "none are defined" : "known: " + known) + ")");
}

SimulatedWorld::SimulatedWorld(WorldSettings settings, OccupancyMap occupancy,
                               std::optional<Eigen::Vector2d> victim, std::uint64_t seed)
    : settings_(std::move(settings)),
      occupancy_(std::move(occupancy)),
      victim_(std::move(victim)),
      rng_(seed) {
  settings_.validate("world");
  if (victim_) require_finite_point("SimulatedWorld: victim", *victim_);
  // The run's mean wind, then both processes from their stationary laws, so
  // that a run looks the same whenever it is joined.
  mean_wind_ = uniform_real(rng_, settings_.wind.min_speed, settings_.wind.max_speed);
  const double gust_sd = settings_.wind.gust_fraction * mean_wind_;
  gust_ = {gust_sd * standard_normal(rng_), gust_sd * standard_normal(rng_)};
  const GnssSettings& gnss = settings_.gnss;
  gnss_error_ = {gnss.horizontal_sd * standard_normal(rng_),
                 gnss.horizontal_sd * standard_normal(rng_),
                 gnss.vertical_sd * standard_normal(rng_)};
}

void SimulatedWorld::advance(double dt) {
  if (!std::isfinite(dt) || dt < 0.0) {
    reject("SimulatedWorld::advance: dt", "must be finite and non-negative", dt);
  }
  if (dt == 0.0) return;
  const WindSettings& wind = settings_.wind;
  const double gust_sd = wind.gust_fraction * mean_wind_;
  for (int axis = 0; axis < 2; ++axis) {
    gust_[axis] = ou_step(rng_, gust_[axis], gust_sd, wind.correlation_time, dt);
  }
  const GnssSettings& gnss = settings_.gnss;
  for (int axis = 0; axis < 3; ++axis) {
    const double sd = axis < 2 ? gnss.horizontal_sd : gnss.vertical_sd;
    gnss_error_[axis] = ou_step(rng_, gnss_error_[axis], sd, gnss.correlation_time, dt);
  }
  time_ += dt;
}

Eigen::Vector3d SimulatedWorld::gust() const { return {gust_.x(), gust_.y(), 0.0}; }

Eigen::Vector3d SimulatedWorld::disturbance() const { return settings_.wind.push * gust(); }

double SimulatedWorld::shake() const {
  return settings_.wind.shake_deg * (std::numbers::pi / 180.0) * gust_.norm();
}

double SimulatedWorld::victim_visibility(const Eigen::Vector3d& camera) const {
  if (!victim_) return 0.0;
  if (!camera.allFinite()) {
    detail::raise<InvalidArgument>(
        "SimulatedWorld::victim_visibility: camera must be finite, got " +
        detail::format_point(camera));
  }
  int clear = 0;
  for (int i = 0; i < kLengthSamples; ++i) {
    const double along = ((i + 0.5) / kLengthSamples - 0.5) * settings_.victim_length;
    for (int j = 0; j < kWidthSamples; ++j) {
      const double across = ((j + 0.5) / kWidthSamples - 0.5) * settings_.victim_width;
      const Eigen::Vector3d point(victim_->x() + across, victim_->y() + along, kBodyHeight);
      if (!occupancy_.path_blocked(point, camera, 0.0)) ++clear;
    }
  }
  return static_cast<double>(clear) / (kLengthSamples * kWidthSamples);
}

bool SimulatedWorld::collides(const Eigen::Vector3d& position, double radius) const {
  return occupancy_.collides(position, radius);
}

}  // namespace abt::sar
