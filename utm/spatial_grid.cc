#include "utm/spatial_grid.h"

#include <algorithm>
#include <bit>
#include <cmath>

namespace utm {
namespace {

constexpr std::int64_t kCellClamp = std::int64_t{1} << 19;  // |cell coordinate| bound
constexpr std::int64_t kCellBias = std::int64_t{1} << 20;   // makes biased coords >= 0
constexpr std::uint64_t kAxisMask = (std::uint64_t{1} << 21) - 1;
// Rounding slack (in cells) of floor(x / cell): |x| / cell <= 2^19 gives a relative error of a
// few ulps, i.e. < 2.5e-10 cells; 5e-10 keeps a stencil of k cells exact for radius up to
// (k - 5e-10) cells.
constexpr double kReachSlackCells = 5e-10;

inline double SquaredDistance(double ax, double ay, double az, double bx, double by, double bz) {
  const double dx = bx - ax;
  const double dy = by - ay;
  const double dz = bz - az;
  return dx * dx + dy * dy + dz * dz;
}

}  // namespace

std::uint64_t SpatialGrid::PackCell(std::int64_t cx, std::int64_t cy, std::int64_t cz) {
  return (static_cast<std::uint64_t>(cx + kCellBias) & kAxisMask) |
         ((static_cast<std::uint64_t>(cy + kCellBias) & kAxisMask) << 21) |
         ((static_cast<std::uint64_t>(cz + kCellBias) & kAxisMask) << 42);
}

std::uint32_t SpatialGrid::Bucket(std::uint64_t key) const {
  return static_cast<std::uint32_t>((key * 0x9E3779B97F4A7C15ull) >> (64 - bucket_bits_));
}

std::int64_t SpatialGrid::CellCoord(double v) const {
  double c = std::floor(v * inv_cell_);
  // Written so that NaN also lands on a bound (callers never pass NaN, see Build).
  if (!(c >= -static_cast<double>(kCellClamp))) c = -static_cast<double>(kCellClamp);
  if (!(c <= static_cast<double>(kCellClamp))) c = static_cast<double>(kCellClamp);
  return static_cast<std::int64_t>(c);
}

int SpatialGrid::ReachCells(double radius_m) const {
  if (!(radius_m > 0.0)) return 1;
  const double cells = std::ceil(radius_m * inv_cell_ + kReachSlackCells);
  return static_cast<int>(std::clamp(cells, 1.0, static_cast<double>(kMaxReachCells)));
}

void SpatialGrid::Build(std::span<const Vec3> positions, std::span<const std::uint8_t> active,
                        double cell_size_m) {
  cell_size_ = (std::isfinite(cell_size_m) && cell_size_m > 0.0) ? cell_size_m : 1.0;
  inv_cell_ = 1.0 / cell_size_;
  const bool all_active = active.empty();

  // Pass 1: the indexed drones in ascending index order, with their cell keys.
  rank_index_.clear();
  rank_key_.clear();
  for (int a = 0; a < 3; ++a) {
    cell_lo_[a] = kCellClamp;
    cell_hi_[a] = -kCellClamp;
  }
  for (std::size_t i = 0; i < positions.size(); ++i) {
    if (!all_active && (i >= active.size() || active[i] == 0)) continue;
    const Vec3& p = positions[i];
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z())) continue;
    rank_index_.push_back(static_cast<std::int32_t>(i));
    const std::int64_t c[3] = {CellCoord(p.x()), CellCoord(p.y()), CellCoord(p.z())};
    for (int a = 0; a < 3; ++a) {
      cell_lo_[a] = std::min(cell_lo_[a], c[a]);
      cell_hi_[a] = std::max(cell_hi_[a], c[a]);
    }
    rank_key_.push_back(PackCell(c[0], c[1], c[2]));
  }
  const std::size_t n = rank_index_.size();

  // Hash table of at least 2n buckets (power of two) so that buckets hold ~1 cell each.
  const std::size_t want = std::max<std::size_t>(16, 2 * n);
  bucket_bits_ = std::bit_width(want - 1);
  const std::size_t num_buckets = std::size_t{1} << bucket_bits_;
  bucket_start_.assign(num_buckets + 1, 0);
  rank_bucket_.resize(n);
  for (std::size_t r = 0; r < n; ++r) {
    const std::uint32_t b = Bucket(rank_key_[r]);
    rank_bucket_[r] = b;
    ++bucket_start_[b + 1];
  }
  for (std::size_t b = 0; b < num_buckets; ++b) bucket_start_[b + 1] += bucket_start_[b];

  // Pass 2: stable counting sort into bucket order. After the loop bucket_start_[b] holds the
  // end of bucket b; shifting by one restores the starts.
  sorted_rank_.resize(n);
  sorted_index_.resize(n);
  sorted_key_.resize(n);
  sorted_pos_.resize(n);
  for (std::size_t r = 0; r < n; ++r) {
    const std::uint32_t slot = bucket_start_[rank_bucket_[r]]++;
    sorted_rank_[slot] = static_cast<std::uint32_t>(r);
    const std::int32_t i = rank_index_[r];
    sorted_index_[slot] = i;
    sorted_key_[slot] = rank_key_[r];
    sorted_pos_[slot] = positions[i];
  }
  for (std::size_t b = num_buckets; b > 0; --b) bucket_start_[b] = bucket_start_[b - 1];
  bucket_start_[0] = 0;
  // One bit per bucket (a few KB, stays in L1): most probed neighbour cells are empty.
  occupied_.assign((num_buckets + 63) / 64, 0);
  for (std::size_t r = 0; r < n; ++r) {
    occupied_[rank_bucket_[r] >> 6] |= std::uint64_t{1} << (rank_bucket_[r] & 63);
  }
}

