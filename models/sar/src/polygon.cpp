#include "abt/sar/polygon.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <initializer_list>
#include <string>
#include <utility>

#include "abt/errors.hpp"

namespace abt::sar {

namespace {

/// Distance from p to the segment [a, b] (a != b).
double distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                           const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

/// z of the cross product: > 0 when c lies left of the line from a to b.
double turn(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const Eigen::Vector2d u = b - a;
  const Eigen::Vector2d v = c - a;
  return u.x() * v.y() - u.y() * v.x();
}

/// One polygon's check: its corners, the tolerance and the precision of the
/// points its messages show.
class Checker {
 public:
  explicit Checker(std::span<const Eigen::Vector2d> corners) : p_(corners), n_(corners.size()) {}

  std::optional<PolygonFault> run() {
    if (n_ < 3) {
      return PolygonFault{"a polygon needs at least 3 corners, got " + std::to_string(n_),
                          PolygonFault::kNoCorner};
    }
    for (std::size_t i = 0; i < n_; ++i) {
      if (!p_[i].allFinite())
        return PolygonFault{"corner " + std::to_string(i) + " is not finite", i};
    }
    Eigen::Vector2d low = p_[0];
    Eigen::Vector2d high = p_[0];
    for (const Eigen::Vector2d& c : p_) {
      low = low.cwiseMin(c);
      high = high.cwiseMax(c);
    }
    const double size = (high - low).maxCoeff();
    tolerance_ = 1e-9 * size;
    // Enough decimals to tell the polygon's points apart, few enough to read:
    // about five significant digits of its size (3 decimals for a 60 m field).
    decimals_ =
        size > 0.0 ? std::clamp(4 - static_cast<int>(std::floor(std::log10(size))), 0, 12) : 6;
    if (auto fault = repeated_corner()) return fault;
    if (collinear())
      return PolygonFault{"the corners are collinear (zero area)", PolygonFault::kNoCorner};
    for (std::size_t i = 0; i < n_; ++i) {
      for (std::size_t j = i + 1; j < n_; ++j) {
        if (auto fault = edges_meet(i, j)) return fault;
      }
    }
    return std::nullopt;
  }

 private:
  [[nodiscard]] std::size_t next(std::size_t i) const { return (i + 1) % n_; }

  [[nodiscard]] std::string edge(std::size_t i) const {
    return std::to_string(i) + "-" + std::to_string(next(i));
  }

  [[nodiscard]] std::string number(double v) const {
    char buffer[64];
    const auto end =
        std::to_chars(buffer, buffer + sizeof buffer, v, std::chars_format::fixed, decimals_).ptr;
    std::string text(buffer, end);
    if (text.find('.') != std::string::npos) {
      text.erase(text.find_last_not_of('0') + 1);
      if (text.back() == '.') text.pop_back();
    }
    return text == "-0" ? "0" : text;
  }

  [[nodiscard]] std::string point(const Eigen::Vector2d& q) const {
    return "(" + number(q.x()) + ", " + number(q.y()) + ")";
  }

  std::optional<PolygonFault> repeated_corner() const {
    for (std::size_t j = 1; j < n_; ++j) {
      for (std::size_t i = 0; i < j; ++i) {
        if ((p_[i] - p_[j]).norm() > tolerance_) continue;
        std::string what = "corners " + std::to_string(i) + " and " + std::to_string(j) +
                           " are the same point " + point(p_[j]);
        if (i == 0 && j == n_ - 1) {
          what += " (the polygon closes by itself: leave out the repeat of the first corner)";
        }
        return PolygonFault{std::move(what), j};
      }
    }
    return std::nullopt;
  }

  /// Every corner within the tolerance of the line through corner 0 and the
  /// corner farthest from it.
  [[nodiscard]] bool collinear() const {
    std::size_t far = 1;
    for (std::size_t k = 2; k < n_; ++k) {
      if ((p_[k] - p_[0]).squaredNorm() > (p_[far] - p_[0]).squaredNorm()) far = k;
    }
    const Eigen::Vector2d& a = p_[0];
    const Eigen::Vector2d& b = p_[far];
    const double length = (b - a).norm();
    return std::all_of(p_.begin(), p_.end(), [&](const Eigen::Vector2d& c) {
      return std::abs(turn(a, b, c)) / length <= tolerance_;
    });
  }

  /// Corner k on edge e (which does not start or end at k)?
  std::optional<PolygonFault> corner_on_edge(std::size_t k, std::size_t e) const {
    if (distance_to_segment(p_[k], p_[e], p_[next(e)]) > tolerance_) return std::nullopt;
    return PolygonFault{
        "corner " + std::to_string(k) + " " + point(p_[k]) + " lies on edge " + edge(e), k};
  }

  /// Edges i and j (i < j) may share only their common corner, if they have
  /// one.
  std::optional<PolygonFault> edges_meet(std::size_t i, std::size_t j) const {
    const std::size_t a = i;
    const std::size_t b = next(i);
    const std::size_t c = j;
    const std::size_t d = next(j);
    if (b == c) {  // neighbours i, i + 1: does one double back over the other?
      if (auto fault = corner_on_edge(d, i)) return fault;
      return corner_on_edge(a, j);
    }
    if (d == a) {  // neighbours across the closing edge j = n - 1, i = 0
      if (auto fault = corner_on_edge(b, j)) return fault;
      return corner_on_edge(c, i);
    }
    for (const auto& [k, e] :
         {std::pair{c, i}, std::pair{d, i}, std::pair{a, j}, std::pair{b, j}}) {
      if (auto fault = corner_on_edge(k, e)) return fault;
    }
    // No end lies on the other edge, so they cross exactly when each edge's
    // ends lie strictly on both sides of the other's line.
    const double ta = turn(p_[c], p_[d], p_[a]);
    const double tb = turn(p_[c], p_[d], p_[b]);
    const double tc = turn(p_[a], p_[b], p_[c]);
    const double td = turn(p_[a], p_[b], p_[d]);
    if ((ta > 0.0) == (tb > 0.0) || (tc > 0.0) == (td > 0.0)) return std::nullopt;
    const Eigen::Vector2d at = p_[a] + (p_[b] - p_[a]) * (ta / (ta - tb));
    return PolygonFault{"edges " + edge(i) + " and " + edge(j) + " cross at " + point(at), c};
  }

  std::span<const Eigen::Vector2d> p_;
  std::size_t n_;
  double tolerance_ = 0.0;
  int decimals_ = 6;
};

}  // namespace

std::optional<PolygonFault> simple_polygon_fault(std::span<const Eigen::Vector2d> corners) {
  return Checker(corners).run();
}

void require_simple_polygon(std::span<const Eigen::Vector2d> corners, std::string_view where) {
  if (const std::optional<PolygonFault> fault = simple_polygon_fault(corners)) {
    detail::raise<InvalidArgument>(std::string(where) + ": " + fault->what);
  }
}

}  // namespace abt::sar
