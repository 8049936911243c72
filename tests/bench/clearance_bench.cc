// Benchmarks of the six-sector clearance query and of nominal route planning.
//
// Candidates for the clearance query (same definition, same scene, same voxels):
//   DistanceGrid  the shipped utm::ClearanceMap: precomputed chessboard-distance byte grid,
//                 voxel walk with distance skipping (see utm/clearance_map.h)
//   CastRay       OctoMap OcTree::castRay per ray on the same map's tree + entry distance of
//                 the hit voxel + exact boundary (the per-query alternative; local code)
//   DenseGridDDA  a precomputed dense occupancy grid walked voxel by voxel, no skipping (local)
//   Analytic      exact ray/box and ray/cylinder intersection with the declared obstacles
//                 (local; cannot represent .bt maps; the accuracy reference)
// The figures and the choice are in docs/clearance-and-routes.md.
//
// Run: build-X/tests/clearance_bench --benchmark_min_time=0.5
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "utm/clearance_map.h"
#include "utm/geometry.h"
#include "utm/route_planner.h"

namespace {

using utm::Aabb;
using utm::ClearanceMap;
using utm::Obstacle;
using utm::Vec3;

constexpr double kRange = 100.0;  // LiDAR cap of the paper's setup [m]

Aabb templateAirspace() { return Aabb{Vec3(-10, -10, 0), Vec3(30, 30, 20)}; }

Obstacle box(const Vec3& lo, const Vec3& hi) {
  Obstacle o;
  o.id = "box";
  o.shape = Obstacle::Shape::kBox;
  o.box = Aabb{lo, hi};
  return o;
}

Obstacle cylinder(const Vec3& base, double radius, double height) {
  Obstacle o;
  o.id = "cylinder";
  o.shape = Obstacle::Shape::kCylinder;
  o.base = base;
  o.radius = radius;
  o.height = height;
  return o;
}

// A few buildings in the template airspace (one on the Hero's diagonal).
const std::vector<Obstacle>& buildings() {
  static const std::vector<Obstacle> b = {
      box(Vec3(7, 7, 0), Vec3(13, 13, 18)), box(Vec3(15.3, -5.2, 0), Vec3(20.1, 2.4, 12)),
      cylinder(Vec3(0, 15, 0), 2.0, 16.0),  box(Vec3(22, 18, 0), Vec3(28, 24, 9)),
      cylinder(Vec3(-4, -4, 0), 1.5, 19.0),
  };
  return b;
}

struct Query {
  Vec3 p;
  Vec3 heading;
};

// 4096 seeded query points in free space with random horizontal headings.
const std::vector<Query>& queries() {
  static const std::vector<Query> q = [] {
    std::mt19937_64 rng(2024);
    std::uniform_real_distribution<double> ux(-10, 30), uz(0, 20), ua(-M_PI, M_PI);
    std::vector<Query> out;
    while (out.size() < 4096) {
      const Vec3 p(ux(rng), ux(rng), uz(rng));
      bool inside = false;
      for (const Obstacle& o : buildings()) inside = inside || o.contains(p, 0.5);
      if (inside) continue;
      const double a = ua(rng);
      out.push_back({p, Vec3(std::cos(a), std::sin(a), 0)});
    }
    return out;
  }();
  return q;
}

std::array<Vec3, 6> sectorDirs(const Vec3& heading) {
  const Vec3 f = Vec3(heading.x(), heading.y(), 0).normalized();
  const Vec3 l(-f.y(), f.x(), 0);
  return {f, -f, l, -l, Vec3::UnitZ(), -Vec3::UnitZ()};
}

double boundaryDistance(const Aabb& a, const Vec3& p, const Vec3& d) {
  double t = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (d[i] > 0) t = std::min(t, (a.hi[i] - p[i]) / d[i]);
    if (d[i] < 0) t = std::min(t, (a.lo[i] - p[i]) / d[i]);
  }
  return std::max(0.0, t);
}

