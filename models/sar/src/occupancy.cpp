#include "abt/sar/occupancy.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>

#include "abt/errors.hpp"
#include "abt/sar/detail/format.hpp"

namespace abt::sar {

namespace fs = std::filesystem;
using Eigen::Vector3d;

namespace {

/// OcTree's fixed depth, and the key of the cell whose lower corner is the
/// origin: key = floor(x / res) + kKeyOffset.
constexpr int kTreeDepth = 16;
constexpr int kKeyOffset = 1 << (kTreeDepth - 1);

constexpr std::string_view kBinaryHeader = "# Octomap OcTree binary file";
constexpr std::string_view kFullHeader = "# Octomap OcTree file";

/// The collision index is two levels of 16^3 blocks over the occupied
/// bounding box: a dense table of super-blocks (256^3 voxels) whose entries
/// name a brick table, whose entries name a brick of 16^3 bits. Tables 0 and
/// 1 (all empty / all full) and bricks 0 and 1 are shared, so lookups have no
/// branches and a pruned leaf of 16 or more voxels costs no bits. The top
/// level is at most 256^3 entries (the whole key range), so every OcTree fits.
constexpr int kBlockBits = 4;
constexpr int kBlock = 1 << kBlockBits;
constexpr int kSuperBits = 2 * kBlockBits;
constexpr int kSuper = 1 << kSuperBits;
constexpr std::uint32_t kEmpty = 0;
constexpr std::uint32_t kFull = 1;

/// Bits of 16^3 finest voxels: one row of 16 along x per (z, y), at [z * 16 + y].
using Brick = std::array<std::uint16_t, kBlock * kBlock>;
/// Brick numbers of 16^3 bricks, at [(z * 16 + y) * 16 + x].
using BrickTable = std::array<std::uint32_t, kBlock * kBlock * kBlock>;

[[noreturn]] void fail(const std::string& message) { detail::raise<InvalidArgument>(message); }

int floor_div(int value, int divisor) {
  const int q = value / divisor;
  return (value % divisor != 0 && value < 0) ? q - 1 : q;
}

/// How far x lies outside [low, high]; 0 inside.
inline double gap(double low, double high, double x) {
  if (x < low) return low - x;
  if (x > high) return x - high;
  return 0.0;
}

struct Cube {
  Vector3d low;
  Vector3d high;
};

/// Squared distance from p to the cube. Summed z, y, x: the order in which
/// collides() accumulates it, so that path_blocked(p, p, r) == collides(p, r)
/// to the last bit.
inline double cube_distance2(const Vector3d& p, const Cube& c) {
  const double gx = gap(c.low.x(), c.high.x(), p.x());
  const double gy = gap(c.low.y(), c.high.y(), p.y());
  const double gz = gap(c.low.z(), c.high.z(), p.z());
  return (gz * gz + gy * gy) + gx * gx;
}

/// Whether the segment a-b comes within sqrt(r2) of the cube. The squared
/// distance along the segment is convex and, between the parameters where a
/// coordinate crosses a face plane, a quadratic; its least value over each
/// such piece is checked, evaluated as a true point-cube distance.
bool segment_within(const Vector3d& a, const Vector3d& b, const Cube& c, double r2) {
  if (cube_distance2(a, c) <= r2 || cube_distance2(b, c) <= r2) return true;
  const Vector3d d = b - a;
  std::array<double, 8> cuts{};
  int n = 0;
  cuts[n++] = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    if (d[axis] == 0.0) continue;
    for (const double plane : {c.low[axis], c.high[axis]}) {
      const double t = (plane - a[axis]) / d[axis];
      if (t > 0.0 && t < 1.0) cuts[n++] = t;
    }
  }
  // At most six cuts: an insertion sort (std::sort here trips GCC 12's
  // -Warray-bounds on the fixed array).
  for (int i = 2; i < n; ++i) {
    for (int j = i; j > 1 && cuts[j - 1] > cuts[j]; --j) std::swap(cuts[j - 1], cuts[j]);
  }
  cuts[n++] = 1.0;
  for (int i = 0; i + 1 < n; ++i) {
    const double t0 = cuts[i];
    const double t1 = cuts[i + 1];
    if (!(t1 > t0)) continue;
    const double middle = 0.5 * (t0 + t1);
    // Over this piece, f(t) = sum over the axes outside the slab of
    // (e + t d)^2, so f'(t) = 2 (A t + B).
    double quadratic = 0.0;
    double linear = 0.0;
    for (int axis = 0; axis < 3; ++axis) {
      const double x = a[axis] + middle * d[axis];
      double e;
      if (x < c.low[axis]) {
        e = a[axis] - c.low[axis];
      } else if (x > c.high[axis]) {
        e = a[axis] - c.high[axis];
      } else {
        continue;
      }
      quadratic += d[axis] * d[axis];
      linear += e * d[axis];
    }
    // Constant over the piece (inside every slab that moves): its middle is
    // as good as any point and sits clear of rounding at the ends.
    const double t = quadratic > 0.0 ? std::clamp(-linear / quadratic, t0, t1) : middle;
    if (cube_distance2(a + t * d, c) <= r2) return true;
  }
  return false;
}

/// The parameter range [t0, t1] shrunk to where a + t d lies in [low, high]
/// along one axis; false when that is empty.
inline bool clip(double a, double d, double low, double high, double& t0, double& t1) {
  if (d == 0.0) return a >= low && a <= high && t0 <= t1;
  double enter = (low - a) / d;
  double leave = (high - a) / d;
  if (enter > leave) std::swap(enter, leave);
  t0 = std::max(t0, enter);
  t1 = std::min(t1, leave);
  return t0 <= t1;
}

/// The argument check of every query: inline and cheap, with the message
/// built out of line only when it fails.
inline bool good_query(const Vector3d& p, double radius) {
  return p.allFinite() && radius >= 0.0 && radius <= std::numeric_limits<double>::max();
}

[[noreturn, gnu::cold, gnu::noinline]] void reject_query(const Vector3d& p, double radius,
                                                         const char* caller, const char* what) {
  if (!p.allFinite()) {
    fail(std::string("OccupancyMap::") + caller + ": " + what + " is not finite: " + detail::format_point(p));
  }
  fail(std::string("OccupancyMap::") + caller + ": radius must be finite and non-negative, got " +
       detail::format_number(radius));
}

}  // namespace

