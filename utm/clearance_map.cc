#include "utm/clearance_map.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace utm {
namespace {

// Snapping tolerance (in voxels) so that faces lying on the grid are voxelised exactly.
constexpr double kSnap = 1e-9;
// Largest OctoMap binary file read [bytes] (256 MiB).
constexpr std::uintmax_t kMaxBtFileBytes = std::uintmax_t{256} << 20;

octomap::point3d toPoint(const Vec3& v) {
  return octomap::point3d(static_cast<float>(v.x()), static_cast<float>(v.y()),
                          static_cast<float>(v.z()));
}

std::string vecText(const Vec3& v) {
  std::ostringstream s;
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}

// Voxel index range [first, last] of voxels [i*res, (i+1)*res] whose open interior overlaps the
// open interval (lo, hi).
// Indices are clamped to +-2^52 before the conversion (an unbounded or non-finite extent, e.g.
// of a damaged OctoMap file, clips to the airspace instead of overflowing); a NaN bound gives an
// empty range.
void voxelRange(double lo, double hi, double res, long& first, long& last) {
  constexpr double kMaxIndex = 4503599627370496.0;  // 2^52
  const double f = std::floor(lo / res + kSnap);
  const double l = std::ceil(hi / res - kSnap);
  if (std::isnan(f) || std::isnan(l)) {
    first = 0;
    last = -1;
    return;
  }
  first = static_cast<long>(std::clamp(f, -kMaxIndex, kMaxIndex));
  last = static_cast<long>(std::clamp(l, -kMaxIndex, kMaxIndex)) - 1;
}

// Voxel index box of `b` clipped to the airspace grown by one voxel (as inserted); false when
// empty.
bool clippedRange(const Aabb& b, const Aabb& airspace, double res, long lo[3], long hi[3]) {
  for (int i = 0; i < 3; ++i) {
    long a0 = 0, a1 = 0;
    voxelRange(b.lo[i], b.hi[i], res, lo[i], hi[i]);
    voxelRange(airspace.lo[i], airspace.hi[i], res, a0, a1);
    lo[i] = std::max(lo[i], a0 - 1);
    hi[i] = std::min(hi[i], a1 + 1);
    if (lo[i] > hi[i]) return false;
  }
  return true;
}

}  // namespace

ClearanceMapEstimate ClearanceMap::estimate(const Aabb& airspace,
                                            const std::vector<Obstacle>& obstacles,
                                            double resolution_m) {
  ClearanceMapEstimate e;
  long box_lo[3] = {0, 0, 0}, box_hi[3] = {-1, -1, -1};
  bool any = false;
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    long lo[3], hi[3];
    if (!clippedRange(obstacles[k].bounds(), airspace, resolution_m, lo, hi)) continue;
    e.voxels += static_cast<double>(hi[0] - lo[0] + 1) * (hi[1] - lo[1] + 1) * (hi[2] - lo[2] + 1);
    for (int i = 0; i < 3; ++i) {
      box_lo[i] = any ? std::min(box_lo[i], lo[i]) : lo[i];
      box_hi[i] = any ? std::max(box_hi[i], hi[i]) : hi[i];
    }
    any = true;
    e.grid_cells = static_cast<double>(box_hi[0] - box_lo[0] + 1) * (box_hi[1] - box_lo[1] + 1) *
                   (box_hi[2] - box_lo[2] + 1);
    e.bytes = ClearanceMapEstimate::kBytesPerVoxel * e.voxels + e.grid_cells;
    if (e.first_over < 0 && (e.bytes > ClearanceMapEstimate::kMaxBytes ||
                             e.grid_cells > ClearanceMapEstimate::kMaxGridCells)) {
      e.first_over = static_cast<int>(k);
    }
  }
  return e;
}

