#include "utm/spatial_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace utm {
namespace {

// Reference: all pairs (i < j) of active finite drones with squared distance <= r^2, computed
// the same way as the grid does.
std::vector<IndexPair> BrutePairs(const std::vector<Vec3>& p, const std::vector<std::uint8_t>& act,
                                  double r) {
  std::vector<IndexPair> out;
  const auto ok = [&](std::size_t i) {
    return (act.empty() || act[i] != 0) && std::isfinite(p[i].x()) && std::isfinite(p[i].y()) &&
           std::isfinite(p[i].z());
  };
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!ok(i)) continue;
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      if (!ok(j)) continue;
      const double dx = p[j].x() - p[i].x(), dy = p[j].y() - p[i].y(), dz = p[j].z() - p[i].z();
      if (dx * dx + dy * dy + dz * dz <= r * r) {
        out.push_back({static_cast<std::int32_t>(i), static_cast<std::int32_t>(j)});
      }
    }
  }
  return out;
}

std::vector<Vec3> Uniform(std::size_t n, double side, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-side / 2, side / 2);
  std::vector<Vec3> p(n);
  for (Vec3& v : p) v = Vec3(u(rng), u(rng), u(rng) * 0.2);
  return p;
}

// A few tight clusters (many drones per cell) plus background traffic.
std::vector<Vec3> Clustered(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-500, 500);
  std::normal_distribution<double> g(0.0, 3.0);
  std::vector<Vec3> centres(5);
  for (Vec3& c : centres) c = Vec3(u(rng), u(rng), 50 + g(rng));
  std::vector<Vec3> p(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (i % 4 == 3) {
      p[i] = Vec3(u(rng), u(rng), 50 + g(rng));
    } else {
      p[i] = centres[i % centres.size()] + Vec3(g(rng), g(rng), g(rng));
    }
  }
  return p;
}

// Drones exactly on cell corners / faces: lattice of spacing `cell` (and half-cell) offsets.
std::vector<Vec3> Lattice(std::size_t n, double cell, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> k(-6, 6);
  std::vector<Vec3> p(n);
  for (Vec3& v : p) v = Vec3(k(rng) * cell, k(rng) * cell * 0.5, k(rng) * cell);
  return p;
}

void ExpectSameAsBrute(const std::vector<Vec3>& p, const std::vector<std::uint8_t>& act,
                       double cell, double radius) {
  SpatialGrid grid;
  grid.Build(p, act, cell);
  std::vector<IndexPair> got;
  grid.FindPairs(radius, &got);
  const std::vector<IndexPair> want = BrutePairs(p, act, radius);
  ASSERT_EQ(got.size(), want.size()) << "n=" << p.size() << " cell=" << cell << " r=" << radius;
  EXPECT_EQ(got, want);
}

TEST(SpatialGridTest, PairsEqualBruteForceOnUniformConfigurations) {
  for (const std::size_t n : {10u, 100u, 500u, 2000u}) {
    for (const std::uint64_t seed : {1u, 2u, 3u}) {
      const std::vector<Vec3> p = Uniform(n, 400.0, seed);
      ExpectSameAsBrute(p, {}, 20.0, 20.0 * (1 - 1e-9));
      ExpectSameAsBrute(p, {}, 20.0, 20.0);  // radius == cell uses the wider stencil
      ExpectSameAsBrute(p, {}, 10.0, 25.0);  // radius spanning several cells
    }
  }
}

TEST(SpatialGridTest, PairsEqualBruteForceOnClusters) {
  for (const std::uint64_t seed : {7u, 8u, 9u}) {
    for (const std::size_t n : {50u, 1000u}) {
      const std::vector<Vec3> p = Clustered(n, seed);
      ExpectSameAsBrute(p, {}, 5.0, 5.0 * (1 - 1e-9));
      ExpectSameAsBrute(p, {}, 40.0, 12.0);
    }
  }
}