template <typename Visit>
void SpatialGrid::VisitCell(std::uint64_t key, Visit&& visit) const {
  const std::uint32_t b = Bucket(key);
  if ((occupied_[b >> 6] & (std::uint64_t{1} << (b & 63))) == 0) return;
  const std::uint32_t end = bucket_start_[b + 1];
  for (std::uint32_t s = bucket_start_[b]; s < end; ++s) {
    if (sorted_key_[s] == key) visit(s);
  }
}

void SpatialGrid::FindSlotPairs(double radius_m, std::vector<IndexPair>* slot_pairs) {
  slot_pairs->clear();
  FindSlotPairsIn(radius_m, 0, num_buckets(), members_scratch_, slot_pairs);
}

void SpatialGrid::FindSlotPairsIn(double radius_m, std::size_t bucket_begin, std::size_t bucket_end,
                                  std::vector<std::uint32_t>& members,
                                  std::vector<IndexPair>* slot_pairs) const {
  if (sorted_index_.size() < 2) return;
  const int k = ReachCells(radius_m);
  const double r = std::min(std::max(radius_m, 0.0), kMaxReachCells * cell_size_);
  const double r2 = r * r;

  // Cell by cell: the members of a cell are tested against the members of each of its
  // (2k+1)^3 neighbour cells (itself included); the rank test keeps each pair once.
  for (std::size_t b = bucket_begin; b < std::min(bucket_end, num_buckets()); ++b) {
    const std::uint32_t begin = bucket_start_[b], end = bucket_start_[b + 1];
    for (std::uint32_t s = begin; s < end; ++s) {
      const std::uint64_t key = sorted_key_[s];
      bool seen = false;  // cells sharing a bucket: handle each key at its first slot only
      for (std::uint32_t t = begin; t < s && !seen; ++t) seen = sorted_key_[t] == key;
      if (seen) continue;
      members.clear();
      for (std::uint32_t t = s; t < end; ++t) {
        if (sorted_key_[t] == key) members.push_back(t);
      }
      const std::int64_t cx = static_cast<std::int64_t>(key & kAxisMask) - kCellBias;
      const std::int64_t cy = static_cast<std::int64_t>((key >> 21) & kAxisMask) - kCellBias;
      const std::int64_t cz = static_cast<std::int64_t>((key >> 42) & kAxisMask) - kCellBias;
      // The stencil, clipped to the occupied cell range (thin altitude bands scan one layer).
      const std::int64_t x0 = std::max(cx - k, cell_lo_[0]), x1 = std::min(cx + k, cell_hi_[0]);
      const std::int64_t y0 = std::max(cy - k, cell_lo_[1]), y1 = std::min(cy + k, cell_hi_[1]);
      const std::int64_t z0 = std::max(cz - k, cell_lo_[2]), z1 = std::min(cz + k, cell_hi_[2]);
      for (std::int64_t z = z0; z <= z1; ++z) {
        for (std::int64_t y = y0; y <= y1; ++y) {
          for (std::int64_t x = x0; x <= x1; ++x) {
            VisitCell(PackCell(x, y, z), [&](std::uint32_t w) {
              const std::uint32_t rw = sorted_rank_[w];
              const Vec3& pw = sorted_pos_[w];
              const double xw = pw.x(), yw = pw.y(), zw = pw.z();
              for (const std::uint32_t u : members) {
                const std::uint32_t ru = sorted_rank_[u];
                if (ru >= rw) continue;
                const Vec3& pu = sorted_pos_[u];
                if (SquaredDistance(pu.x(), pu.y(), pu.z(), xw, yw, zw) <= r2) {
                  slot_pairs->push_back(
                      {static_cast<std::int32_t>(u), static_cast<std::int32_t>(w)});
                }
              }
            });
          }
        }
      }
    }
  }
}

