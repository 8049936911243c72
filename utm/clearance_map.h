// ClearanceMap: the scenario's static obstacles in an OctoMap OcTree, answering the directional
// clearance queries of the observation (distance to the nearest obstacle surface or airspace
// boundary along a ray, capped at the LiDAR range). Definitions, error bound and the measured
// cost of the query method are in docs/clearance-and-routes.md.
#pragma once

#include <octomap/OcTree.h>

#include <array>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "utm/geometry.h"

namespace utm {

/// Why a ClearanceMap could not be built: which input is at fault, so that a scenario loader can
/// point at the field (the resolution, the airspace, one obstacle, or the .bt file).
class ClearanceMapError : public std::invalid_argument {
 public:
  enum class Cause { kResolution, kAirspace, kObstacle, kOctomapFile };
  /// `obstacle`: index into the constructor's obstacles for kObstacle, -1 otherwise.
  ClearanceMapError(Cause cause, int obstacle, const std::string& what)
      : std::invalid_argument(what), cause_(cause), obstacle_(obstacle) {}
  Cause cause() const { return cause_; }
  /// Index of the offending obstacle (kObstacle), -1 otherwise.
  int obstacle() const { return obstacle_; }

 private:
  Cause cause_;
  int obstacle_;
};

/// Size of a ClearanceMap of declared obstacles, computed before anything is allocated
/// (ClearanceMap::estimate). The constructor refuses a map whose estimate exceeds the limits.
struct ClearanceMapEstimate {
  /// Largest estimated memory of one map [bytes] (1 GiB): OcTree leaves plus distance grid.
  static constexpr double kMaxBytes = 1024.0 * 1024.0 * 1024.0;
  /// Largest distance grid [voxels] (2^27): its distance transform costs ~30 operations per
  /// voxel, so this also bounds the build time (seconds).
  static constexpr double kMaxGridCells = 134217728.0;
  /// Estimated OcTree memory per inserted voxel [bytes] (48 measured for dense boxes with
  /// OctoMap 1.9 on 64-bit Linux, rounded up for sparser shapes).
  static constexpr double kBytesPerVoxel = 64.0;
  /// OctoMap's 16-bit keys: the airspace must lie within +-kKeyRangeVoxels * resolution of the
  /// origin (strictly).
  static constexpr double kKeyRangeVoxels = 32766.0;

  double voxels = 0.0;      ///< occupied voxels the obstacles insert (box bounds for cylinders)
  double grid_cells = 0.0;  ///< voxels of the bounding box of those voxels (distance grid)
  double bytes = 0.0;       ///< kBytesPerVoxel * voxels + grid_cells [bytes]
  /// Index of the first obstacle after which the running estimate exceeds kMaxBytes or
  /// kMaxGridCells; -1 when the map fits.
  int first_over = -1;
};

/// Immutable occupancy map of the obstacles plus the airspace box.
///
/// Obstacles are voxelised conservatively: every voxel (cube of edge `resolution`, on OctoMap's
/// grid, faces at integer multiples of the resolution) whose open interior overlaps the open
/// interior of a declared box/cylinder, or of an occupied leaf of the optional .bt file, is an
/// occupied leaf. Free space is left unknown and counts as free. Only voxels that
/// overlap the airspace (grown by one voxel) are stored: rays never leave the airspace.
///
/// Clearance error bound (obstacles; the boundary part is exact): with `true` the exact distance
/// along the ray to the first declared obstacle surface and `reported` the value returned,
///   * reported <= true (never optimistic; up to float rounding ~1e-5 m of OctoMap's float
///     coordinates), and
///   * the point p + reported * dir lies on a voxel that touches the obstacle, so it is within
///     sqrt(3) * resolution of the obstacle surface; for a ray perpendicular to a box face,
///     true - reported < resolution, and = 0 when the face lies on the voxel grid.
///
/// Query method (chosen by measurement, see the doc): after the OcTree is built, its occupied
/// voxels are copied once into a precomputed byte grid over their bounding box holding, per
/// voxel, the chessboard (L-infinity) distance in voxels to the nearest occupied voxel (0 =
/// occupied, clamped at 255). A ray walks this grid voxel by voxel (3D DDA, the same traversal
/// as OcTree::castRay, so the same voxels are hit) and jumps (d - 1) voxel lengths wherever the
/// distance d >= 2, which cannot skip an occupied voxel. Memory: one byte per voxel of the
/// obstacles' bounding box.
///
/// Thread safety: all const methods may be called concurrently (no mutable state; OctoMap's
/// search is const and uses no caches).
class ClearanceMap {
 public:
  /// Builds the map.
  /// @param airspace   flyable volume [m]; requires lo < hi on every axis and the box must fit
  ///                   OctoMap's key range (|coordinate| < 32768 * resolution_m).
  /// @param obstacles  declared obstacles [m]; may be empty (then no tree is queried at all).
  /// @param resolution_m  voxel edge [m], > 0 (typical 0.1 .. 1).
  /// @param octomap_bt_file  optional OctoMap binary (.bt) file whose occupied leaves are merged
  ///                   (resampled onto this map's grid, any source resolution); "" for none.
  /// @throws ClearanceMapError (a std::invalid_argument) naming the value or the file, with its
  ///         cause: resolution <= 0 / not finite (kResolution), an invalid airspace or one
  ///         outside the key range (kAirspace), an obstacle with non-finite coordinates or after
  ///         which the estimate() exceeds its limits (kObstacle, checked for all obstacles before
  ///         anything is allocated), an unreadable / invalid .bt file or one whose leaves take
  ///         the map over the limits (kOctomapFile).
  ClearanceMap(const Aabb& airspace, const std::vector<Obstacle>& obstacles, double resolution_m,
               const std::string& octomap_bt_file = "");

