#include "abt/sar/flight/guard.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

// Boost 1.74's geometry headers include one that Boost itself deprecated.
#define BOOST_ALLOW_DEPRECATED_HEADERS
#include <boost/geometry.hpp>
#include <boost/geometry/algorithms/point_on_surface.hpp>
#include <boost/geometry/geometries/multi_polygon.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#undef BOOST_ALLOW_DEPRECATED_HEADERS

#include "abt/errors.hpp"
#include "abt/sar/detail/format.hpp"

namespace abt::sar {

namespace bg = boost::geometry;

namespace {

using Point = bg::model::d2::point_xy<double>;
using Polygon = bg::model::polygon<Point>;
using MultiPolygon = bg::model::multi_polygon<Polygon>;

/// Points per full circle where the shrunk region rounds a reflex corner.
constexpr int kPointsPerCircle = 32;

Eigen::Vector2d to_eigen(const Point& p) { return {p.x(), p.y()}; }

/// The closest point to `p` on the segment a-b.
Eigen::Vector2d closest_on_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                                   const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double length2 = ab.squaredNorm();
  if (length2 == 0.0) return a;
  const double t = std::clamp((p - a).dot(ab) / length2, 0.0, 1.0);
  return a + t * ab;
}

}  // namespace

/// The allowed region: the polygon shrunk by the margin (the polygon itself
/// for a margin of 0), possibly in several pieces where the polygon is narrow.
struct SetpointGuard::Region {
  MultiPolygon allowed;
};

SetpointGuard::SetpointGuard(std::vector<Eigen::Vector2d> area, double z_min, double z_max,
                             double margin)
    : region_(std::make_unique<Region>()), z_min_(z_min), z_max_(z_max) {
  const auto fail = [](const std::string& what) {
    detail::raise<InvalidArgument>("SetpointGuard: " + what);
  };
  if (area.size() < 3) {
    fail("the survey polygon needs at least 3 corners, got " + std::to_string(area.size()));
  }
  for (const Eigen::Vector2d& c : area) {
    if (!c.allFinite()) fail("a corner is not finite: " + detail::format_point(c));
  }
  if (!std::isfinite(z_min_) || !std::isfinite(z_max_) || z_min_ >= z_max_) {
    fail("the altitude limits must be finite with z_min < z_max, got " +
         detail::format_number(z_min_) + " and " + detail::format_number(z_max_));
  }
  if (!std::isfinite(margin) || margin < 0.0) {
    fail("the margin must be >= 0, got " + detail::format_number(margin));
  }
  Polygon polygon;
  for (const Eigen::Vector2d& c : area) bg::append(polygon.outer(), Point(c.x(), c.y()));
  bg::correct(polygon);
  std::string why;
  if (!bg::is_valid(polygon, why)) fail("the survey polygon is not a simple polygon: " + why);
  if (margin == 0.0) {
    region_->allowed.push_back(std::move(polygon));
  } else {
    bg::buffer(polygon, region_->allowed, bg::strategy::buffer::distance_symmetric<double>(-margin),
               bg::strategy::buffer::side_straight(),
               bg::strategy::buffer::join_round(kPointsPerCircle),
               bg::strategy::buffer::end_flat(), bg::strategy::buffer::point_circle());
  }
  if (region_->allowed.empty() || bg::area(region_->allowed) <= 0.0) {
    fail("no point of the survey polygon lies " + detail::format_number(margin) +
         " m inside its edges");
  }
  // The anchor: the largest piece's centroid when it lies inside, else a
  // point on that piece's surface.
  const Polygon& largest = *std::max_element(
      region_->allowed.begin(), region_->allowed.end(),
      [](const Polygon& a, const Polygon& b) { return bg::area(a) < bg::area(b); });
  Point anchor;
  bg::centroid(largest, anchor);
  if (!bg::covered_by(anchor, largest)) bg::point_on_surface(largest, anchor);
  anchor_ = to_eigen(anchor);
}

SetpointGuard::~SetpointGuard() = default;
SetpointGuard::SetpointGuard(const SetpointGuard& other)
    : region_(std::make_unique<Region>(*other.region_)),
      z_min_(other.z_min_),
      z_max_(other.z_max_),
      anchor_(other.anchor_),
      last_(other.last_) {}
SetpointGuard& SetpointGuard::operator=(const SetpointGuard& other) {
  if (this != &other) *this = SetpointGuard(other);
  return *this;
}
SetpointGuard::SetpointGuard(SetpointGuard&&) noexcept = default;
SetpointGuard& SetpointGuard::operator=(SetpointGuard&&) noexcept = default;

bool SetpointGuard::inside(const Eigen::Vector2d& p) const {
  return bg::covered_by(Point(p.x(), p.y()), region_->allowed);
}

bool SetpointGuard::admits(const Eigen::Vector3d& p) const {
  return p.allFinite() && p.z() >= z_min_ && p.z() <= z_max_ && inside(p.head<2>());
}

Eigen::Vector2d SetpointGuard::into_area(const Eigen::Vector2d& p) const {
  if (inside(p)) return p;
  // The nearest point of the region's boundary (outer rings and holes), and
  // the direction of the edge it lies on.
  Eigen::Vector2d nearest = anchor_;
  Eigen::Vector2d along = Eigen::Vector2d::UnitX();
  double best = std::numeric_limits<double>::infinity();
  const auto visit = [&](const auto& ring) {
    for (std::size_t i = 0; i + 1 < ring.size(); ++i) {
      const Eigen::Vector2d a = to_eigen(ring[i]);
      const Eigen::Vector2d b = to_eigen(ring[i + 1]);
      const Eigen::Vector2d q = closest_on_segment(p, a, b);
      const double d = (q - p).squaredNorm();
      if (d < best && (b - a).squaredNorm() > 0.0) {
        best = d;
        nearest = q;
        along = (b - a).normalized();
      }
    }
  };
  for (const Polygon& piece : region_->allowed) {
    visit(piece.outer());
    for (const auto& hole : piece.inners()) visit(hole);
  }
  if (inside(nearest)) return nearest;
  // Rounding may leave the projection (or a point on an edge) a hair
  // outside: step off the edge, to whichever side is inside, a little
  // further each time.
  const Eigen::Vector2d normal(-along.y(), along.x());
  for (double step = 1e-9; step < 1e-2; step *= 10.0) {
    for (const double side : {1.0, -1.0}) {
      const Eigen::Vector2d q = nearest + side * step * normal;
      if (inside(q)) return q;
    }
  }
  return anchor_;
}

Eigen::Vector3d SetpointGuard::limit(const Eigen::Vector3d& p) const {
  Eigen::Vector3d q;
  q.head<2>() = into_area(p.head<2>());
  q.z() = std::clamp(p.z(), z_min_, z_max_);
  return q;
}

SetpointGuard::Result SetpointGuard::apply(const Eigen::Vector3d& wanted) {
  Result result;
  if (!wanted.allFinite()) {
    result.setpoint = last_.value_or(Eigen::Vector3d(anchor_.x(), anchor_.y(), z_min_));
    result.action = Action::held;
  } else {
    result.setpoint = limit(wanted);
    result.action = result.setpoint == wanted ? Action::passed : Action::clamped;
  }
  last_ = result.setpoint;
  return result;
}

}  // namespace abt::sar
