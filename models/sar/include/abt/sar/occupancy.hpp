#pragma once
/// The environment's obstacles as an OctoMap occupancy tree (the paper's
/// Mapping module): built from a scene of boxes and cylinders, or loaded from
/// a `.bt` / `.ot` file. The planner asks two questions of it: would the UAV
/// crash at a position, and is there an obstacle on the path of an action.
/// OctoMap stays inside the implementation; this header names only its tree
/// type.

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace octomap {
class OcTree;
}

namespace abt::sar {

/// An axis-aligned box, corners in the local frame (m).
struct Box {
  std::string name;
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
};

/// An upright cylinder standing on z = base (a tree's canopy, a pole).
struct Cylinder {
  std::string name;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0.0;
  double base = 0.0;
  double height = 0.0;
};

/// What an occupancy map is built from.
struct Scene {
  double resolution = 0.25;  ///< voxel edge (m)
  std::vector<Box> boxes;
  std::vector<Cylinder> cylinders;
};

/// The voxels `OccupancyMap::with_box` fills: a block of whole voxels, from
/// the lower corner of the lowest to the upper corner of the highest (m).
struct VoxelBlock {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  std::size_t voxels = 0;
};

/// Voxels are cubes aligned to multiples of the resolution from the origin
/// (OctoMap's keys), so a shape's occupied extent is its extent rounded to
/// voxel centres: a 5 m cylinder on z = 0 at 0.25 m fills voxels up to
/// exactly z = 5.0. Copies share the (immutable) map, so copying is cheap
/// and concurrent queries are safe.
class OccupancyMap {
 public:
  /// The most voxel centres `from_scene` will visit (the sum over the shapes'
  /// bounding boxes), so that a typo in a resolution cannot exhaust memory.
  static constexpr std::size_t kMaxSceneVoxels = std::size_t{1} << 24;

  /// No obstacles at all, and no tree.
  OccupancyMap();

  /// Every voxel whose centre lies inside (or on) a box or cylinder is
  /// occupied. Throws abt::InvalidArgument naming the shape (its name, or its
  /// index when unnamed) for a non-finite value, a box with min > max, a
  /// non-positive radius or height, a shape outside the tree's range
  /// (+-32768 voxels about the origin), more than kMaxSceneVoxels voxels to
  /// visit, or a non-positive or non-finite resolution.
  [[nodiscard]] static OccupancyMap from_scene(const Scene& scene);

  /// Reads a binary (`.bt`) or full (`.ot`) OctoMap file holding an `OcTree`;
  /// the format is told by the file's first line, not its name. A `.bt` from
  /// any occupancy tree type loads (it holds only occupied / free). Throws
  /// abt::InvalidArgument naming the path when the file is missing,
  /// unreadable, truncated or malformed, or is an `.ot` of another tree type.
  /// Prints nothing.
  [[nodiscard]] static OccupancyMap load(const std::filesystem::path& path);

  /// Writes the tree as a binary `.bt` file, or as a full `.ot` file when the
  /// path ends in `.ot` (keeps log-odds rather than only occupied / free).
  /// A default-constructed map writes an empty tree. Throws
  /// abt::InvalidArgument naming the path when it cannot be written.
  void save(const std::filesystem::path& path) const;

  /// Whether an occupied voxel's cube comes within `radius` of `position` (a
  /// sphere around the UAV); touching counts. Unknown and free space are
  /// free. Throws abt::InvalidArgument for a non-finite position or a
  /// negative or non-finite radius.
  [[nodiscard]] bool collides(const Eigen::Vector3d& position, double radius) const;

  /// Whether an occupied voxel's cube comes within `radius` of the straight
  /// segment from `from` to `to` (the volume the UAV sweeps on that move);
  /// touching counts, and `from == to` is `collides(from, radius)`. Throws
  /// like collides().
  [[nodiscard]] bool path_blocked(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                                  double radius) const;

  /// The voxels that `with_box(box)` fills: every voxel the box reaches into
  /// (shares more than a face with it; a box flat along an axis fills the
  /// voxels it lies in). Unlike `from_scene`, which rounds a shape to voxel
  /// centres, this never drops a thin obstacle: a discovered obstacle is
  /// rather too large than missing. Throws abt::InvalidArgument naming
  /// `where` for a non-finite corner, min > max on an axis, a box outside the
  /// tree's range or one of more than kMaxSceneVoxels voxels. Allocates
  /// nothing on success.
  [[nodiscard]] VoxelBlock box_voxels(const Box& box, std::string_view where = "box") const;

  /// A new map: this one with the voxels of `box_voxels(box)` occupied, at
  /// this map's resolution (a default-constructed map gives a tree at
  /// Scene's default). This map, and every copy sharing its tree, is left as
  /// it was. Costs a copy of the tree and a rebuild of the collision index.
  /// Throws like box_voxels().
  [[nodiscard]] OccupancyMap with_box(const Box& box, std::string_view where = "box") const;

  /// The voxel edge (m); a default-constructed map reports Scene's default.
  [[nodiscard]] double resolution() const;
  /// Occupied voxels at the finest resolution: a pruned leaf of edge 4 * res
  /// counts 64.
  [[nodiscard]] std::size_t occupied_voxels() const;
  [[nodiscard]] bool empty() const { return occupied_voxels() == 0; }

  /// The OctoMap tree, for callers that link OctoMap themselves (drawing,
  /// export); null only for a default-constructed map (a scene or file with
  /// no obstacles still has its, empty, tree).
  [[nodiscard]] const octomap::OcTree* tree() const;

 private:
  /// The tree plus the collision index built from it once; null for a
  /// default-constructed (or moved-from) map.
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

}  // namespace abt::sar