struct OccupancyMap::Impl {
  explicit Impl(std::unique_ptr<octomap::OcTree> built);

  /// The quick rejection against the occupied bounding box is inline; the
  /// search near obstacles is not, so that open-air queries stay a few
  /// comparisons.
  [[nodiscard]] bool collides(const Vector3d& p, double r) const {
    if (!has_voxels_) return false;
    const Vector3d spread = Vector3d::Constant(r + slack(r, 0.0));
    return !misses(p - spread, p + spread) && collides_near(p, r);
  }
  [[nodiscard]] bool path_blocked(const Vector3d& a, const Vector3d& b, double r) const {
    if (!has_voxels_) return false;
    const Vector3d spread = Vector3d::Constant(r + slack(r, (b - a).cwiseAbs().maxCoeff()));
    return !misses(a.cwiseMin(b) - spread, a.cwiseMax(b) + spread) && blocked_near(a, b, r);
  }

  std::unique_ptr<octomap::OcTree> tree;
  double resolution;
  std::uint64_t voxels = 0;

 private:
  /// Bits of the row of voxels (brick bx along x, j, k), 16 voxels from bx * 16.
  [[nodiscard]] std::uint16_t row(int bx, int j, int k) const {
    const int by = j >> kBlockBits;
    const int bz = k >> kBlockBits;
    const std::size_t super = (static_cast<std::size_t>(bz >> kBlockBits) * supers_[1] +
                               static_cast<std::size_t>(by >> kBlockBits)) *
                                  supers_[0] +
                              static_cast<std::size_t>(bx >> kBlockBits);
    const std::size_t sub = (static_cast<std::size_t>(bz & (kBlock - 1)) * kBlock +
                             static_cast<std::size_t>(by & (kBlock - 1))) *
                                kBlock +
                            static_cast<std::size_t>(bx & (kBlock - 1));
    const std::uint32_t brick = tables_[top_[super]][sub];
    return bricks_[brick]
                  [static_cast<std::size_t>((k & (kBlock - 1)) * kBlock + (j & (kBlock - 1)))];
  }

  /// Calls test(i) for each occupied voxel i in [i0, i1] of row (j, k) until
  /// one returns true.
  template <class Test>
  bool any_in_row(int i0, int i1, int j, int k, Test&& test) const {
    if (i0 > i1) return false;
    for (int bx = i0 >> kBlockBits; bx <= (i1 >> kBlockBits); ++bx) {
      unsigned bits = row(bx, j, k);
      if (bits == 0) continue;
      const int base = bx << kBlockBits;
      const int from = std::max(i0 - base, 0);
      const int to = std::min(i1 - base, kBlock - 1);
      bits &= ((2U << to) - 1U) & ~((1U << from) - 1U);
      while (bits != 0) {
        const int i = base + std::countr_zero(bits);
        bits &= bits - 1U;
        if (test(i)) return true;
      }
    }
    return false;
  }

  /// Index of the voxel holding x along axis, clamped to [-1, extent] so that
  /// any query, however far away, stays in int.
  [[nodiscard]] int index(double x, int axis) const {
    const double v = std::floor(x * inverse_resolution_) - static_cast<double>(origin_[axis]);
    return static_cast<int>(std::clamp(v, -1.0, static_cast<double>(extent_[axis])));
  }
  /// The range of a query, cut to the occupied bounding box.
  [[nodiscard]] int first(double x, int axis) const {
    return std::max(index(x, axis), occupied_low_[axis]);
  }
  [[nodiscard]] int last(double x, int axis) const {
    return std::min(index(x, axis), occupied_high_[axis]);
  }
  [[nodiscard]] double lower(int v, int axis) const {
    return static_cast<double>(origin_[axis] + v) * resolution;
  }
  [[nodiscard]] double upper(int v, int axis) const {
    return static_cast<double>(origin_[axis] + v + 1) * resolution;
  }
  [[nodiscard]] Cube cube(int i, int j, int k) const {
    return {{lower(i, 0), lower(j, 1), lower(k, 2)}, {upper(i, 0), upper(j, 1), upper(k, 2)}};
  }
  /// Widening of every candidate range: far more than the rounding of the
  /// index arithmetic, far less than a voxel, so that the exact test alone
  /// decides.
  [[nodiscard]] double slack(double r, double length) const {
    return 1e-6 * resolution + 1e-9 * (r + length);
  }
  /// Whether the box [low, high] misses the occupied bounding box.
  [[nodiscard]] bool misses(const Vector3d& low, const Vector3d& high) const {
    return (high.array() < low_.array()).any() || (low.array() > high_.array()).any();
  }