namespace {

std::string mib(double bytes) { return std::to_string(std::llround(bytes / (1 << 20))) + " MiB"; }

std::string overBudget(const ClearanceMapEstimate& e, double res) {
  return "the clearance map would hold " + std::to_string(std::llround(e.voxels)) +
         " voxels at resolution " + std::to_string(res) + " m (about " + mib(e.bytes) +
         ", distance grid " + std::to_string(std::llround(e.grid_cells)) + " voxels; limits " +
         mib(ClearanceMapEstimate::kMaxBytes) + " and " +
         std::to_string(std::llround(ClearanceMapEstimate::kMaxGridCells)) +
         " grid voxels); use a coarser resolution";
}

}  // namespace

ClearanceMap::ClearanceMap(const Aabb& airspace, const std::vector<Obstacle>& obstacles,
                           double resolution_m, const std::string& octomap_bt_file)
    : airspace_(airspace), resolution_(resolution_m) {
  using Cause = ClearanceMapError::Cause;
  if (!std::isfinite(resolution_m) || resolution_m <= 0.0) {
    throw ClearanceMapError(
        Cause::kResolution, -1,
        "ClearanceMap: resolution must be > 0 m, got " + std::to_string(resolution_m));
  }
  if (!airspace.lo.allFinite() || !airspace.hi.allFinite() ||
      !(airspace.lo.array() < airspace.hi.array()).all()) {
    throw ClearanceMapError(Cause::kAirspace, -1,
                            "ClearanceMap: airspace must have lo < hi on every axis, got lo " +
                                vecText(airspace.lo) + " hi " + vecText(airspace.hi));
  }
  const double key_limit = ClearanceMapEstimate::kKeyRangeVoxels * resolution_m;
  if ((airspace.lo.array().abs() >= key_limit).any() ||
      (airspace.hi.array().abs() >= key_limit).any()) {
    throw ClearanceMapError(Cause::kAirspace, -1,
                            "ClearanceMap: airspace lo " + vecText(airspace.lo) + " hi " +
                                vecText(airspace.hi) + " exceeds the OctoMap key range +-" +
                                std::to_string(key_limit) + " m at resolution " +
                                std::to_string(resolution_m) + " m");
  }
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    const Aabb b = obstacles[k].bounds();
    if (!b.lo.allFinite() || !b.hi.allFinite()) {
      throw ClearanceMapError(Cause::kObstacle, static_cast<int>(k),
                              "ClearanceMap: obstacle '" + obstacles[k].id +
                                  "' has non-finite coordinates: bounds lo " + vecText(b.lo) +
                                  " hi " + vecText(b.hi));
    }
  }
  const ClearanceMapEstimate e = estimate(airspace, obstacles, resolution_m);
  if (e.first_over >= 0) {
    throw ClearanceMapError(
        Cause::kObstacle, e.first_over,
        "ClearanceMap: obstacle '" + obstacles[e.first_over].id + "': " +
            overBudget(estimate(airspace,
                                std::vector<Obstacle>(obstacles.begin(),
                                                      obstacles.begin() + e.first_over + 1),
                                resolution_m),
                       resolution_m));
  }
  tree_ = std::make_unique<octomap::OcTree>(resolution_m);
  for (const Obstacle& ob : obstacles) {
    if (ob.shape == Obstacle::Shape::kBox) {
      insertBox(ob.box);
    } else {
      insertCylinder(ob);
    }
  }
  if (!octomap_bt_file.empty()) mergeBtFile(octomap_bt_file, obstacles);
  if (has_occupied_) {
    tree_->updateInnerOccupancy();
    tree_->prune();
    buildDistanceGrid();
  }
}

