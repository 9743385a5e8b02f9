#pragma once
/// The simulated world of a mission: the truth the planner does not see. It
/// holds the victim (or none), the obstacles, the objects the detector
/// mistakes for people (look-alikes), the wind, and the GNSS error of the
/// position the autopilot reports. Everything random comes from the world's
/// own generator, seeded per run, so a run is reproducible.
///
/// Wind: each run draws a mean wind speed uniformly from the configured range
/// (the paper's trials flew in 6 to 24 km/h). Gusts are an Ornstein-Uhlenbeck
/// process per horizontal axis with the configured correlation time and a
/// standard deviation proportional to the mean speed. The gust velocity pushes
/// the UAV (the autopilot corrects it) and shakes the camera: the shake is an
/// angle proportional to the gust speed, which degrades detection.
///
/// GNSS: the reported position is the true one plus an Ornstein-Uhlenbeck
/// error per axis (a slowly wandering bias, as an uncorrected GNSS receiver
/// shows), with the configured standard deviation and correlation time.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "abt/random.hpp"
#include "abt/sar/occupancy.hpp"

namespace abt::sar {

/// How high above the ground the world samples the victim's body (m): its
/// sight lines to the camera start there, and a victim site is inside an
/// obstacle when the occupancy map is occupied at that height.
inline constexpr double kVictimBodyHeight = 0.1;

/// Something on the ground the detector may report as a person (the car of
/// the paper's trial): a disc of `radius` about `centre`.
struct LookAlike {
  std::string name;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 1.0;
};

/// A named place for the victim (the paper's L1 and L2).
struct VictimSite {
  std::string name;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
};

struct WindSettings {
  double min_speed = 1.67;        ///< m/s: lowest mean wind of a run (6 km/h)
  double max_speed = 6.67;        ///< m/s: highest (24 km/h)
  double gust_fraction = 0.35;    ///< gust sd as a share of the run's mean speed
  double correlation_time = 2.0;  ///< s: gust process
  double push = 0.15;             ///< velocity disturbance (m/s) per m/s of gust
  double shake_deg = 0.6;         ///< camera shake (deg) per m/s of gust
  /// Throws abt::InvalidArgument naming the field after `where` for a
  /// negative or non-finite value, or min_speed > max_speed.
  void validate(const std::string& where = "wind") const;
};

struct GnssSettings {
  double horizontal_sd = 0.6;      ///< m, per axis
  double vertical_sd = 0.4;        ///< m
  double correlation_time = 30.0;  ///< s
  void validate(const std::string& where = "gnss") const;
};

/// The world's configuration (the scenario's `world` section).
struct WorldSettings {
  std::vector<VictimSite> sites;       ///< L1, L2, ...
  std::vector<LookAlike> look_alikes;  ///< the car, ...
  WindSettings wind;
  GnssSettings gnss;
  double victim_length = 1.7;  ///< m: the victim lies along y (used for occlusion)
  double victim_width = 0.5;   ///< m
  /// A reported victim within this distance of the truth is a true positive.
  double match_radius = 3.0;
  void validate(const std::string& where = "world") const;
  /// The site called `name`; throws abt::InvalidArgument listing the known
  /// names when there is none.
  [[nodiscard]] const VictimSite& site(const std::string& name) const;
};

class SimulatedWorld {
 public:
  /// `victim`: where the victim lies (nullopt: nobody to find). Throws
  /// abt::InvalidArgument for invalid settings or a non-finite victim.
  SimulatedWorld(WorldSettings settings, OccupancyMap occupancy,
                 std::optional<Eigen::Vector2d> victim, std::uint64_t seed);

  /// Advances the wind and GNSS processes by `dt` seconds (exact OU steps);
  /// dt = 0 changes nothing. Throws abt::InvalidArgument for a negative or
  /// non-finite dt.
  void advance(double dt);

  [[nodiscard]] double time() const { return time_; }
  [[nodiscard]] double mean_wind_speed() const { return mean_wind_; }
  /// The gust velocity now (m/s, horizontal, z = 0).
  [[nodiscard]] Eigen::Vector3d gust() const;
  /// The velocity the wind adds to the UAV now (push * gust).
  [[nodiscard]] Eigen::Vector3d disturbance() const;
  /// The camera's shake angle now (rad, >= 0).
  [[nodiscard]] double shake() const;
  /// The GNSS error now (reported = true + error).
  [[nodiscard]] const Eigen::Vector3d& gnss_error() const { return gnss_error_; }
  [[nodiscard]] Eigen::Vector3d reported(const Eigen::Vector3d& truth) const {
    return truth + gnss_error_;
  }

  [[nodiscard]] const std::optional<Eigen::Vector2d>& victim() const { return victim_; }
  [[nodiscard]] const WorldSettings& settings() const { return settings_; }
  [[nodiscard]] const OccupancyMap& occupancy() const { return occupancy_; }
  /// The share of the victim's body (sample points along its length and
  /// width) with a clear line of sight to `camera` through the occupancy map:
  /// 1 in the open, less beside the tree. 0 without a victim. The body is
  /// sampled at the centres of a 5 (along) x 3 (across) grid, 0.1 m above
  /// the ground, so the share moves in fifteenths. Throws
  /// abt::InvalidArgument for a non-finite camera position.
  [[nodiscard]] double victim_visibility(const Eigen::Vector3d& camera) const;
  /// Whether a UAV of `radius` at `position` touches an obstacle.
  [[nodiscard]] bool collides(const Eigen::Vector3d& position, double radius) const;

  /// The world's generator (the detector draws its frames from it).
  Rng& rng() { return rng_; }

 private:
  WorldSettings settings_;
  OccupancyMap occupancy_;
  std::optional<Eigen::Vector2d> victim_;
  Rng rng_;
  double time_ = 0.0;
  double mean_wind_ = 0.0;
  Eigen::Vector2d gust_ = Eigen::Vector2d::Zero();
  Eigen::Vector3d gnss_error_ = Eigen::Vector3d::Zero();
};

}  // namespace abt::sar