  [[gnu::noinline]] bool collides_near(const Vector3d& p, double r) const;
  [[gnu::noinline]] bool blocked_near(const Vector3d& a, const Vector3d& b, double r) const;
  void mark(const std::array<int, 3>& leaf, int span);
  std::uint32_t table_for(std::size_t super);

  double inverse_resolution_;
  bool has_voxels_ = false;
  std::array<int, 3> origin_{};        ///< key - kKeyOffset of voxel index 0, a multiple of 256
  std::array<int, 3> extent_{};        ///< grid edge in voxels
  std::array<int, 3> occupied_low_{};  ///< occupied bounding box in voxel indices
  std::array<int, 3> occupied_high_{};
  std::array<std::size_t, 3> supers_{};
  Vector3d low_ = Vector3d::Zero();  ///< occupied bounding box (m)
  Vector3d high_ = Vector3d::Zero();
  std::vector<std::uint32_t> top_;
  std::vector<BrickTable> tables_;
  std::vector<Brick> bricks_;
};

OccupancyMap::Impl::Impl(std::unique_ptr<octomap::OcTree> built)
    : tree(std::move(built)),
      resolution(tree->getResolution()),
      inverse_resolution_(1.0 / resolution) {
  struct Leaf {
    std::array<int, 3> low;
    int span;
  };
  std::vector<Leaf> leaves;
  std::array<int, 3> low{kKeyOffset, kKeyOffset, kKeyOffset};
  std::array<int, 3> high{-kKeyOffset, -kKeyOffset, -kKeyOffset};
  for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
    if (!tree->isNodeOccupied(*it)) continue;
    // A leaf at depth d covers 2^(16-d) keys per axis, aligned to that; the
    // iterator's key lies inside it.
    const int span = 1 << (kTreeDepth - static_cast<int>(it.getDepth()));
    Leaf leaf{{}, span};
    for (int axis = 0; axis < 3; ++axis) {
      leaf.low[axis] = floor_div(static_cast<int>(it.getKey()[axis]) - kKeyOffset, span) * span;
      low[axis] = std::min(low[axis], leaf.low[axis]);
      high[axis] = std::max(high[axis], leaf.low[axis] + span - 1);
    }
    voxels += static_cast<std::uint64_t>(span) * static_cast<std::uint64_t>(span) *
              static_cast<std::uint64_t>(span);
    leaves.push_back(leaf);
  }
  if (leaves.empty()) return;
  has_voxels_ = true;
  std::size_t top_size = 1;
  for (int axis = 0; axis < 3; ++axis) {
    origin_[axis] = floor_div(low[axis], kSuper) * kSuper;
    supers_[axis] = static_cast<std::size_t>((high[axis] - origin_[axis]) / kSuper + 1);
    extent_[axis] = static_cast<int>(supers_[axis]) * kSuper;
    occupied_low_[axis] = low[axis] - origin_[axis];
    occupied_high_[axis] = high[axis] - origin_[axis];
    low_[axis] = static_cast<double>(low[axis]) * resolution;
    high_[axis] = static_cast<double>(high[axis] + 1) * resolution;
    top_size *= supers_[axis];
  }
  top_.assign(top_size, kEmpty);
  tables_.emplace_back();
  tables_.emplace_back().fill(kFull);
  bricks_.emplace_back();
  bricks_.emplace_back().fill(std::numeric_limits<std::uint16_t>::max());
  for (const Leaf& leaf : leaves) {
    std::array<int, 3> relative{};
    for (int axis = 0; axis < 3; ++axis) relative[axis] = leaf.low[axis] - origin_[axis];
    mark(relative, leaf.span);
  }
}

std::uint32_t OccupancyMap::Impl::table_for(std::size_t super) {
  if (top_[super] == kEmpty) {
    top_[super] = static_cast<std::uint32_t>(tables_.size());
    tables_.emplace_back();
  }
  return top_[super];
}