void ClearanceMap::buildDistanceGrid() {
  const double res = resolution_;
  // Voxel index box [lo, hi) of each occupied leaf (leaves may be pruned, i.e. larger cubes).
  auto leafRange = [res](const octomap::OcTree::leaf_iterator& it, long lo[3], long hi[3]) {
    const octomap::point3d c = it.getCoordinate();
    const double h = 0.5 * it.getSize();
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::lround((c(i) - h) / res);
      hi[i] = std::lround((c(i) + h) / res);
    }
  };
  long lo[3] = {std::numeric_limits<long>::max(), std::numeric_limits<long>::max(),
                std::numeric_limits<long>::max()};
  long hi[3] = {std::numeric_limits<long>::min(), std::numeric_limits<long>::min(),
                std::numeric_limits<long>::min()};
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it) {
    if (!tree_->isNodeOccupied(*it)) continue;
    long a[3], b[3];
    leafRange(it, a, b);
    for (int i = 0; i < 3; ++i) lo[i] = std::min(lo[i], a[i]), hi[i] = std::max(hi[i], b[i]);
  }
  for (int i = 0; i < 3; ++i) {
    grid_lo_[i] = lo[i];
    grid_n_[i] = hi[i] - lo[i];
    grid_box_.lo[i] = lo[i] * res;
    grid_box_.hi[i] = hi[i] * res;
  }
  const double cells = static_cast<double>(grid_n_[0]) * grid_n_[1] * grid_n_[2];
  // Only a .bt file can get here (estimate() bounds the declared obstacles' grid).
  if (cells > ClearanceMapEstimate::kMaxGridCells) {
    throw ClearanceMapError(
        ClearanceMapError::Cause::kOctomapFile, -1,
        "ClearanceMap: the obstacles' bounding box " + vecText(grid_box_.lo) + " - " +
            vecText(grid_box_.hi) + " needs a distance grid of " + std::to_string(cells) +
            " voxels (limit " + std::to_string(std::llround(ClearanceMapEstimate::kMaxGridCells)) +
            ") at resolution " + std::to_string(res) + " m; use a coarser resolution");
  }
  grid_.assign(static_cast<std::size_t>(cells), 255);
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it) {
    if (!tree_->isNodeOccupied(*it)) continue;
    long a[3], b[3];
    leafRange(it, a, b);
    for (long x = a[0]; x < b[0]; ++x) {
      for (long y = a[1]; y < b[1]; ++y) {
        for (long z = a[2]; z < b[2]; ++z) grid_[cell(x - lo[0], y - lo[1], z - lo[2])] = 0;
      }
    }
  }
  // Chessboard distance transform: two raster passes with the 26-neighbourhood (exact for the
  // L-infinity metric), each taking the 13 neighbours already visited in its scan order.
  const long nx = grid_n_[0], ny = grid_n_[1], nz = grid_n_[2];
  auto pass = [&](int dir) {
    const long x0 = dir > 0 ? 0 : nx - 1, y0 = dir > 0 ? 0 : ny - 1, z0 = dir > 0 ? 0 : nz - 1;
    for (long x = x0; x >= 0 && x < nx; x += dir) {
      for (long y = y0; y >= 0 && y < ny; y += dir) {
        for (long z = z0; z >= 0 && z < nz; z += dir) {
          std::uint8_t& v = grid_[cell(x, y, z)];
          if (v == 0) continue;
          int best = v;
          // Neighbours (dx, dy, dz) lexicographically before (0, 0, 0) in scan direction.
          for (int dx = -1; dx <= 0; ++dx) {
            for (int dy = -1; dy <= 1; ++dy) {
              for (int dz = -1; dz <= 1; ++dz) {
                if (dx == 0 && (dy > 0 || (dy == 0 && dz >= 0))) continue;
                const long xx = x + dir * dx, yy = y + dir * dy, zz = z + dir * dz;
                if (xx < 0 || xx >= nx || yy < 0 || yy >= ny || zz < 0 || zz >= nz) continue;
                best = std::min(best, grid_[cell(xx, yy, zz)] + 1);
              }
            }
          }
          v = static_cast<std::uint8_t>(std::min(best, 255));
        }
      }
    }
  };
  pass(+1);
  pass(-1);
}