  /// The size of the map of `obstacles` (no .bt file) at `resolution_m` [m] > 0 in `airspace`
  /// (lo < hi), without building it: voxels clipped to the airspace grown by one voxel, as the
  /// constructor inserts them. Cost: O(obstacles).
  static ClearanceMapEstimate estimate(const Aabb& airspace, const std::vector<Obstacle>& obstacles,
                                       double resolution_m);

  /// Distance [m] from p along unit_dir to the nearest occupied voxel face or the airspace
  /// boundary, whichever is nearer, capped at max_range_m. The boundary distance is exact
  /// (analytic ray/box exit); the obstacle distance is quantised as documented above.
  /// Returns 0 when p is inside an occupied voxel (inside an obstacle), outside the airspace,
  /// when max_range_m <= 0, or on non-finite input / zero direction. unit_dir is normalised
  /// internally. Never throws; safe for concurrent calls.
  double clearance(const Vec3& p, const Vec3& unit_dir, double max_range_m) const noexcept;

  /// The six sector clearances [m] at p, each the clearance() of the sector's centre ray, in
  /// this fixed order: forward (= heading), back (= -heading), left (= z x heading), right
  /// (= -left), up (+z), down (-z). heading_unit_horizontal is projected onto the horizontal
  /// plane and normalised; if its horizontal part is zero, forward = +x.
  std::array<double, 6> sectors(const Vec3& p, const Vec3& heading_unit_horizontal,
                                double max_range_m) const noexcept;
  /// sectors() inside a smaller flyable box `walls` (e.g. an episode's geofence within the
  /// map's airspace): each ray is also capped where it leaves `walls`; all six are 0 when p is
  /// outside `walls`.
  std::array<double, 6> sectors(const Vec3& p, const Vec3& heading_unit_horizontal,
                                double max_range_m, const Aabb& walls) const noexcept;

  /// Indices into the array returned by sectors().
  enum Sector : int { kForward = 0, kBack = 1, kLeft = 2, kRight = 3, kUp = 4, kDown = 5 };

  /// True when p lies in an occupied voxel (inside an obstacle, up to the voxelisation).
  bool occupied(const Vec3& p) const noexcept;

  /// The occupancy tree (occupied leaves only; free space unknown).
  const octomap::OcTree& tree() const { return *tree_; }

  /// Voxel edge [m].
  double resolution() const { return resolution_; }

  /// The airspace box the map was built for [m].
  const Aabb& airspace() const { return airspace_; }

  /// True when the map holds at least one occupied voxel.
  bool hasObstacles() const { return has_occupied_; }

 private:
  void insertBox(const Aabb& box);
  void insertCylinder(const Obstacle& cyl);
  void mergeBtFile(const std::string& path, const std::vector<Obstacle>& obstacles);
  void buildDistanceGrid();
  double obstacleDistance(const Vec3& p, const Vec3& d, double range) const noexcept;
  std::size_t cell(long x, long y, long z) const {
    return static_cast<std::size_t>((x * grid_n_[1] + y) * grid_n_[2] + z);
  }

  Aabb airspace_;
  double resolution_;
  std::unique_ptr<octomap::OcTree> tree_;
  bool has_occupied_ = false;
  // Distance grid over the occupied voxels' bounding box: voxel (i, j, k) of the grid is the
  // map voxel grid_lo_ + (i, j, k), spanning [index * res, (index + 1) * res] per axis.
  long grid_lo_[3] = {0, 0, 0};
  long grid_n_[3] = {0, 0, 0};
  Aabb grid_box_;                   // world box covered by the grid [m]
  std::vector<std::uint8_t> grid_;  // chessboard distance in voxels, 0 = occupied
};

}  // namespace utm