/// Sets the bits of one occupied leaf (`v`: its lowest voxel in grid indices).
/// Leaves of an octree never overlap, so a block marked full stays full.
void OccupancyMap::Impl::mark(const std::array<int, 3>& v, int span) {
  const auto super_of = [&](int x, int y, int z) {
    return (static_cast<std::size_t>(z >> kSuperBits) * supers_[1] +
            static_cast<std::size_t>(y >> kSuperBits)) *
               supers_[0] +
           static_cast<std::size_t>(x >> kSuperBits);
  };
  const auto sub_of = [](int x, int y, int z) {
    const auto local = [](int c) {
      return static_cast<std::size_t>((c >> kBlockBits) & (kBlock - 1));
    };
    return (local(z) * kBlock + local(y)) * kBlock + local(x);
  };
  if (span >= kSuper) {
    for (int z = v[2]; z < v[2] + span; z += kSuper) {
      for (int y = v[1]; y < v[1] + span; y += kSuper) {
        for (int x = v[0]; x < v[0] + span; x += kSuper) top_[super_of(x, y, z)] = kFull;
      }
    }
    return;
  }
  // Smaller leaves are aligned to their span, so they lie in one super-block.
  const std::uint32_t table = table_for(super_of(v[0], v[1], v[2]));
  if (table == kFull) return;
  if (span >= kBlock) {
    for (int z = v[2]; z < v[2] + span; z += kBlock) {
      for (int y = v[1]; y < v[1] + span; y += kBlock) {
        for (int x = v[0]; x < v[0] + span; x += kBlock) tables_[table][sub_of(x, y, z)] = kFull;
      }
    }
    return;
  }
  std::uint32_t& entry = tables_[table][sub_of(v[0], v[1], v[2])];
  if (entry == kFull) return;
  if (entry == kEmpty) {
    entry = static_cast<std::uint32_t>(bricks_.size());
    bricks_.emplace_back();
  }
  Brick& bits = bricks_[entry];
  const auto mask = static_cast<std::uint16_t>(((1U << span) - 1U) << (v[0] & (kBlock - 1)));
  for (int z = v[2]; z < v[2] + span; ++z) {
    for (int y = v[1]; y < v[1] + span; ++y) {
      bits[static_cast<std::size_t>((z & (kBlock - 1)) * kBlock + (y & (kBlock - 1)))] |= mask;
    }
  }
}

bool OccupancyMap::Impl::collides_near(const Vector3d& p, double r) const {
  const double reach = r + slack(r, 0.0);
  const double r2 = r * r;
  const int i0 = first(p.x() - reach, 0);
  const int i1 = last(p.x() + reach, 0);
  const int j1 = last(p.y() + reach, 1);
  const int k1 = last(p.z() + reach, 2);
  for (int k = first(p.z() - reach, 2); k <= k1; ++k) {
    const double gz = gap(lower(k, 2), upper(k, 2), p.z());
    const double gz2 = gz * gz;
    if (gz2 > r2) continue;
    for (int j = first(p.y() - reach, 1); j <= j1; ++j) {
      const double gy = gap(lower(j, 1), upper(j, 1), p.y());
      const double gzy = gz2 + gy * gy;
      if (gzy > r2) continue;
      const bool hit = any_in_row(i0, i1, j, k, [&](int i) {
        const double gx = gap(lower(i, 0), upper(i, 0), p.x());
        return gzy + gx * gx <= r2;
      });
      if (hit) return true;
    }
  }
  return false;
}

bool OccupancyMap::Impl::blocked_near(const Vector3d& a, const Vector3d& b, double r) const {
  const Vector3d d = b - a;
  const double reach = r + slack(r, d.cwiseAbs().maxCoeff());
  const Vector3d spread = Vector3d::Constant(reach);
  const Vector3d box_low = a.cwiseMin(b) - spread;
  const Vector3d box_high = a.cwiseMax(b) + spread;
  const double r2 = r * r;
  // Layer by layer, then row by row, the part of the segment that can reach
  // the layer / row (within `reach` of it) bounds the next coordinate, so the
  // voxels visited hug the capsule even for a long diagonal.
  const int k1 = last(box_high.z(), 2);
  for (int k = first(box_low.z(), 2); k <= k1; ++k) {
    double tz0 = 0.0;
    double tz1 = 1.0;
    if (!clip(a.z(), d.z(), lower(k, 2) - reach, upper(k, 2) + reach, tz0, tz1)) continue;
    const double ya = a.y() + tz0 * d.y();
    const double yb = a.y() + tz1 * d.y();
    const int j1 = last(std::max(ya, yb) + reach, 1);
    for (int j = first(std::min(ya, yb) - reach, 1); j <= j1; ++j) {
      double t0 = tz0;
      double t1 = tz1;
      if (!clip(a.y(), d.y(), lower(j, 1) - reach, upper(j, 1) + reach, t0, t1)) continue;
      const double xa = a.x() + t0 * d.x();
      const double xb = a.x() + t1 * d.x();
      const int i0 = first(std::min(xa, xb) - reach, 0);
      const int i1 = last(std::max(xa, xb) + reach, 0);
      const bool hit =
          any_in_row(i0, i1, j, k, [&](int i) { return segment_within(a, b, cube(i, j, k), r2); });
      if (hit) return true;
    }
  }
  return false;
}