void ClearanceMap::insertBox(const Aabb& box) {
  const double res = resolution_;
  // Clipped to the airspace grown by one voxel: rays never leave the airspace.
  long lo[3], hi[3];
  if (!clippedRange(box, airspace_, res, lo, hi)) return;
  const long x0 = lo[0], x1 = hi[0], y0 = lo[1], y1 = hi[1], z0 = lo[2], z1 = hi[2];
  const float occ = tree_->getClampingThresMaxLog();
  for (long ix = x0; ix <= x1; ++ix) {
    for (long iy = y0; iy <= y1; ++iy) {
      for (long iz = z0; iz <= z1; ++iz) {
        const octomap::OcTreeKey key =
            tree_->coordToKey((ix + 0.5) * res, (iy + 0.5) * res, (iz + 0.5) * res);
        tree_->updateNode(key, occ, /*lazy_eval=*/true);
        has_occupied_ = true;
      }
    }
  }
}

void ClearanceMap::insertCylinder(const Obstacle& cyl) {
  const double res = resolution_;
  long lo[3], hi[3];
  if (!clippedRange(cyl.bounds(), airspace_, res, lo, hi)) return;
  const long x0 = lo[0], x1 = hi[0], y0 = lo[1], y1 = hi[1], z0 = lo[2], z1 = hi[2];
  const double r2 = cyl.radius * cyl.radius;
  const float occ = tree_->getClampingThresMaxLog();
  for (long ix = x0; ix <= x1; ++ix) {
    // Nearest point of the voxel's square footprint to the axis; the open square overlaps the
    // open disc iff that distance is < radius.
    const double nx = std::clamp(cyl.base.x(), ix * res, (ix + 1) * res) - cyl.base.x();
    for (long iy = y0; iy <= y1; ++iy) {
      const double ny = std::clamp(cyl.base.y(), iy * res, (iy + 1) * res) - cyl.base.y();
      if (nx * nx + ny * ny >= r2) continue;
      for (long iz = z0; iz <= z1; ++iz) {
        const octomap::OcTreeKey key =
            tree_->coordToKey((ix + 0.5) * res, (iy + 0.5) * res, (iz + 0.5) * res);
        tree_->updateNode(key, occ, /*lazy_eval=*/true);
        has_occupied_ = true;
      }
    }
  }
}

