#pragma once
/// The footprint map: a grid over the survey area recording which ground the
/// camera has seen (the paper's Eq. overlap). The planner's reward charges
/// r_fov * eps for flying where eps of the footprint has been seen before, and
/// the search ends when the whole area has been seen.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "abt/sar/camera.hpp"

namespace abt::sar {

/// Square cells over the bounding box of a survey polygon. Only cells whose
/// centres lie inside the polygon belong to the area; the others are never
/// counted. Each cell is seen (1) or unseen (0).
class FootprintMap {
 public:
  /// `region`: the survey polygon in the local frame (at least three corners,
  /// in order). Throws abt::InvalidArgument for fewer corners, a non-finite
  /// corner, a non-positive or non-finite `cell_size`, a polygon with no cell
  /// centre inside, or a grid of more than 2^26 cells.
  FootprintMap(std::vector<Eigen::Vector2d> region, double cell_size);

  /// eps: the mean seen value over the area's cells whose centres are inside
  /// `footprint` (or on its edge, to 1e-9 cells), in [0, 1]. When no cell
  /// centre is inside (a footprint smaller than a cell), the area cell under
  /// the footprint's centre stands for it; a footprint that covers no cell of
  /// the area gives 1: there is nothing new to see there. The footprint is
  /// taken as convex, as project_footprint makes it; throws
  /// abt::InvalidArgument for a non-finite corner.
  [[nodiscard]] double overlap(const Footprint& footprint) const;

  /// Marks as seen the cells that `overlap` would average over.
  void mark_seen(const Footprint& footprint);

  /// How many area cells `overlap` averages over (and `mark_seen` marks) for
  /// `footprint`: the cells whose centres it covers, else 1 for the area cell
  /// under its centre, else 0 (it misses the area). Throws like overlap().
  [[nodiscard]] std::size_t cells_under(const Footprint& footprint) const;

  /// Seen cells of the area over all cells of the area, in [0, 1].
  [[nodiscard]] double coverage() const;

  /// Forgets everything seen.
  void clear();

  [[nodiscard]] const std::vector<Eigen::Vector2d>& region() const { return region_; }
  [[nodiscard]] double cell_size() const { return cell_size_; }
  [[nodiscard]] std::size_t columns() const { return columns_; }
  [[nodiscard]] std::size_t rows() const { return rows_; }
  /// The world position of the lower-left corner of cell (0, 0).
  [[nodiscard]] const Eigen::Vector2d& origin() const { return origin_; }
  [[nodiscard]] std::size_t area_cells() const { return area_cells_; }
  [[nodiscard]] std::size_t seen_cells() const { return seen_cells_; }
  /// Whether cell (column, row) is part of the area / has been seen. Throws
  /// abt::InvalidArgument outside the grid.
  [[nodiscard]] bool in_area(std::size_t column, std::size_t row) const;
  [[nodiscard]] bool seen(std::size_t column, std::size_t row) const;
  /// Whether the cell holding `point` has been seen; false off the grid.
  [[nodiscard]] bool seen_at(const Eigen::Vector2d& point) const;

 private:
  /// Calls visit(row, first_column, last_column) for every row of cells whose
  /// centres lie inside the (convex) footprint, with the inclusive column range
  /// of those centres. Defined and instantiated in footprint_map.cpp only.
  static constexpr std::size_t kNoCell = static_cast<std::size_t>(-1);

  template <class Visit>
  void scan(const Footprint& footprint, Visit&& visit) const;
  /// The index of the grid cell holding `point`, or kNoCell off the grid.
  [[nodiscard]] std::size_t cell_at(const Eigen::Vector2d& point) const;
  /// The index of the area cell under the footprint's centre, or kNoCell: the
  /// stand-in for a footprint that covers no area cell's centre.
  [[nodiscard]] std::size_t centre_cell(const Footprint& footprint) const;
  [[nodiscard]] std::size_t index(std::size_t column, std::size_t row) const {
    return row * columns_ + column;
  }
  void check_cell(const char* caller, std::size_t column, std::size_t row) const;

  std::vector<Eigen::Vector2d> region_;
  double cell_size_;
  double inverse_cell_size_;
  Eigen::Vector2d origin_;
  std::size_t columns_ = 0;
  std::size_t rows_ = 0;
  std::size_t area_cells_ = 0;
  std::size_t seen_cells_ = 0;
  /// rows_ x columns_, row-major: 1 for a cell of the area / a seen area cell.
  std::vector<std::uint8_t> in_area_;
  std::vector<std::uint8_t> seen_;
  /// rows_ x (columns_ + 1): entry [row][c] counts the area cells / seen area
  /// cells of that row left of column c, so that any run of a row is counted
  /// by two subtractions. overlap() runs in the planner's inner loop.
  std::vector<std::uint32_t> area_prefix_;
  std::vector<std::uint32_t> seen_prefix_;
};

}  // namespace abt::sar