namespace {

std::string shape_label(const char* kind, std::size_t index, const std::string& name) {
  return std::string("scene.") + kind + "[" + (name.empty() ? std::to_string(index) : name) + "]";
}

/// Keys (relative to the origin) of the voxels from `low` to `high` along one
/// axis, checked against the tree's range. Uses octomap's own rounding
/// (floor(x * (1 / res))) so that the keys agree with coordToKey.
std::pair<int, int> key_range(double low, double high, double factor, double resolution,
                              const std::string& label) {
  const double k0 = std::floor(low * factor);
  const double k1 = std::floor(high * factor);
  if (k0 < -kKeyOffset || k1 > kKeyOffset - 1) {
    const double range = kKeyOffset * resolution;
    fail(label + ": lies outside the map's range [" + detail::format_number(-range) + ", " +
         detail::format_number(range) + ") m at resolution " + detail::format_number(resolution));
  }
  return {static_cast<int>(k0), static_cast<int>(k1)};
}

struct Span3 {
  std::array<std::pair<int, int>, 3> keys;
  [[nodiscard]] double count() const {
    double n = 1.0;
    for (const auto& [k0, k1] : keys) n *= static_cast<double>(k1 - k0 + 1);
    return n;
  }
};

void require_finite(const Vector3d& v, const std::string& what) {
  if (!v.allFinite()) fail(what + ": must be finite, got " + detail::format_point(v));
}

void require_positive(double value, const std::string& what) {
  if (!std::isfinite(value)) fail(what + ": must be finite, got " + detail::format_number(value));
  if (!(value > 0.0)) fail(what + ": must be positive, got " + detail::format_number(value));
}

octomap::OcTreeKey key_of(int x, int y, int z) {
  return octomap::OcTreeKey(static_cast<octomap::key_type>(x + kKeyOffset),
                            static_cast<octomap::key_type>(y + kKeyOffset),
                            static_cast<octomap::key_type>(z + kKeyOffset));
}

/// The keys (relative to the origin) of the voxels a box reaches into, for
/// box_voxels and with_box. Allocates only to report a failure: the model's
/// change tests call it for every state they flag.
std::array<std::pair<int, int>, 3> reach_keys(const Box& box, double resolution,
                                              std::string_view where) {
  static constexpr std::array<const char*, 3> kAxis{"x", "y", "z"};
  if (!box.min.allFinite()) {
    fail(std::string(where) + ".min: must be finite, got " + detail::format_point(box.min));
  }
  if (!box.max.allFinite()) {
    fail(std::string(where) + ".max: must be finite, got " + detail::format_point(box.max));
  }
  for (int axis = 0; axis < 3; ++axis) {
    if (box.min[axis] > box.max[axis]) {
      fail(std::string(where) + ".max." + kAxis[axis] + ": must be at least min." + kAxis[axis] +
           " (" + detail::format_number(box.min[axis]) + "), got " +
           detail::format_number(box.max[axis]));
    }
  }
  // A face within 1e-9 voxels of a voxel boundary is on it: 0.3 / 0.1 is a
  // little above 3, and the voxel below 0.3 is not reached.
  constexpr double kOnFace = 1e-9;
  const double factor = 1.0 / resolution;
  std::array<std::pair<int, int>, 3> keys{};
  double count = 1.0;
  for (int axis = 0; axis < 3; ++axis) {
    const double k0 = std::floor(box.min[axis] * factor + kOnFace);
    const double k1 = std::max(k0, std::ceil(box.max[axis] * factor - kOnFace) - 1.0);
    if (k0 < -kKeyOffset || k1 > kKeyOffset - 1) {
      const double range = kKeyOffset * resolution;
      fail(std::string(where) + ": lies outside the map's range [" + detail::format_number(-range) +
           ", " + detail::format_number(range) + ") m at resolution " +
           detail::format_number(resolution));
    }
    keys[axis] = {static_cast<int>(k0), static_cast<int>(k1)};
    count *= k1 - k0 + 1.0;
  }
  if (count > static_cast<double>(OccupancyMap::kMaxSceneVoxels)) {
    fail(std::string(where) + ": spans more than " + std::to_string(OccupancyMap::kMaxSceneVoxels) +
         " voxels at resolution " + detail::format_number(resolution));
  }
  return keys;
}

}  // namespace

OccupancyMap::OccupancyMap() = default;

VoxelBlock OccupancyMap::box_voxels(const Box& box, std::string_view where) const {
  const double res = resolution();
  const std::array<std::pair<int, int>, 3> keys = reach_keys(box, res, where);
  VoxelBlock block;
  block.voxels = 1;
  for (int axis = 0; axis < 3; ++axis) {
    // As Impl::lower and upper compute a voxel's faces.
    block.min[axis] = static_cast<double>(keys[axis].first) * res;
    block.max[axis] = static_cast<double>(keys[axis].second + 1) * res;
    block.voxels *= static_cast<std::size_t>(keys[axis].second - keys[axis].first + 1);
  }
  return block;
}

