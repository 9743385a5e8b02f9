#pragma once
/// A search scenario: the survey area, the camera, the planner's constants,
/// the obstacles, the victim prior and the survey pattern, read from one YAML
/// file (the format is documented in
/// models/sar_flight/scenarios/paper_field_trial.yaml, which is also the
/// built-in default: the paper's field trial at SERF). The file's `world`
/// section describes the simulated world; this reader leaves it to the
/// simulator's (abt/sar/sim/scenario.hpp).
///
/// Every value is checked when the file is read; a bad one is reported with
/// the file, the line and the key, for example
///     trial.yaml:14:10: planner.z_min: must be below planner.z_max (16), got 18
/// So is a key given twice in one mapping, a survey polygon that is not a
/// simple polygon (abt/sar/polygon.hpp: crossing edges, a repeated corner,
/// collinear corners), and an obstacle beyond the camera's reach of the area
/// (beyond_camera_reach).

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "abt/sar/camera.hpp"
#include "abt/sar/geodesy.hpp"
#include "abt/sar/occupancy.hpp"
#include "abt/sar/victim_search.hpp"

namespace abt::sar {

/// The lawnmower survey of mission mode (Tab. survey_params_rgb).
struct SurveyPattern {
  double altitude = 16.0;  ///< m above ground
  double speed = 2.0;      ///< m/s
  double overlap = 0.3;    ///< overlap of neighbouring legs, in [0, 1)
};

struct Scenario {
  std::string name;
  std::string source;                 ///< the file read, or "<built-in>"
  std::vector<GeoPoint> corners;      ///< the survey polygon, WGS84; the first anchors the frame
  LocalFrame frame{GeoPoint{}};       ///< ENU at corners[0]
  std::vector<Eigen::Vector2d> area;  ///< the survey polygon in the local frame (m)
  GeoPoint home;                      ///< take-off position (p_u0)
  Eigen::Vector3d start = Eigen::Vector3d::Zero();  ///< where the planner starts, local (m)
  Camera camera = Camera::rgb();
  SearchSettings settings;
  double footprint_cell = 0.5;         ///< footprint map cell (m)
  Scene scene;                         ///< obstacle shapes
  std::filesystem::path octomap_file;  ///< an OctoMap file used instead of `scene`, if set
  OccupancyMap occupancy;              ///< built from `scene` or read from `octomap_file`
  VictimPrior prior;
  SurveyPattern survey;
};

/// Reads and checks a scenario file. Relative paths inside it (a `.plan`, an
/// OctoMap file) are taken relative to the file's folder. Throws
/// abt::InvalidArgument naming the file, line and key for anything malformed,
/// out of range or unknown.
[[nodiscard]] Scenario load_scenario(const std::filesystem::path& path);

/// The same from text; `source` names it in messages and `base` resolves
/// relative paths.
[[nodiscard]] Scenario parse_scenario(std::string_view yaml, std::string_view source,
                                      const std::filesystem::path& base = {});

/// The paper's field trial (models/sar_flight/scenarios/paper_field_trial.yaml,
/// compiled in).
[[nodiscard]] Scenario default_scenario();

/// The shipped default scenario's YAML text.
[[nodiscard]] std::string_view default_scenario_yaml();

/// How far past the survey area's edge the camera sees from above it: the
/// distance from the point below the UAV to the farthest corner of the
/// footprint at planner.z_max (m; 4.35 for the RGB camera at 16 m).
[[nodiscard]] double camera_reach(const Scenario& scenario);

/// The rule for obstacles and look-alikes placed outside the survey area.
/// Something on the ground that covers the rectangle [low, high] grown by
/// `radius` (local metres) is refused when its gap to the survey area's
/// bounding box is more than camera_reach(): from anywhere above the area the
/// camera cannot see it, it cannot hide the victim, and the UAV, which the
/// guard keeps inside the area, cannot fly into it, so it is almost surely a
/// coordinate mistake. Anything nearer, partly outside or beside the area is
/// accepted. Returns why ("lies 212.4 m outside the survey area's bounding
/// box, ..."), or nullopt when it is within reach.
[[nodiscard]] std::optional<std::string> beyond_camera_reach(const Scenario& scenario,
                                                             const Eigen::Vector2d& low,
                                                             const Eigen::Vector2d& high,
                                                             double radius = 0.0);

/// The planner's problem for a scenario: the victim prior over the whole
/// area (or as the scenario says) and the UAV at the scenario's start, with
/// a fresh footprint map of `footprint_cell`.
[[nodiscard]] SearchProblem make_problem(const Scenario& scenario);

}  // namespace abt::sar
