#pragma once
/// Reading the survey polygon of a QGroundControl `.plan` file (JSON,
/// fileType "Plan"), so that an area drafted in QGroundControl can be searched
/// as it was drawn.

#include <filesystem>
#include <vector>

#include "abt/sar/geodesy.hpp"

namespace abt::sar {

/// The polygon of the plan's first survey item (mission.items[] with
/// complexItemType "survey": its "polygon" of [lat, lon] pairs), or, when
/// the plan has no survey, its first inclusion geofence polygon. Altitudes are
/// 0. Throws abt::InvalidArgument naming the file (and the JSON path of the
/// bad value) when the file is missing, is not JSON, is not a plan, has no
/// polygon, or has a polygon of fewer than three corners or with a
/// non-numeric or out-of-range coordinate.
[[nodiscard]] std::vector<GeoPoint> read_plan_polygon(const std::filesystem::path& path);

}  // namespace abt::sar