OccupancyMap OccupancyMap::with_box(const Box& box, std::string_view where) const {
  const double res = resolution();
  const std::array<std::pair<int, int>, 3> keys = reach_keys(box, res, where);
  // A copy: the shared tree (and every map holding it) stays as it was.
  auto tree = impl_ != nullptr ? std::make_unique<octomap::OcTree>(*impl_->tree)
                               : std::make_unique<octomap::OcTree>(res);
  const float occupied = tree->getClampingThresMaxLog();
  for (int x = keys[0].first; x <= keys[0].second; ++x) {
    for (int y = keys[1].first; y <= keys[1].second; ++y) {
      for (int z = keys[2].first; z <= keys[2].second; ++z) {
        tree->setNodeValue(key_of(x, y, z), occupied, /*lazy_eval=*/true);
      }
    }
  }
  tree->updateInnerOccupancy();
  tree->prune();
  OccupancyMap map;
  map.impl_ = std::make_shared<const Impl>(std::move(tree));
  return map;
}

OccupancyMap OccupancyMap::from_scene(const Scene& scene) {
  const double res = scene.resolution;
  require_positive(res, "scene.resolution");
  if (!std::isfinite(res * 2.0 * kKeyOffset)) {
    fail("scene.resolution: too large, got " + detail::format_number(res));
  }
  const double factor = 1.0 / res;

  // Everything is checked before anything is built.
  std::vector<Span3> box_spans;
  std::vector<Span3> cylinder_spans;
  double visits = 0.0;
  const auto count = [&](const Span3& span, const std::string& label) {
    visits += span.count();
    if (visits > static_cast<double>(kMaxSceneVoxels)) {
      fail(label + ": the scene's shapes span more than " + std::to_string(kMaxSceneVoxels) +
           " voxels at resolution " + detail::format_number(res) + "; use a coarser resolution");
    }
  };
  for (std::size_t i = 0; i < scene.boxes.size(); ++i) {
    const Box& box = scene.boxes[i];
    const std::string label = shape_label("boxes", i, box.name);
    require_finite(box.min, label + ".min");
    require_finite(box.max, label + ".max");
    static constexpr std::array<const char*, 3> kAxis{"x", "y", "z"};
    for (int axis = 0; axis < 3; ++axis) {
      if (box.min[axis] > box.max[axis]) {
        fail(label + ".max." + kAxis[axis] + ": must be at least min." + kAxis[axis] + " (" +
             detail::format_number(box.min[axis]) + "), got " +
             detail::format_number(box.max[axis]));
      }
    }
    Span3 span;
    for (int axis = 0; axis < 3; ++axis) {
      span.keys[axis] = key_range(box.min[axis], box.max[axis], factor, res, label);
    }
    count(span, label);
    box_spans.push_back(span);
  }
  for (std::size_t i = 0; i < scene.cylinders.size(); ++i) {
    const Cylinder& cylinder = scene.cylinders[i];
    const std::string label = shape_label("cylinders", i, cylinder.name);
    if (!cylinder.centre.allFinite()) {
      fail(label + ".centre: must be finite, got (" + detail::format_number(cylinder.centre.x()) +
           ", " + detail::format_number(cylinder.centre.y()) + ")");
    }
    require_positive(cylinder.radius, label + ".radius");
    if (!std::isfinite(cylinder.base)) {
      fail(label + ".base: must be finite, got " + detail::format_number(cylinder.base));
    }
    require_positive(cylinder.height, label + ".height");
    Span3 span;
    span.keys[0] = key_range(cylinder.centre.x() - cylinder.radius,
                             cylinder.centre.x() + cylinder.radius, factor, res, label);
    span.keys[1] = key_range(cylinder.centre.y() - cylinder.radius,
                             cylinder.centre.y() + cylinder.radius, factor, res, label);
    span.keys[2] = key_range(cylinder.base, cylinder.base + cylinder.height, factor, res, label);
    count(span, label);
    cylinder_spans.push_back(span);
  }

  auto tree = std::make_unique<octomap::OcTree>(res);
  // The value a .bt file gives an occupied leaf, so that a saved and reloaded
  // tree holds the same values as this one.
  const float occupied = tree->getClampingThresMaxLog();
  const auto centre = [&](int key) {
    return tree->keyToCoord(static_cast<octomap::key_type>(key + kKeyOffset));
  };
  for (std::size_t i = 0; i < scene.boxes.size(); ++i) {
    const Box& box = scene.boxes[i];
    const auto& keys = box_spans[i].keys;
    for (int x = keys[0].first; x <= keys[0].second; ++x) {
      const double cx = centre(x);
      if (cx < box.min.x() || cx > box.max.x()) continue;
      for (int y = keys[1].first; y <= keys[1].second; ++y) {
        const double cy = centre(y);
        if (cy < box.min.y() || cy > box.max.y()) continue;
        for (int z = keys[2].first; z <= keys[2].second; ++z) {
          const double cz = centre(z);
          if (cz < box.min.z() || cz > box.max.z()) continue;
          tree->setNodeValue(key_of(x, y, z), occupied, /*lazy_eval=*/true);
        }
      }
    }
  }
  for (std::size_t i = 0; i < scene.cylinders.size(); ++i) {
    const Cylinder& cylinder = scene.cylinders[i];
    const auto& keys = cylinder_spans[i].keys;
    const double top = cylinder.base + cylinder.height;
    const double r2 = cylinder.radius * cylinder.radius;
    for (int x = keys[0].first; x <= keys[0].second; ++x) {
      const double dx = centre(x) - cylinder.centre.x();
      for (int y = keys[1].first; y <= keys[1].second; ++y) {
        const double dy = centre(y) - cylinder.centre.y();
        if (dx * dx + dy * dy > r2) continue;
        for (int z = keys[2].first; z <= keys[2].second; ++z) {
          const double cz = centre(z);
          if (cz < cylinder.base || cz > top) continue;
          tree->setNodeValue(key_of(x, y, z), occupied, /*lazy_eval=*/true);
        }
      }
    }
  }
  tree->updateInnerOccupancy();
  tree->prune();

  OccupancyMap map;
  map.impl_ = std::make_shared<const Impl>(std::move(tree));
  return map;
}