TEST(SpatialGridTest, PairsEqualBruteForceOnCellBoundaries) {
  // Distances are exact multiples of the cell edge, so many pairs lie exactly at the radius.
  for (const double cell : {1.0, 2.5, 11.180339887498949}) {
    const std::vector<Vec3> p = Lattice(600, cell, 11);
    ExpectSameAsBrute(p, {}, cell, cell);
    ExpectSameAsBrute(p, {}, cell * (1 + 2e-9), cell);
    ExpectSameAsBrute(p, {}, cell, cell * (1 - 1e-9));
    ExpectSameAsBrute(p, {}, cell, 2 * cell);
  }
}

TEST(SpatialGridTest, InactiveAndNonFiniteDronesAreIgnored) {
  std::vector<Vec3> p = Uniform(300, 100.0, 5);
  std::vector<std::uint8_t> act(p.size(), 1);
  for (std::size_t i = 0; i < p.size(); i += 3) act[i] = 0;
  p[1] = Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0);
  p[2] = Vec3(0, std::numeric_limits<double>::infinity(), 0);
  ExpectSameAsBrute(p, act, 15.0, 15.0 * (1 - 1e-9));
  SpatialGrid grid;
  grid.Build(p, act, 15.0);
  std::size_t expected = 0;
  for (std::size_t i = 0; i < p.size(); ++i) expected += (act[i] != 0 && i != 1 && i != 2);
  EXPECT_EQ(grid.size(), expected);
}

TEST(SpatialGridTest, FarPositionsBeyondTheCellClampStayCorrect) {
  std::vector<Vec3> p = {Vec3(1e7, 0, 0),      Vec3(1e7 + 0.5, 0, 0), Vec3(-1e7, 3, 0),
                         Vec3(-1e7, 3.9, 0.1), Vec3(0, 0, 0),         Vec3(0.99, 0, 0)};
  ExpectSameAsBrute(p, {}, 1.0, 1.0 * (1 - 1e-9));
  SpatialGrid grid;
  grid.Build(p, {}, 1.0);
  std::vector<IndexPair> pairs;
  grid.FindPairs(0.999, &pairs);
  EXPECT_EQ(pairs, (std::vector<IndexPair>{{0, 1}, {2, 3}, {4, 5}}));
}

TEST(SpatialGridTest, NeighboursOfAPointAreSortedAndComplete) {
  const std::vector<Vec3> p = Clustered(800, 21);
  SpatialGrid grid;
  grid.Build(p, {}, 8.0);
  std::vector<std::int32_t> got;
  for (std::size_t q = 0; q < p.size(); q += 37) {
    grid.FindNeighbours(p[q], 7.9, &got);
    std::vector<std::int32_t> want;
    for (std::size_t j = 0; j < p.size(); ++j) {
      const double dx = p[j].x() - p[q].x(), dy = p[j].y() - p[q].y(), dz = p[j].z() - p[q].z();
      if (dx * dx + dy * dy + dz * dz <= 7.9 * 7.9) want.push_back(static_cast<std::int32_t>(j));
    }
    EXPECT_EQ(got, want) << "query " << q;
  }
}

TEST(SpatialGridTest, NeighboursOfPointsOutsideTheOccupiedCells) {
  // A thin layer of drones (one cell layer in z); queries above, below and beside it.
  std::vector<Vec3> p = Uniform(400, 200.0, 41);
  for (Vec3& v : p) v.z() = 0.5 * v.z() / 20.0;  // z in [-0.25, 0.25]
  SpatialGrid grid;
  grid.Build(p, {}, 10.0);
  std::vector<std::int32_t> got;
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-130, 130), h(-25, 25);
  for (int q = 0; q < 200; ++q) {
    const Vec3 c(u(rng), u(rng), h(rng));
    grid.FindNeighbours(c, 9.99, &got);
    std::vector<std::int32_t> want;
    for (std::size_t j = 0; j < p.size(); ++j) {
      const double dx = p[j].x() - c.x(), dy = p[j].y() - c.y(), dz = p[j].z() - c.z();
      if (dx * dx + dy * dy + dz * dz <= 9.99 * 9.99) want.push_back(static_cast<std::int32_t>(j));
    }
    EXPECT_EQ(got, want) << "query " << c.transpose();
  }
}