void ClearanceMap::mergeBtFile(const std::string& path, const std::vector<Obstacle>& obstacles) {
  using Cause = ClearanceMapError::Cause;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw ClearanceMapError(Cause::kOctomapFile, -1,
                            "ClearanceMap: OctoMap file '" + path + "' is not a regular file");
  }
  const std::uintmax_t file_bytes = std::filesystem::file_size(path, ec);
  if (ec || file_bytes > kMaxBtFileBytes) {
    throw ClearanceMapError(Cause::kOctomapFile, -1,
                            "ClearanceMap: OctoMap file '" + path + "' is larger than " +
                                std::to_string(kMaxBtFileBytes) + " bytes");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw ClearanceMapError(Cause::kOctomapFile, -1,
                            "ClearanceMap: cannot open OctoMap file '" + path + "'");
  }
  auto bad = [&path](const std::string& why) {
    return ClearanceMapError(
        Cause::kOctomapFile, -1,
        "ClearanceMap: invalid OctoMap binary (.bt) file '" + path + "': " + why);
  };
  // The header is parsed here rather than by OcTree::readBinary, which only prints errors to
  // stderr and does not detect truncated or corrupt data.
  std::string line;
  std::getline(in, line);
  if (line.rfind("# Octomap OcTree binary file", 0) != 0) {
    throw bad("first line is not '# Octomap OcTree binary file'");
  }
  std::string id;
  double res = 0.0;
  long long size = -1;
  bool data = false;
  std::string token;
  while (!data && in >> token) {
    if (token[0] == '#') {
      std::getline(in, line);
    } else if (token == "id") {
      in >> id;
    } else if (token == "size") {
      in >> size;
    } else if (token == "res") {
      in >> res;
    } else if (token == "data") {
      std::getline(in, line);  // rest of the "data" line
      data = true;
    } else {
      throw bad("unexpected header token '" + token + "'");
    }
  }
  if (!data) throw bad("no 'data' line in the header");
  if (id != "OcTree") throw bad("tree type '" + id + "' is not OcTree");
  if (!std::isfinite(res) || res <= 0.0) throw bad("resolution " + std::to_string(res));
  if (size < 0) throw bad("missing or negative node count");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());

  // Validate the node stream (2 bytes per inner node, 2 bits per child: 01 occupied leaf,
  // 10 free leaf, 11 inner node, 00 unknown; depth <= 16) before OctoMap reads it.
  std::size_t pos = 0;
  long long nodes = 0;
  bool ok = true;
  auto walk = [&](auto&& self, int depth) -> void {
    if (!ok) return;
    if (pos + 2 > bytes.size()) {
      ok = false;
      return;
    }
    ++nodes;
    const unsigned bits = static_cast<unsigned char>(bytes[pos]) |
                          (static_cast<unsigned>(static_cast<unsigned char>(bytes[pos + 1])) << 8);
    pos += 2;
    for (int c = 0; c < 8 && ok; ++c) {
      const unsigned code = (bits >> (2 * c)) & 3u;
      if (code != 0) ++nodes;
      if (code == 3) {
        if (depth + 1 >= 16) {
          ok = false;
          return;
        }
        --nodes;  // counted by the child's own call
        self(self, depth + 1);
      }
    }
  };
  if (size > 0) walk(walk, 0);
  if (!ok) throw bad("node data truncated or corrupt");
  if (pos != bytes.size()) throw bad("unexpected bytes after the node data");
  if (nodes != size) {
    throw bad("header says " + std::to_string(size) + " nodes, data has " + std::to_string(nodes));
  }
  if (size == 0) return;
  if (static_cast<double>(size) * ClearanceMapEstimate::kBytesPerVoxel >
      ClearanceMapEstimate::kMaxBytes) {
    throw bad(std::to_string(size) + " nodes would take more than " +
              mib(ClearanceMapEstimate::kMaxBytes) + " to read");
  }
  octomap::OcTree src(res);
  std::istringstream data_stream(bytes);
  src.readBinaryData(data_stream);
  // Every occupied leaf becomes a box; all of them are charged to the estimate, together with
  // the declared obstacles, before any is inserted.
  std::vector<Obstacle> all = obstacles;
  for (auto it = src.begin_leafs(), end = src.end_leafs(); it != end; ++it) {
    if (!src.isNodeOccupied(*it)) continue;
    const octomap::point3d c = it.getCoordinate();
    const double h = 0.5 * it.getSize();
    const Vec3 centre(c.x(), c.y(), c.z());
    Obstacle leaf;
    leaf.shape = Obstacle::Shape::kBox;
    leaf.box = Aabb{centre - Vec3::Constant(h), centre + Vec3::Constant(h)};
    all.push_back(leaf);
  }
  const ClearanceMapEstimate e = estimate(airspace_, all, resolution_);
  if (e.first_over >= 0) throw bad(overBudget(e, resolution_));
  for (std::size_t k = obstacles.size(); k < all.size(); ++k) insertBox(all[k].box);
}