namespace {

/// What the lines before an OctoMap file's payload say.
struct Header {
  std::string id;
  std::uint64_t size = 0;
  double resolution = 0.0;
  std::size_t data = 0;  ///< offset of the payload
};

std::string_view trim(std::string_view text) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!text.empty() && blank(text.front())) text.remove_prefix(1);
  while (!text.empty() && blank(text.back())) text.remove_suffix(1);
  return text;
}

/// Parses the header strictly. OctoMap's own reader would print a warning
/// for an unknown keyword and an error for a missing or bad value; here they
/// are exceptions, and the payload is then handed to OctoMap's data readers
/// directly (its readBinary / AbstractOcTree::read wrappers print progress to
/// std::cerr on every successful read in the Debian build).
Header parse_header(std::string_view bytes, const std::string& where) {
  Header header;
  bool have_id = false;
  bool have_size = false;
  bool have_res = false;
  std::size_t pos = bytes.find('\n');  // past the first line, already checked
  while (pos != std::string_view::npos) {
    ++pos;
    const std::size_t end = bytes.find('\n', pos);
    const std::string_view line =
        trim(bytes.substr(pos, end == std::string_view::npos ? bytes.size() - pos : end - pos));
    pos = end;
    if (line.empty() || line.front() == '#') continue;
    const std::size_t split = line.find_first_of(" \t");
    const std::string_view key = line.substr(0, split);
    const std::string_view value =
        split == std::string_view::npos ? std::string_view{} : trim(line.substr(split));
    if (key == "data" && value.empty()) {
      header.data = end == std::string_view::npos ? bytes.size() : end + 1;
      if (!have_id) fail(where + ": header has no 'id' line");
      if (!have_size) fail(where + ": header has no 'size' line");
      if (!have_res) fail(where + ": header has no 'res' line");
      return header;
    }
    if (key == "id" && !value.empty() && value.find_first_of(" \t") == std::string_view::npos) {
      header.id = std::string(value);
      have_id = true;
    } else if (key == "size") {
      const auto [ptr, ec] =
          std::from_chars(value.data(), value.data() + value.size(), header.size);
      if (ec != std::errc{} || ptr != value.data() + value.size() || value.empty()) {
        fail(where + ": header 'size' is not a node count: '" + std::string(value) + "'");
      }
      have_size = true;
    } else if (key == "res") {
      const auto [ptr, ec] =
          std::from_chars(value.data(), value.data() + value.size(), header.resolution);
      if (ec != std::errc{} || ptr != value.data() + value.size() || value.empty() ||
          !std::isfinite(header.resolution * 2.0 * kKeyOffset) || !(header.resolution > 0.0)) {
        fail(where + ": header 'res' must be a positive resolution, got '" + std::string(value) +
             "'");
      }
      have_res = true;
    } else {
      fail(where + ": unexpected header line '" + std::string(line.substr(0, 80)) + "'");
    }
  }
  fail(where + ": header ends before its 'data' line");
}

/// Walks a binary (.bt) payload the way OccupancyOcTreeBase::readBinaryNode
/// reads it: per node two bytes, two bits per child (00 none, 01 free,
/// 10 occupied, 11 inner), then the inner children in order. Counts nodes;
/// false when the bytes run out or a node would sit below the tree's depth,
/// which OctoMap would not notice.
bool walk_binary(std::string_view data, std::size_t& pos, int depth, std::uint64_t& nodes) {
  if (data.size() - pos < 2) return false;
  const unsigned bits = static_cast<unsigned char>(data[pos]) |
                        (static_cast<unsigned>(static_cast<unsigned char>(data[pos + 1])) << 8U);
  pos += 2;
  for (unsigned child = 0; child < 8; ++child) {
    if (((bits >> (2 * child)) & 3U) != 0) ++nodes;
  }
  for (unsigned child = 0; child < 8; ++child) {
    if (((bits >> (2 * child)) & 3U) != 3U) continue;
    if (depth + 1 >= kTreeDepth) return false;
    if (!walk_binary(data, pos, depth + 1, nodes)) return false;
  }
  return true;
}