// ---- Candidate: castRay per ray on the OcTree -----------------------------------------------
double castRayClearance(const ClearanceMap& map, const Vec3& p, const Vec3& d, double range) {
  if (!map.airspace().contains(p)) return 0.0;
  const double cap = std::min(range, boundaryDistance(map.airspace(), p, d));
  if (!map.hasObstacles()) return cap;
  const double res = map.resolution();
  octomap::point3d end;
  const octomap::point3d o(p.x(), p.y(), p.z()), dir(d.x(), d.y(), d.z());
  // castRay's range test uses voxel centres: extend it by a voxel diagonal.
  if (!map.tree().castRay(o, dir, end, true, cap + std::sqrt(3.0) * res)) return cap;
  double t = 0.0;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0) continue;
    const double ta = (end(i) - 0.5 * res - p[i]) / d[i], tb = (end(i) + 0.5 * res - p[i]) / d[i];
    t = std::max(t, std::min(ta, tb));
  }
  return std::min(cap, t);
}

// ---- Candidate: dense occupancy grid + DDA (precomputed from the OcTree) -----------------
class DenseGrid {
 public:
  DenseGrid(const ClearanceMap& map) : air_(map.airspace()), res_(map.resolution()) {
    for (int i = 0; i < 3; ++i) {
      lo_[i] = static_cast<long>(std::floor(air_.lo[i] / res_)) - 1;
      n_[i] = static_cast<long>(std::ceil(air_.hi[i] / res_)) + 1 - lo_[i];
    }
    occ_.assign(static_cast<std::size_t>(n_[0] * n_[1] * n_[2]), 0);
    const octomap::OcTree& t = map.tree();
    for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it) {
      if (!t.isNodeOccupied(*it)) continue;
      const double h = 0.5 * it.getSize();
      const octomap::point3d c = it.getCoordinate();
      long a[3], b[3];
      for (int i = 0; i < 3; ++i) {
        a[i] = std::max(0L, static_cast<long>(std::floor((c(i) - h) / res_ + 0.5)) - lo_[i]);
        b[i] = std::min(n_[i], static_cast<long>(std::floor((c(i) + h) / res_ + 0.5)) - lo_[i]);
      }
      for (long x = a[0]; x < b[0]; ++x)
        for (long y = a[1]; y < b[1]; ++y)
          for (long z = a[2]; z < b[2]; ++z) occ_[index(x, y, z)] = 1;
    }
  }

  double clearance(const Vec3& p, const Vec3& d, double range) const {
    if (!air_.contains(p)) return 0.0;
    const double cap = std::min(range, boundaryDistance(air_, p, d));
    long v[3];
    int step[3];
    double t_max[3], t_delta[3];
    for (int i = 0; i < 3; ++i) {
      v[i] = static_cast<long>(std::floor(p[i] / res_)) - lo_[i];
      step[i] = d[i] > 0 ? 1 : (d[i] < 0 ? -1 : 0);
      if (step[i] != 0) {
        const double border = (v[i] + lo_[i] + (step[i] > 0 ? 1 : 0)) * res_;
        t_max[i] = (border - p[i]) / d[i];
        t_delta[i] = res_ / std::abs(d[i]);
      } else {
        t_max[i] = t_delta[i] = std::numeric_limits<double>::infinity();
      }
    }
    if (occ_[index(v[0], v[1], v[2])]) return 0.0;
    while (true) {
      const int k =
          t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
      const double t = t_max[k];
      if (t >= cap) return cap;
      v[k] += step[k];
      if (v[k] < 0 || v[k] >= n_[k]) return cap;
      if (occ_[index(v[0], v[1], v[2])]) return t;
      t_max[k] += t_delta[k];
    }
  }

  std::size_t bytes() const { return occ_.size(); }

 private:
  std::size_t index(long x, long y, long z) const {
    return static_cast<std::size_t>((x * n_[1] + y) * n_[2] + z);
  }
  Aabb air_;
  double res_;
  long lo_[3], n_[3];
  std::vector<std::uint8_t> occ_;
};

