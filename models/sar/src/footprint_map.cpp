#include "abt/sar/footprint_map.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>

#include "abt/errors.hpp"
#include "abt/sar/detail/format.hpp"

namespace abt::sar {

namespace {

constexpr double kMaxCells = static_cast<double>(std::size_t{1} << 26);

[[noreturn, gnu::cold, gnu::noinline]] void reject_corners(const Footprint& footprint,
                                                           const char* caller) {
  std::size_t i = 0;
  while (i + 1 < footprint.corners.size() && footprint.corners[i].allFinite()) ++i;
  detail::raise<InvalidArgument>(std::string("FootprintMap::") + caller + ": footprint corner " +
                                 std::to_string(i) +
                                 " is not finite: " + detail::format_point(footprint.corners[i]));
}

/// Inline, with the message out of line: overlap() runs in the planner's
/// inner loop.
inline void require_finite_corners(const Footprint& footprint, const char* caller) {
  bool finite = true;
  for (const Eigen::Vector2d& c : footprint.corners) finite = finite && c.allFinite();
  if (!finite) [[unlikely]]
    reject_corners(footprint, caller);
}

/// How far, in cells, a centre may lie outside a footprint's edge and still
/// count as on it: the map's counterpart of the tolerance of
/// Footprint::contains, so that a centre exactly on an edge is inside however
/// the edge's crossing of its row rounds.
constexpr double kOnEdge = 1e-9;

/// The integers in [low, high] widened by kOnEdge and within [0, top], as
/// first and last; false when there are none (or a bound is NaN). Clamping
/// before the conversion keeps far-off footprints from converting huge
/// values, and lets ceil and floor be a truncation, one instruction through a
/// signed type (straight to size_t the conversion branches on 2^63 and more).
[[gnu::always_inline]] inline bool integers_within(double low, double high, double top,
                                                   std::size_t& first, std::size_t& last) {
  const double from = std::min(std::max(low - kOnEdge, 0.0), top + 1.0);
  const double to = std::min(high + kOnEdge, top);
  if (!(to >= from)) return false;  // also when high < 0 <= from
  const auto from_int = static_cast<std::int64_t>(from);
  const auto to_int = static_cast<std::int64_t>(to);
  const std::int64_t ceil_from = from_int + (static_cast<double>(from_int) < from ? 1 : 0);
  if (ceil_from > to_int) return false;
  first = static_cast<std::size_t>(ceil_from);
  last = static_cast<std::size_t>(to_int);
  return true;
}

}  // namespace

FootprintMap::FootprintMap(std::vector<Eigen::Vector2d> region, double cell_size)
    : region_(std::move(region)), cell_size_(cell_size) {
  if (region_.size() < 3) {
    detail::raise<InvalidArgument>("FootprintMap: region needs at least 3 corners, got " +
                                   std::to_string(region_.size()));
  }
  for (std::size_t i = 0; i < region_.size(); ++i) {
    if (!region_[i].allFinite()) {
      detail::raise<InvalidArgument>("FootprintMap: region corner " + std::to_string(i) +
                                     " is not finite: " + detail::format_point(region_[i]));
    }
  }
  if (!std::isfinite(cell_size_) || !(cell_size_ > 0.0)) {
    detail::raise<InvalidArgument>("FootprintMap: cell_size must be positive and finite, got " +
                                   detail::format_number(cell_size_));
  }
  inverse_cell_size_ = 1.0 / cell_size_;

  Eigen::Vector2d low = region_.front();
  Eigen::Vector2d high = region_.front();
  for (const Eigen::Vector2d& p : region_) {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  origin_ = low;
  // In doubles first: a tiny cell over a wide region must be refused, not
  // overflow the conversion to size_t.
  const double columns = std::max(1.0, std::ceil((high.x() - low.x()) / cell_size_));
  const double rows = std::max(1.0, std::ceil((high.y() - low.y()) / cell_size_));
  if (!(columns * rows <= kMaxCells)) {
    detail::raise<InvalidArgument>("FootprintMap: cell_size " + detail::format_number(cell_size_) +
                                   " gives a grid of " + detail::format_number(columns) + " x " +
                                   detail::format_number(rows) + " cells, more than 2^26");
  }
  columns_ = static_cast<std::size_t>(columns);
  rows_ = static_cast<std::size_t>(rows);

  in_area_.assign(rows_ * columns_, 0);
  seen_.assign(rows_ * columns_, 0);
  area_prefix_.assign(rows_ * (columns_ + 1), 0);
  seen_prefix_.assign(rows_ * (columns_ + 1), 0);
  for (std::size_t r = 0; r < rows_; ++r) {
    const double y = origin_.y() + (static_cast<double>(r) + 0.5) * cell_size_;
    std::uint32_t* prefix = &area_prefix_[r * (columns_ + 1)];
    for (std::size_t c = 0; c < columns_; ++c) {
      const Eigen::Vector2d centre(origin_.x() + (static_cast<double>(c) + 0.5) * cell_size_, y);
      const bool inside = angle_sum_contains(region_, centre);
      in_area_[index(c, r)] = inside ? 1 : 0;
      prefix[c + 1] = prefix[c] + (inside ? 1 : 0);
    }
    area_cells_ += prefix[columns_];
  }
  if (area_cells_ == 0) {
    detail::raise<InvalidArgument>(
        "FootprintMap: no cell centre lies inside the region at cell_size " +
        detail::format_number(cell_size_) + "; the cells are too coarse for it");
  }
}

// Inlined so that the visitor's running sums stay in registers.
template <class Visit>
[[gnu::always_inline]] inline void FootprintMap::scan(const Footprint& footprint,
                                                      Visit&& visit) const {
  // In grid units, where the centre of cell (c, r) is the point (c, r): the
  // rows and columns to visit are the integers within the footprint.
  std::array<Eigen::Vector2d, 4> q;
  const Eigen::Vector2d half(0.5, 0.5);
  for (std::size_t i = 0; i < 4; ++i) {
    q[i] = (footprint.corners[i] - origin_) * inverse_cell_size_ - half;
  }
  Eigen::Vector2d low = q[0];
  Eigen::Vector2d high = q[0];
  for (const Eigen::Vector2d& p : q) {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  std::size_t first_row = 0;
  std::size_t last_row = 0;
  if (!integers_within(low.y(), high.y(), static_cast<double>(rows_ - 1), first_row, last_row)) {
    return;
  }
  const double last_column = static_cast<double>(columns_ - 1);

  // The common case, a footprint at a yaw of 0 (or another multiple of 90
  // deg), has the same columns on every row. "Axis-aligned" allows a skew of
  // 1e-9 cells over the footprint, so that the rounding of cos(pi / 2) still
  // takes this path; it moves the footprint's edges by no more than that.
  const double skew = 1e-9;
  const auto near = [skew](double a, double b) { return std::abs(a - b) <= skew; };
  const bool aligned_u = near(q[0].y(), q[1].y()) && near(q[1].x(), q[2].x()) &&
                         near(q[2].y(), q[3].y()) && near(q[3].x(), q[0].x());
  const bool aligned_v = near(q[0].x(), q[1].x()) && near(q[1].y(), q[2].y()) &&
                         near(q[2].x(), q[3].x()) && near(q[3].y(), q[0].y());
  if (aligned_u || aligned_v) {
    std::size_t first = 0;
    std::size_t last = 0;
    if (!integers_within(low.x(), high.x(), last_column, first, last)) return;
    for (std::size_t r = first_row; r <= last_row; ++r) visit(r, first, last);
    return;
  }

  // Otherwise each edge that is not horizontal bounds the row on one side:
  // with the interior to its left (counter-clockwise corners) an upward edge
  // bounds it on the right and a downward one on the left, the other way
  // round for clockwise corners. The footprint being convex, its extent at
  // height v is the tightest bound of each side, so a row costs a few
  // multiply-adds and no test of which edges reach it. The edges' rises sum
  // to zero, so a side has at most three of the four; unused slots never
  // bind. Each bound is its crossing of the first row plus the rows since
  // times its slope, so its rounding does not grow with the rows.
  double twice_area = 0.0;
  for (std::size_t i = 0; i < 4; ++i) {
    const Eigen::Vector2d& a = q[i];
    const Eigen::Vector2d& b = q[(i + 1) % 4];
    twice_area += a.x() * b.y() - a.y() * b.x();
  }
  const bool counter_clockwise = twice_area >= 0.0;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::array<double, 3> lower_u = {-kInf, -kInf, -kInf};
  std::array<double, 3> lower_step = {0.0, 0.0, 0.0};
  std::array<double, 3> upper_u = {kInf, kInf, kInf};
  std::array<double, 3> upper_step = {0.0, 0.0, 0.0};
  std::size_t lower_count = 0;
  std::size_t upper_count = 0;
  const auto v_first = static_cast<double>(first_row);
  for (std::size_t i = 0; i < 4; ++i) {
    const Eigen::Vector2d& a = q[i];
    const Eigen::Vector2d& b = q[(i + 1) % 4];
    const double dv = b.y() - a.y();
    if (dv == 0.0) continue;  // the row range already stops at it
    const double slope = (b.x() - a.x()) / dv;
    const double u = a.x() + (v_first - a.y()) * slope;
    if ((dv > 0.0) == counter_clockwise) {
      upper_u[upper_count] = u;
      upper_step[upper_count] = slope;
      ++upper_count;
    } else {
      lower_u[lower_count] = u;
      lower_step[lower_count] = slope;
      ++lower_count;
    }
  }
  // Scalars rather than the arrays, so that the loop keeps them in registers.
  const double l0 = lower_u[0], l1 = lower_u[1], l2 = lower_u[2];
  const double h0 = upper_u[0], h1 = upper_u[1], h2 = upper_u[2];
  const double dl0 = lower_step[0], dl1 = lower_step[1], dl2 = lower_step[2];
  const double dh0 = upper_step[0], dh1 = upper_step[1], dh2 = upper_step[2];
  for (std::size_t r = first_row; r <= last_row; ++r) {
    const auto t = static_cast<double>(r - first_row);
    const double u_low = std::max(std::max(l0 + t * dl0, l1 + t * dl1), l2 + t * dl2);
    const double u_high = std::min(std::min(h0 + t * dh0, h1 + t * dh1), h2 + t * dh2);
    std::size_t first = 0;
    std::size_t last = 0;
    if (integers_within(u_low, u_high, last_column, first, last)) visit(r, first, last);
  }
}

std::size_t FootprintMap::cell_at(const Eigen::Vector2d& point) const {
  const Eigen::Vector2d offset = (point - origin_) * inverse_cell_size_;
  const double column = std::floor(offset.x());
  const double row = std::floor(offset.y());
  if (!(column >= 0.0 && column < static_cast<double>(columns_) && row >= 0.0 &&
        row < static_cast<double>(rows_))) {
    return kNoCell;
  }
  return index(static_cast<std::size_t>(column), static_cast<std::size_t>(row));
}

std::size_t FootprintMap::centre_cell(const Footprint& footprint) const {
  const std::size_t i = cell_at(footprint.centre());
  return i != kNoCell && in_area_[i] != 0 ? i : kNoCell;
}

double FootprintMap::overlap(const Footprint& footprint) const {
  require_finite_corners(footprint, "overlap");
  std::uint64_t area = 0;
  std::uint64_t seen = 0;
  scan(footprint, [&](std::size_t r, std::size_t first, std::size_t last) {
    const std::size_t base = r * (columns_ + 1);
    area += area_prefix_[base + last + 1] - area_prefix_[base + first];
    seen += seen_prefix_[base + last + 1] - seen_prefix_[base + first];
  });
  if (area > 0) return static_cast<double>(seen) / static_cast<double>(area);
  const std::size_t cell = centre_cell(footprint);
  return cell == kNoCell ? 1.0 : static_cast<double>(seen_[cell]);
}

std::size_t FootprintMap::cells_under(const Footprint& footprint) const {
  require_finite_corners(footprint, "cells_under");
  std::uint64_t area = 0;
  scan(footprint, [&](std::size_t r, std::size_t first, std::size_t last) {
    const std::size_t base = r * (columns_ + 1);
    area += area_prefix_[base + last + 1] - area_prefix_[base + first];
  });
  if (area > 0) return static_cast<std::size_t>(area);
  return centre_cell(footprint) == kNoCell ? 0 : 1;
}

void FootprintMap::mark_seen(const Footprint& footprint) {
  require_finite_corners(footprint, "mark_seen");
  bool covered = false;
  scan(footprint, [&](std::size_t r, std::size_t first, std::size_t last) {
    bool changed = false;
    for (std::size_t c = first; c <= last; ++c) {
      const std::size_t i = index(c, r);
      if (in_area_[i] == 0) continue;
      covered = true;
      if (seen_[i] == 0) {
        seen_[i] = 1;
        ++seen_cells_;
        changed = true;
      }
    }
    if (!changed) return;
    // Entries left of `first` count only cells that did not change.
    std::uint32_t* prefix = &seen_prefix_[r * (columns_ + 1)];
    for (std::size_t c = first; c < columns_; ++c) prefix[c + 1] = prefix[c] + seen_[index(c, r)];
  });
  if (covered) return;
  const std::size_t cell = centre_cell(footprint);
  if (cell == kNoCell || seen_[cell] != 0) return;
  seen_[cell] = 1;
  ++seen_cells_;
  const std::size_t r = cell / columns_;
  std::uint32_t* prefix = &seen_prefix_[r * (columns_ + 1)];
  for (std::size_t c = cell % columns_; c < columns_; ++c) {
    prefix[c + 1] = prefix[c] + seen_[index(c, r)];
  }
}

double FootprintMap::coverage() const {
  return static_cast<double>(seen_cells_) / static_cast<double>(area_cells_);
}

void FootprintMap::clear() {
  std::fill(seen_.begin(), seen_.end(), std::uint8_t{0});
  std::fill(seen_prefix_.begin(), seen_prefix_.end(), std::uint32_t{0});
  seen_cells_ = 0;
}

void FootprintMap::check_cell(const char* caller, std::size_t column, std::size_t row) const {
  if (column >= columns_ || row >= rows_) {
    detail::raise<InvalidArgument>(std::string("FootprintMap::") + caller + ": cell (" +
                                   std::to_string(column) + ", " + std::to_string(row) +
                                   ") is outside the grid of " + std::to_string(columns_) + " x " +
                                   std::to_string(rows_) + " cells");
  }
}

bool FootprintMap::in_area(std::size_t column, std::size_t row) const {
  check_cell("in_area", column, row);
  return in_area_[index(column, row)] != 0;
}

bool FootprintMap::seen(std::size_t column, std::size_t row) const {
  check_cell("seen", column, row);
  return seen_[index(column, row)] != 0;
}

bool FootprintMap::seen_at(const Eigen::Vector2d& point) const {
  const std::size_t i = cell_at(point);
  return i != kNoCell && seen_[i] != 0;
}

}  // namespace abt::sar