void SpatialGrid::FindPairs(double radius_m, std::vector<IndexPair>* pairs) {
  FindSlotPairs(radius_m, &found_);
  for (IndexPair& p : found_) {  // slots -> ranks
    p.i = static_cast<std::int32_t>(sorted_rank_[static_cast<std::size_t>(p.i)]);
    p.j = static_cast<std::int32_t>(sorted_rank_[static_cast<std::size_t>(p.j)]);
  }
  const std::size_t n = sorted_index_.size();
  // Counting sort by the first rank, then each (short) row by the second; ranks ascend with
  // drone indices, so this is the (i, j) order.
  row_start_.assign(n + 1, 0);
  for (const IndexPair& p : found_) ++row_start_[static_cast<std::size_t>(p.i) + 1];
  for (std::size_t r0 = 0; r0 < n; ++r0) row_start_[r0 + 1] += row_start_[r0];
  pairs->resize(found_.size());
  for (const IndexPair& p : found_) (*pairs)[row_start_[static_cast<std::size_t>(p.i)]++] = p;
  std::uint32_t row_begin = 0;
  for (std::size_t r0 = 0; r0 < n; ++r0) {
    const std::uint32_t row_end = row_start_[r0];  // now the end of row r0
    if (row_end - row_begin > 1) {
      std::sort(pairs->begin() + row_begin, pairs->begin() + row_end,
                [](const IndexPair& a, const IndexPair& c) { return a.j < c.j; });
    }
    row_begin = row_end;
  }
  for (IndexPair& p : *pairs) {
    p.i = rank_index_[static_cast<std::size_t>(p.i)];
    p.j = rank_index_[static_cast<std::size_t>(p.j)];
  }
}

void SpatialGrid::FindNeighbours(const Vec3& p, double radius_m,
                                 std::vector<std::int32_t>* neighbours) const {
  neighbours->clear();
  if (sorted_index_.empty() || !std::isfinite(p.x()) || !std::isfinite(p.y()) ||
      !std::isfinite(p.z())) {
    return;
  }
  const int k = ReachCells(radius_m);
  const double r = std::min(std::max(radius_m, 0.0), kMaxReachCells * cell_size_);
  const double r2 = r * r;
  const std::int64_t cx = CellCoord(p.x()), cy = CellCoord(p.y()), cz = CellCoord(p.z());
  const std::int64_t x0 = std::max(cx - k, cell_lo_[0]), x1 = std::min(cx + k, cell_hi_[0]);
  const std::int64_t y0 = std::max(cy - k, cell_lo_[1]), y1 = std::min(cy + k, cell_hi_[1]);
  const std::int64_t z0 = std::max(cz - k, cell_lo_[2]), z1 = std::min(cz + k, cell_hi_[2]);
  for (std::int64_t z = z0; z <= z1; ++z) {
    for (std::int64_t y = y0; y <= y1; ++y) {
      for (std::int64_t x = x0; x <= x1; ++x) {
        VisitCell(PackCell(x, y, z), [&](std::uint32_t t) {
          const Vec3& q = sorted_pos_[t];
          if (SquaredDistance(p.x(), p.y(), p.z(), q.x(), q.y(), q.z()) <= r2) {
            neighbours->push_back(sorted_index_[t]);
          }
        });
      }
    }
  }
  std::sort(neighbours->begin(), neighbours->end());
}

}  // namespace utm