// ---- Candidate: exact analytic ray / primitive intersection -------------------------------
double rayBox(const Aabb& b, const Vec3& p, const Vec3& d) {
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) {
      if (p[i] < b.lo[i] || p[i] > b.hi[i]) return std::numeric_limits<double>::infinity();
      continue;
    }
    double a = (b.lo[i] - p[i]) / d[i], c = (b.hi[i] - p[i]) / d[i];
    if (a > c) std::swap(a, c);
    t0 = std::max(t0, a);
    t1 = std::min(t1, c);
    if (t0 > t1) return std::numeric_limits<double>::infinity();
  }
  return t0;
}

double rayCylinder(const Obstacle& c, const Vec3& p, const Vec3& d) {
  const double inf = std::numeric_limits<double>::infinity();
  if (c.contains(p)) return 0.0;
  const double z0 = c.base.z(), z1 = c.base.z() + c.height, r2 = c.radius * c.radius;
  const double ox = p.x() - c.base.x(), oy = p.y() - c.base.y();
  double best = inf;
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 0) {
    const double b = 2 * (ox * d.x() + oy * d.y()), cc = ox * ox + oy * oy - r2;
    const double disc = b * b - 4 * a * cc;
    if (disc >= 0) {
      const double t = (-b - std::sqrt(disc)) / (2 * a);
      const double z = p.z() + t * d.z();
      if (t >= 0 && z >= z0 && z <= z1) best = t;
    }
  }
  if (d.z() != 0) {
    for (double zc : {z0, z1}) {
      const double t = (zc - p.z()) / d.z();
      const double x = ox + t * d.x(), y = oy + t * d.y();
      if (t >= 0 && x * x + y * y <= r2) best = std::min(best, t);
    }
  }
  return best;
}

double analyticClearance(const Aabb& air, const std::vector<Obstacle>& obs, const Vec3& p,
                         const Vec3& d, double range) {
  if (!air.contains(p)) return 0.0;
  double t = std::min(range, boundaryDistance(air, p, d));
  for (const Obstacle& o : obs) {
    t = std::min(t, o.shape == Obstacle::Shape::kBox ? rayBox(o.box, p, d) : rayCylinder(o, p, d));
  }
  return t;
}

// ---- Benchmarks -----------------------------------------------------------------------------
// Arg: resolution in cm.
void BM_Sectors_DistanceGrid(benchmark::State& state) {
  const ClearanceMap map(templateAirspace(), buildings(), state.range(0) / 100.0);
  const auto& q = queries();
  std::size_t i = 0;
  for (auto _ : state) {
    const Query& x = q[i++ & 4095];
    benchmark::DoNotOptimize(map.sectors(x.p, x.heading, kRange));
  }
  // Accuracy vs the exact analytic clearance over all queries: mean along-ray error, the
  // largest optimism (reported > exact; should be ~0), the largest distance from a reported
  // hit point to the nearest obstacle (bound: sqrt(3) * resolution) and the share of rays off
  // by more than one voxel (grazing rays).
  double mean_err = 0, max_optimism = 0, max_gap = 0, off = 0;
  for (const Query& x : q) {
    const auto s = map.sectors(x.p, x.heading, kRange);
    const auto dirs = sectorDirs(x.heading);
    for (int k = 0; k < 6; ++k) {
      const double e = analyticClearance(templateAirspace(), buildings(), x.p, dirs[k], kRange);
      max_optimism = std::max(max_optimism, s[k] - e);
      mean_err += (e - s[k]) / (6.0 * q.size());
      if (e - s[k] > map.resolution()) off += 1.0 / (6.0 * q.size());
      if (s[k] < e - 1e-6) {
        double gap = std::numeric_limits<double>::infinity();
        for (const Obstacle& o : buildings()) gap = std::min(gap, o.distance(x.p + s[k] * dirs[k]));
        max_gap = std::max(max_gap, gap);
      }
    }
  }
  state.counters["mean_err_m"] = mean_err;
  state.counters["optimism_m"] = max_optimism;
  state.counters["hit_gap_m"] = max_gap;
  state.counters["off_gt_res"] = off;
}
BENCHMARK(BM_Sectors_DistanceGrid)->Arg(10)->Arg(25)->Arg(50);