/// Walks a full (.ot) payload of OcTreeNodes the way
/// OcTreeBaseImpl::readNodesRecurs reads it: per node a float log-odds and a
/// byte of child flags, children depth first.
bool walk_full(std::string_view data, std::size_t& pos, int depth, std::uint64_t& nodes) {
  static_assert(sizeof(float) == 4);
  if (data.size() - pos < sizeof(float) + 1) return false;
  const unsigned children = static_cast<unsigned char>(data[pos + sizeof(float)]);
  pos += sizeof(float) + 1;
  ++nodes;
  if (children != 0 && depth >= kTreeDepth) return false;
  for (unsigned child = 0; child < 8; ++child) {
    if (((children >> child) & 1U) == 0) continue;
    if (!walk_full(data, pos, depth + 1, nodes)) return false;
  }
  return true;
}

std::string read_whole_file(const fs::path& path, const std::string& where) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (status.type() == fs::file_type::not_found) fail(where + ": no such file");
  if (ec) fail(where + ": cannot be examined: " + ec.message());
  if (fs::is_directory(status)) fail(where + ": is a directory, not a map file");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(where + ": cannot be opened for reading");
  std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) fail(where + ": could not be read");
  return bytes;
}

}  // namespace

OccupancyMap OccupancyMap::load(const fs::path& path) {
  const std::string where = "OccupancyMap::load: " + path.string();
  std::string bytes = read_whole_file(path, where);
  const std::string_view view(bytes);
  const std::string_view first_line = view.substr(0, view.find('\n'));
  const bool binary = first_line.starts_with(kBinaryHeader);
  if (!binary && !first_line.starts_with(kFullHeader)) {
    fail(where + ": not an OctoMap file (its first line is neither '" + std::string(kBinaryHeader) +
         "' nor '" + std::string(kFullHeader) + "')");
  }
  const Header header = parse_header(view, where);
  // A .bt payload holds only occupied / free, whatever occupancy tree wrote
  // it; an .ot payload holds the tree's own node type.
  if (!binary && header.id != "OcTree") {
    fail(where + ": holds an octree of type '" + header.id + "', not an OcTree");
  }
  if (header.size > 0) {
    std::uint64_t nodes = binary ? 1 : 0;  // walk_binary counts children only
    std::size_t pos = header.data;
    const bool whole = binary ? walk_binary(view, pos, 0, nodes) : walk_full(view, pos, 0, nodes);
    if (!whole) fail(where + ": tree data is truncated or malformed");
    if (nodes != header.size) {
      fail(where + ": header says " + std::to_string(header.size) + " nodes, the data holds " +
           std::to_string(nodes));
    }
  }

  auto tree = std::make_unique<octomap::OcTree>(header.resolution);
  if (header.size > 0) {
    std::istringstream stream(std::move(bytes));
    stream.seekg(static_cast<std::streamoff>(header.data));
    if (binary) {
      tree->readBinaryData(stream);
    } else {
      tree->readData(stream);
    }
    if (!stream || tree->size() != header.size) {
      fail(where + ": OctoMap could not read the tree data");
    }
  }
  OccupancyMap map;
  map.impl_ = std::make_shared<const Impl>(std::move(tree));
  return map;
}

void OccupancyMap::save(const fs::path& path) const {
  const std::string where = "OccupancyMap::save: " + path.string();
  const bool full = path.extension() == ".ot";
  std::unique_ptr<octomap::OcTree> placeholder;
  const octomap::OcTree* written = tree();
  if (written == nullptr) {
    placeholder = std::make_unique<octomap::OcTree>(resolution());
    written = placeholder.get();
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) fail(where + ": cannot be opened for writing");
  // OctoMap's header, written here rather than by writeBinary / write so that
  // the resolution keeps every digit (OctoMap writes six) and nothing is
  // printed; OctoMap's readers accept it unchanged.
  out << (full ? kFullHeader : kBinaryHeader) << "\n# written by abt::sar::OccupancyMap\n"
      << "id " << written->getTreeType() << "\nsize " << written->calcNumNodes() << "\nres "
      << detail::format_number(written->getResolution()) << "\ndata\n";
  if (written->getRoot() != nullptr) {
    if (full) {
      written->writeData(out);
    } else {
      written->writeBinaryNode(out, written->getRoot());
    }
  }
  out.close();
  if (!out) fail(where + ": could not be written");
}

bool OccupancyMap::collides(const Vector3d& position, double radius) const {
  if (!good_query(position, radius)) [[unlikely]] {
    reject_query(position, radius, "collides", "position");
  }
  return impl_ != nullptr && impl_->collides(position, radius);
}

bool OccupancyMap::path_blocked(const Vector3d& from, const Vector3d& to, double radius) const {
  if (!good_query(from, radius)) [[unlikely]]
    reject_query(from, radius, "path_blocked", "from");
  if (!good_query(to, radius)) [[unlikely]]
    reject_query(to, radius, "path_blocked", "to");
  return impl_ != nullptr && impl_->path_blocked(from, to, radius);
}

double OccupancyMap::resolution() const {
  return impl_ != nullptr ? impl_->resolution : Scene{}.resolution;
}

std::size_t OccupancyMap::occupied_voxels() const {
  return impl_ != nullptr ? static_cast<std::size_t>(impl_->voxels) : 0;
}

const octomap::OcTree* OccupancyMap::tree() const {
  return impl_ != nullptr ? impl_->tree.get() : nullptr;
}

}  // namespace abt::sar
