// Uniform hash grid over drone positions: the neighbour index behind conflict detection.
// Rebuilt from scratch every step in O(N) (counting sort of the active drones into hashed
// cells); queries return every pair / neighbour within a radius, in a deterministic sorted
// order. All buffers are reused, so after the first few steps (warm-up) neither Build nor the
// queries allocate, as long as the number of drones and of pairs does not grow.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "utm/geometry.h"

namespace utm {

/// An unordered pair of drone indices, stored with i < j.
struct IndexPair {
  std::int32_t i = 0;  ///< smaller drone index, >= 0
  std::int32_t j = 0;  ///< larger drone index, > i
  friend bool operator==(const IndexPair&, const IndexPair&) = default;
};

/// Uniform 3-D grid of cubic cells of edge `cell_size`, stored as a hash table (only occupied
/// cells cost memory, so the airspace may be unbounded). Cell (cx, cy, cz) holds the points with
/// floor(x / cell_size) == cx (same for y, z); a point exactly on a cell face belongs to the
/// upper cell. Cell coordinates are clamped to +-2^19, i.e. positions up to 524288 cell edges
/// from the origin are indexed exactly; farther points share edge cells (still correct, only
/// slower).
class SpatialGrid {
 public:
  /// Largest supported ratio radius / cell_size of a query (a query scans (2k+1)^3 cells with
  /// k = ceil(radius / cell_size)).
  static constexpr int kMaxReachCells = 8;

  /// Indexes the drones i with active[i] != 0 (all drones when `active` is empty).
  /// positions: world-frame positions [m], finite; `active` empty or of the same size.
  /// cell_size_m: cell edge [m], > 0 (values <= 0 or non-finite are replaced by 1 m).
  /// Non-finite positions are not indexed. Cost O(N); the grid keeps no reference to
  /// `positions` beyond this call (it copies the coordinates it needs).
  void Build(std::span<const Vec3> positions, std::span<const std::uint8_t> active,
             double cell_size_m);

  /// Replaces *pairs with every pair (i < j) of indexed drones whose Euclidean distance
  /// (computed as (p_j - p_i).squaredNorm() <= radius_m^2) is within radius_m [m], sorted by
  /// (i, j) ascending. radius_m in [0, kMaxReachCells * cell_size]; larger radii are reduced to
  /// that bound. Cost O(N * points in the (2k+1)^3 surrounding cells), where
  /// k = ceil(radius / cell_size + 5e-10): a radius up to (1 - 1e-9) * cell_size scans the 27
  /// cells around each drone. Not const because it uses an internal scratch buffer.
  void FindPairs(double radius_m, std::vector<IndexPair>* pairs);

  /// Like FindPairs but faster for callers that only need the pairs' data: replaces *slot_pairs
  /// with the same pairs as *slot* numbers (see slot_index / slot_position), each pair {a, b}
  /// with slot_index(a) < slot_index(b), in the grid's cell order (deterministic for a given
  /// input, but not sorted). The drones of one cell occupy consecutive slots, so reading
  /// per-slot data in this order is cache friendlier than by drone index.
  void FindSlotPairs(double radius_m, std::vector<IndexPair>* slot_pairs);

  /// Buckets of the cell hash table, the unit of work of FindSlotPairsIn.
  std::size_t num_buckets() const { return bucket_start_.empty() ? 0 : bucket_start_.size() - 1; }
  /// The part of FindSlotPairs' output whose first slot lies in buckets [bucket_begin,
  /// bucket_end), in the same order, APPENDED to *slot_pairs; the ranges of a partition of
  /// [0, num_buckets()) together give exactly FindSlotPairs' pairs. `members` is the caller's
  /// scratch, so concurrent calls (e.g. one range per thread) are safe.
  void FindSlotPairsIn(double radius_m, std::size_t bucket_begin, std::size_t bucket_end,
                       std::vector<std::uint32_t>& members,
                       std::vector<IndexPair>* slot_pairs) const;

  /// Drone index held by slot s, s < size().
  std::int32_t slot_index(std::size_t s) const { return sorted_index_[s]; }
  /// Position [m] of the drone in slot s (an exact copy of the Build input), s < size().
  const Vec3& slot_position(std::size_t s) const { return sorted_pos_[s]; }
  /// Drone index per slot (size() entries).
  std::span<const std::int32_t> slot_indices() const { return sorted_index_; }

  /// Replaces *neighbours with the indices of the indexed drones within radius_m [m] of `p`
  /// (same distance test and radius range as FindPairs), ascending. A drone located at `p`
  /// itself is included; callers filter their own index.
  void FindNeighbours(const Vec3& p, double radius_m, std::vector<std::int32_t>* neighbours) const;

  /// Number of indexed (active, finite) drones of the last Build.
  std::size_t size() const { return sorted_index_.size(); }
  /// Cell edge of the last Build [m].
  double cell_size() const { return cell_size_; }

 private:
  // Packed cell key (21 bits per axis, biased) and its hash bucket.
  static std::uint64_t PackCell(std::int64_t cx, std::int64_t cy, std::int64_t cz);
  std::uint32_t Bucket(std::uint64_t key) const;
  std::int64_t CellCoord(double v) const;
  int ReachCells(double radius_m) const;
  // Calls visit(slot) for every slot whose cell key is `key` (scan of one bucket).
  template <typename Visit>
  void VisitCell(std::uint64_t key, Visit&& visit) const;

  double cell_size_ = 1.0;
  double inv_cell_ = 1.0;
  int bucket_bits_ = 0;
  // Bounding box of the occupied cells (lo > hi when empty).
  std::int64_t cell_lo_[3] = {0, 0, 0};
  std::int64_t cell_hi_[3] = {-1, -1, -1};
  // Pass-1 buffers, per indexed drone in ascending drone index ("rank" order).
  std::vector<std::int32_t> rank_index_;
  std::vector<std::uint64_t> rank_key_;
  std::vector<std::uint32_t> rank_bucket_;
  // Per indexed drone in bucket ("slot") order: a stable counting sort of the ranks.
  std::vector<std::int32_t> sorted_index_;
  std::vector<std::uint32_t> sorted_rank_;
  std::vector<std::uint64_t> sorted_key_;
  std::vector<Vec3> sorted_pos_;  // copies of the positions
  // bucket_start_[b] .. bucket_start_[b + 1] is bucket b's slot range.
  std::vector<std::uint32_t> bucket_start_;
  std::vector<std::uint64_t> occupied_;  // bit b set when bucket b is not empty
  // Scratch: members (slots) of the current cell, pairs of ranks found, row starts.
  std::vector<std::uint32_t> members_scratch_;
  std::vector<IndexPair> found_;
  std::vector<std::uint32_t> row_start_;
};

}  // namespace utm