void BM_Sectors_CastRay(benchmark::State& state) {
  const ClearanceMap map(templateAirspace(), buildings(), state.range(0) / 100.0);
  const auto& q = queries();
  std::size_t i = 0;
  for (auto _ : state) {
    const Query& x = q[i++ & 4095];
    const auto dirs = sectorDirs(x.heading);
    std::array<double, 6> s;
    for (int k = 0; k < 6; ++k) s[k] = castRayClearance(map, x.p, dirs[k], kRange);
    benchmark::DoNotOptimize(s);
  }
  // Agreement with the shipped map (same voxels: float rounding only).
  double max_diff = 0;
  for (const Query& x : q) {
    const auto s = map.sectors(x.p, x.heading, kRange);
    const auto dirs = sectorDirs(x.heading);
    for (int k = 0; k < 6; ++k) {
      max_diff = std::max(max_diff, std::abs(castRayClearance(map, x.p, dirs[k], kRange) - s[k]));
    }
  }
  state.counters["vs_shipped_m"] = max_diff;
}
BENCHMARK(BM_Sectors_CastRay)->Arg(10)->Arg(25)->Arg(50);

void BM_Sectors_DenseGridDDA(benchmark::State& state) {
  const ClearanceMap map(templateAirspace(), buildings(), state.range(0) / 100.0);
  const DenseGrid grid(map);
  const auto& q = queries();
  std::size_t i = 0;
  for (auto _ : state) {
    const Query& x = q[i++ & 4095];
    const auto dirs = sectorDirs(x.heading);
    std::array<double, 6> s;
    for (int k = 0; k < 6; ++k) s[k] = grid.clearance(x.p, dirs[k], kRange);
    benchmark::DoNotOptimize(s);
  }
  // Agreement with the shipped map (same voxels: float rounding only).
  double max_diff = 0;
  for (const Query& x : q) {
    const auto s = map.sectors(x.p, x.heading, kRange);
    const auto dirs = sectorDirs(x.heading);
    for (int k = 0; k < 6; ++k) {
      max_diff = std::max(max_diff, std::abs(grid.clearance(x.p, dirs[k], kRange) - s[k]));
    }
  }
  state.counters["vs_shipped_m"] = max_diff;
  state.counters["grid_MB"] = grid.bytes() / 1e6;
}
BENCHMARK(BM_Sectors_DenseGridDDA)->Arg(10)->Arg(25)->Arg(50);

void BM_Sectors_Analytic(benchmark::State& state) {
  const auto& q = queries();
  const Aabb air = templateAirspace();
  std::size_t i = 0;
  for (auto _ : state) {
    const Query& x = q[i++ & 4095];
    const auto dirs = sectorDirs(x.heading);
    std::array<double, 6> s;
    for (int k = 0; k < 6; ++k) s[k] = analyticClearance(air, buildings(), x.p, dirs[k], kRange);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_Sectors_Analytic);

void BM_Sectors_NoObstacles(benchmark::State& state) {
  const ClearanceMap map(templateAirspace(), {}, 0.25);
  const auto& q = queries();
  std::size_t i = 0;
  for (auto _ : state) {
    const Query& x = q[i++ & 4095];
    benchmark::DoNotOptimize(map.sectors(x.p, x.heading, kRange));
  }
}
BENCHMARK(BM_Sectors_NoObstacles);

// A larger corridor (400 x 100 x 60 m, 40 buildings, 0.5 m voxels, 100 m LiDAR): long rays.
struct Corridor {
  Aabb air{Vec3(0, 0, 0), Vec3(400, 100, 60)};
  std::vector<Obstacle> obs;
  std::vector<Query> q;
  Corridor() {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0, 1);
    for (int i = 0; i < 40; ++i) {
      const Vec3 lo(10 + 380 * u(rng), 5 + 80 * u(rng), 0);
      obs.push_back(box(lo, lo + Vec3(5 + 10 * u(rng), 5 + 10 * u(rng), 10 + 45 * u(rng))));
    }
    while (q.size() < 4096) {
      const Vec3 p(400 * u(rng), 100 * u(rng), 60 * u(rng));
      bool inside = false;
      for (const Obstacle& o : obs) inside = inside || o.contains(p, 0.5);
      if (inside) continue;
      const double a = 2 * M_PI * u(rng);
      q.push_back({p, Vec3(std::cos(a), std::sin(a), 0)});
    }
  }
};

