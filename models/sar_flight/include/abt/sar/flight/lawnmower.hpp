#pragma once
/// The survey of mission mode: a lawnmower (boustrophedon) over the survey
/// polygon at a fixed altitude, with legs spaced so that neighbouring camera
/// footprints overlap by the given share, as QGroundControl's Survey item
/// draws it; and its export to and import from a QGroundControl `.plan`.

#include <filesystem>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "abt/sar/camera.hpp"
#include "abt/sar/geodesy.hpp"

namespace abt::sar {

struct LawnmowerSettings {
  double altitude = 16.0;  ///< m above ground
  double overlap = 0.3;    ///< side overlap of neighbouring legs' footprints, in [0, 1)
  /// Legs run along this direction (rad, counter-clockwise from east); NaN:
  /// along the polygon's longest edge.
  double leg_angle = std::numeric_limits<double>::quiet_NaN();
  /// The UAV's yaw while it flies the survey (rad, counter-clockwise, as in
  /// camera.hpp): it turns the footprint, and so its width across the legs.
  double yaw = 0.0;
};

/// The waypoints (local frame, z = altitude) of a lawnmower covering the
/// polygon, two per leg:
/// - the legs run along `leg_angle`, or along the polygon's longest edge (the
///   first of equals);
/// - they are spaced s = w * (1 - overlap) apart, with w the width across the
///   legs of the camera's footprint (camera.hpp's project_footprint, so
///   footprint_extent, at the altitude and the yaw);
/// - with E the polygon's extent across the legs there are n = ceil(E / s)
///   of them (at least 1), centred on the extent: the first and the last lie
///   (E - (n - 1) s) / 2 inside the polygon's outermost corners, which is
///   more than 0 and at most s / 2, so that the strip the legs cover reaches
///   past the polygon on both sides by the same margin;
/// - each leg runs from the first to the last crossing of its line with the
///   polygon's boundary (across a notch of a non-convex polygon it passes
///   outside it, as QGroundControl's Survey does);
/// - the path enters at whichever end of the two outer legs is nearest the
///   polygon corner nearest `start`, and alternates direction leg by leg.
/// QGroundControl's Survey spaces and clips its transects the same way, but
/// lays its grid from an origin over 1000 m outside the polygon (the bounding
/// box's centre less half of (its larger side + 2000 m)), so that where the
/// outer transects fall is an accident of the polygon's size: it flies n or
/// n - 1 of them, and an outer gap can reach s. Centring keeps its best case.
/// Throws abt::InvalidArgument for a polygon of fewer than 3 corners, with a
/// non-finite corner or without area, an invalid camera, a non-positive
/// altitude, an overlap outside [0, 1), an infinite leg_angle, a non-finite
/// yaw or start, or more than 100000 legs.
[[nodiscard]] std::vector<Eigen::Vector3d> lawnmower(std::span<const Eigen::Vector2d> polygon,
                                                     const Camera& camera,
                                                     const LawnmowerSettings& settings,
                                                     const Eigen::Vector2d& start);

/// The length of a path through the points (m).
[[nodiscard]] double path_length(std::span<const Eigen::Vector3d> points);

/// Writes a QGroundControl plan (JSON, fileType "Plan", version 1) of the
/// mission as QGroundControl plans a multirotor survey: a NAV_TAKEOFF item
/// at `home` up to the first waypoint's altitude, a DO_CHANGE_SPEED item to
/// `speed`, the waypoints as NAV_WAYPOINT items, and NAV_RETURN_TO_LAUNCH
/// last; with the survey polygon as an inclusion geofence and `home` as the
/// planned home position. Altitudes are relative to home. Throws
/// abt::InvalidArgument naming the path when it cannot be written.
void write_mission_plan(const std::filesystem::path& path,
                        std::span<const Eigen::Vector3d> waypoints, const LocalFrame& frame,
                        std::span<const Eigen::Vector2d> polygon, const GeoPoint& home,
                        double speed);

/// The waypoints of a plan, local frame: every NAV_WAYPOINT (command 16)
/// SimpleItem in order, including those inside a survey ComplexItem's
/// TransectStyleComplexItem.Items; other items (a takeoff, a return to
/// launch, camera triggers, speed changes) are passed over. Throws abt::InvalidArgument naming the
/// file and the JSON path of a bad value, or when the plan has no waypoint.
[[nodiscard]] std::vector<Eigen::Vector3d> read_mission_waypoints(const std::filesystem::path& path,
                                                                  const LocalFrame& frame);

}  // namespace abt::sar