double ClearanceMap::obstacleDistance(const Vec3& p, const Vec3& d, double range) const noexcept {
  const double res = resolution_;
  // Clip the ray [0, range] to the grid box: outside it there is nothing to hit.
  double t_in = 0.0, t_out = range;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) {
      if (p[i] < grid_box_.lo[i] || p[i] > grid_box_.hi[i]) return range;
      continue;
    }
    double ta = (grid_box_.lo[i] - p[i]) / d[i], tb = (grid_box_.hi[i] - p[i]) / d[i];
    if (ta > tb) std::swap(ta, tb);
    t_in = std::max(t_in, ta);
    t_out = std::min(t_out, tb);
  }
  if (t_in >= t_out) return range;

  int step[3];
  double t_delta[3];
  for (int i = 0; i < 3; ++i) {
    step[i] = d[i] > 0.0 ? 1 : (d[i] < 0.0 ? -1 : 0);
    t_delta[i] = step[i] != 0 ? res / std::abs(d[i]) : std::numeric_limits<double>::infinity();
  }
  double t = t_in;
  while (t < t_out) {
    // (Re)start the voxel walk at p + t d: voxel index and the ray parameter of its next faces.
    long v[3];
    double t_max[3];
    for (int i = 0; i < 3; ++i) {
      const double q = p[i] + t * d[i];
      v[i] = std::clamp(static_cast<long>(std::floor(q / res)) - grid_lo_[i], 0L, grid_n_[i] - 1);
      if (step[i] != 0) {
        const double face = (v[i] + grid_lo_[i] + (step[i] > 0 ? 1 : 0)) * res;
        t_max[i] = std::max(t, (face - p[i]) / d[i]);
      } else {
        t_max[i] = std::numeric_limits<double>::infinity();
      }
    }
    while (true) {
      const std::uint8_t dist = grid_[cell(v[0], v[1], v[2])];
      if (dist == 0) return std::min(range, t);  // t: where the ray entered this voxel
      if (dist >= 2) {
        // No occupied voxel within (dist - 1) voxel lengths of any point of this voxel.
        t += (dist - 1) * res;
        break;
      }
      const int k =
          t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
      t = t_max[k];
      if (t >= t_out) return range;
      v[k] += step[k];
      if (v[k] < 0 || v[k] >= grid_n_[k]) return range;
      t_max[k] += t_delta[k];
    }
  }
  return range;
}

double ClearanceMap::clearance(const Vec3& p, const Vec3& unit_dir,
                               double max_range_m) const noexcept {
  if (!(max_range_m > 0.0) || !p.allFinite() || !unit_dir.allFinite()) return 0.0;
  const double n = unit_dir.norm();
  if (!(n > 0.0)) return 0.0;
  const Vec3 d = unit_dir / n;
  if (!airspace_.contains(p)) return 0.0;
  const double cap = std::min(max_range_m, airspace_.exitDistance(p, d));
  if (!has_occupied_) return cap;
  return obstacleDistance(p, d, cap);
}

namespace {

// Sector directions of ClearanceMap::sectors() in their documented order.
std::array<Vec3, 6> sectorDirections(const Vec3& heading_unit_horizontal) {
  Vec3 fwd(heading_unit_horizontal.x(), heading_unit_horizontal.y(), 0.0);
  const double n = fwd.norm();
  if (n > 0.0 && std::isfinite(n)) {
    fwd /= n;
  } else {
    fwd = Vec3::UnitX();
  }
  const Vec3 left(-fwd.y(), fwd.x(), 0.0);  // z x forward
  return {fwd, -fwd, left, -left, Vec3::UnitZ(), -Vec3::UnitZ()};
}

}  // namespace

std::array<double, 6> ClearanceMap::sectors(const Vec3& p, const Vec3& heading_unit_horizontal,
                                            double max_range_m) const noexcept {
  const std::array<Vec3, 6> dirs = sectorDirections(heading_unit_horizontal);
  std::array<double, 6> out{};
  for (std::size_t k = 0; k < dirs.size(); ++k) out[k] = clearance(p, dirs[k], max_range_m);
  return out;
}

std::array<double, 6> ClearanceMap::sectors(const Vec3& p, const Vec3& heading_unit_horizontal,
                                            double max_range_m, const Aabb& walls) const noexcept {
  std::array<double, 6> out{};
  if (!walls.contains(p)) return out;
  const std::array<Vec3, 6> dirs = sectorDirections(heading_unit_horizontal);
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    out[k] = clearance(p, dirs[k], std::min(max_range_m, walls.exitDistance(p, dirs[k])));
  }
  return out;
}

bool ClearanceMap::occupied(const Vec3& p) const noexcept {
  if (!has_occupied_ || !p.allFinite()) return false;
  octomap::OcTreeKey key;
  if (!tree_->coordToKeyChecked(toPoint(p), key)) return false;
  const octomap::OcTreeNode* node = tree_->search(key);
  return node != nullptr && tree_->isNodeOccupied(node);
}

}  // namespace utm