void BM_Corridor_DistanceGrid(benchmark::State& state) {
  static const Corridor c;
  const ClearanceMap map(c.air, c.obs, 0.5);
  std::size_t i = 0;
  for (auto _ : state) {
    const Query& x = c.q[i++ & 4095];
    benchmark::DoNotOptimize(map.sectors(x.p, x.heading, kRange));
  }
}
BENCHMARK(BM_Corridor_DistanceGrid);

void BM_Corridor_CastRay(benchmark::State& state) {
  static const Corridor c;
  const ClearanceMap map(c.air, c.obs, 0.5);
  std::size_t i = 0;
  for (auto _ : state) {
    const Query& x = c.q[i++ & 4095];
    const auto dirs = sectorDirs(x.heading);
    std::array<double, 6> s;
    for (int k = 0; k < 6; ++k) s[k] = castRayClearance(map, x.p, dirs[k], kRange);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_Corridor_CastRay);

// Building cost of the structures (once per World).
void BM_Build_ClearanceMap(benchmark::State& state) {
  for (auto _ : state) {
    ClearanceMap map(templateAirspace(), buildings(), state.range(0) / 100.0);
    benchmark::DoNotOptimize(map.hasObstacles());
  }
  state.SetLabel("OcTree incl. voxelisation");
}
BENCHMARK(BM_Build_ClearanceMap)->Arg(10)->Arg(25)->Arg(50)->Unit(benchmark::kMillisecond);

void BM_Build_DenseGrid(benchmark::State& state) {
  const ClearanceMap map(templateAirspace(), buildings(), state.range(0) / 100.0);
  for (auto _ : state) {
    DenseGrid grid(map);
    benchmark::DoNotOptimize(grid.bytes());
  }
  state.SetLabel("from the OcTree");
}
BENCHMARK(BM_Build_DenseGrid)->Arg(10)->Arg(25)->Arg(50)->Unit(benchmark::kMillisecond);

utm::RouteRequest routeRequest(const std::vector<Obstacle>* obstacles, std::uint64_t seed) {
  utm::RouteRequest r;
  r.start = Vec3(0, 0, 0);
  r.goal = Vec3(20.3, 20.3, 0);
  r.cruise_altitude_m = 10.5;
  r.airspace = templateAirspace();
  r.obstacles = obstacles;
  r.clearance_margin_m = 1.5;
  r.seed = seed;
  return r;
}

void BM_Route_Straight(benchmark::State& state) {
  const std::vector<Obstacle> none;
  for (auto _ : state) benchmark::DoNotOptimize(utm::planNominalRoute(routeRequest(&none, 1)));
}
BENCHMARK(BM_Route_Straight);

// Around the tower on the diagonal (cruise layer open): RRTConnect + shortcutting + check.
void BM_Route_AroundOneBuilding(benchmark::State& state) {
  const std::vector<Obstacle> tower = {box(Vec3(7, 7, 0), Vec3(13, 13, 18))};
  std::uint64_t seed = 1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(utm::planNominalRoute(routeRequest(&tower, seed++)));
  }
}
BENCHMARK(BM_Route_AroundOneBuilding)->Unit(benchmark::kMicrosecond);

// A wall closing the cruise layer: 2D budget exhausted, then 3D over the wall.
void BM_Route_OverWall(benchmark::State& state) {
  const std::vector<Obstacle> wall = {box(Vec3(-10, 9, 0), Vec3(30, 11, 15))};
  std::uint64_t seed = 1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(utm::planNominalRoute(routeRequest(&wall, seed++)));
  }
}
BENCHMARK(BM_Route_OverWall)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
