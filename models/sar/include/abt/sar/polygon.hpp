#pragma once
/// The survey polygon's own check: whether a list of corners is a simple
/// polygon (no two corners the same, not all on one line, no edge meeting an
/// edge other than its neighbours at their shared corner). Everything that
/// reads a survey area leans on it: the angle-sum test (camera.hpp), the
/// footprint map's cells, the lawnmower's legs and the setpoint guard all
/// give nonsense, not an error, for a bow-tie or a polygon folded on itself.
/// VictimSearchModel calls it, so a SearchProblem built by hand is checked
/// as a scenario file is; the scenario reader calls it too, to point at the
/// corner in the file.

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace abt::sar {

/// Why a list of corners is not a simple polygon.
struct PolygonFault {
  static constexpr std::size_t kNoCorner = static_cast<std::size_t>(-1);
  /// What is wrong, naming the corners by index (from 0) and the points in
  /// the corners' own coordinates, for example
  /// "edges 0-1 and 2-3 cross at (12.5, 30)".
  std::string what;
  /// The corner a reader of a file should point at: the later of two equal
  /// corners, the corner lying on an edge, the first corner of the later of
  /// two crossing edges; kNoCorner when no one corner is at fault (all of
  /// them on one line).
  std::size_t corner = kNoCorner;
};

/// The first fault of `corners` as a closed polygon (the last corner joins
/// the first; do not repeat it), checked in this order:
/// - fewer than 3 corners, or a corner that is not finite;
/// - two corners at the same point, consecutive or not ("corners 1 and 3 are
///   the same point (x, y)"), the closing repeat of the first included;
/// - all corners on one line ("the corners are collinear (zero area)");
/// - a corner on an edge it does not belong to ("corner 3 (x, y) lies on
///   edge 0-1"), which is also how an edge that doubles back over its
///   neighbour shows;
/// - two edges that cross ("edges 0-1 and 2-3 cross at (x, y)").
/// Points closer than 1e-9 of the polygon's larger bounding-box side count
/// as the same, so the test means the same in any unit. nullopt for a
/// simple polygon, which then has an area and one inside. O(n^2) in the
/// corners: a survey has tens of them.
[[nodiscard]] std::optional<PolygonFault> simple_polygon_fault(
    std::span<const Eigen::Vector2d> corners);

/// Throws abt::InvalidArgument "<where>: <fault>" when simple_polygon_fault
/// finds one.
void require_simple_polygon(std::span<const Eigen::Vector2d> corners,
                            std::string_view where = "area");

}  // namespace abt::sar