TEST(SpatialGridTest, SlotPairsAreThePairsInCellOrder) {
  const std::vector<Vec3> p = Clustered(700, 51);
  SpatialGrid grid;
  grid.Build(p, {}, 9.0);
  std::vector<IndexPair> slots, pairs;
  grid.FindSlotPairs(8.9, &slots);
  std::vector<IndexPair> mapped;
  for (const IndexPair& s : slots) {
    const std::int32_t i = grid.slot_index(static_cast<std::size_t>(s.i));
    const std::int32_t j = grid.slot_index(static_cast<std::size_t>(s.j));
    ASSERT_LT(i, j);
    EXPECT_EQ(grid.slot_position(static_cast<std::size_t>(s.i)), p[static_cast<std::size_t>(i)]);
    mapped.push_back({i, j});
  }
  std::sort(mapped.begin(), mapped.end(), [](const IndexPair& a, const IndexPair& b) {
    return a.i != b.i ? a.i < b.i : a.j < b.j;
  });
  grid.FindPairs(8.9, &pairs);
  EXPECT_EQ(mapped, pairs);
  EXPECT_EQ(pairs, BrutePairs(p, {}, 8.9));
}

TEST(SpatialGridTest, SlotPairsOfBucketRangesConcatenateToAllSlotPairs) {
  const std::vector<Vec3> p = Clustered(900, 52);
  SpatialGrid grid;
  grid.Build(p, {}, 9.0);
  std::vector<IndexPair> all;
  grid.FindSlotPairs(8.9, &all);
  ASSERT_FALSE(all.empty());
  const std::size_t buckets = grid.num_buckets();
  ASSERT_GT(buckets, 3u);
  for (const std::size_t step : {std::size_t{1}, std::size_t{7}, buckets / 3, buckets}) {
    std::vector<IndexPair> parts;
    std::vector<std::uint32_t> members;
    for (std::size_t b = 0; b < buckets; b += step) {
      grid.FindSlotPairsIn(8.9, b, b + step, members, &parts);  // appends
    }
    EXPECT_EQ(parts, all) << "ranges of " << step << " buckets";
  }
  std::vector<IndexPair> none;
  std::vector<std::uint32_t> members;
  grid.FindSlotPairsIn(8.9, buckets, buckets + 4, members, &none);
  EXPECT_TRUE(none.empty());
}

TEST(SpatialGridTest, EmptyAndSingleDrone) {
  SpatialGrid grid;
  std::vector<IndexPair> pairs{{0, 1}};
  grid.Build({}, {}, 5.0);
  grid.FindPairs(5.0, &pairs);
  EXPECT_TRUE(pairs.empty());
  const std::vector<Vec3> one = {Vec3(1, 2, 3)};
  grid.Build(one, {}, 0.0);  // invalid cell edge replaced by 1 m
  EXPECT_EQ(grid.cell_size(), 1.0);
  grid.FindPairs(5.0, &pairs);
  EXPECT_TRUE(pairs.empty());
}

TEST(SpatialGridTest, RebuildingReusesTheIndexDeterministically) {
  SpatialGrid grid;
  std::vector<IndexPair> first, again;
  const std::vector<Vec3> a = Uniform(1000, 300.0, 31);
  const std::vector<Vec3> b = Clustered(1000, 32);
  grid.Build(a, {}, 12.0);
  grid.FindPairs(11.9, &first);
  grid.Build(b, {}, 12.0);
  grid.FindPairs(11.9, &again);
  EXPECT_EQ(again, BrutePairs(b, {}, 11.9));
  grid.Build(a, {}, 12.0);
  grid.FindPairs(11.9, &again);
  EXPECT_EQ(first, again);
}

}  // namespace
}  // namespace utm
