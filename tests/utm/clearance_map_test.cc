#include "utm/clearance_map.h"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace utm {
namespace {

// The paper's template airspace.
Aabb templateAirspace() { return Aabb{Vec3(-10, -10, 0), Vec3(30, 30, 20)}; }

Obstacle box(const std::string& id, const Vec3& lo, const Vec3& hi) {
  Obstacle o;
  o.id = id;
  o.shape = Obstacle::Shape::kBox;
  o.box = Aabb{lo, hi};
  return o;
}

Obstacle cylinder(const std::string& id, const Vec3& base, double radius, double height) {
  Obstacle o;
  o.id = id;
  o.shape = Obstacle::Shape::kCylinder;
  o.base = base;
  o.radius = radius;
  o.height = height;
  return o;
}

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("utm_clearance_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

constexpr double kRes = 0.25;
constexpr double kFar = 100.0;  // LiDAR range of the paper's setup

TEST(ClearanceMapTest, OpenAirspaceEqualsBoundaryDistances) {
  const ClearanceMap map(templateAirspace(), {}, kRes);
  EXPECT_FALSE(map.hasObstacles());
  const Vec3 p(0, 0, 10.5);
  // Heading +x: forward to x = 30, back to x = -10, left (+y) to 30, right to -10, up to 20,
  // down to 0.
  auto s = map.sectors(p, Vec3::UnitX(), kFar);
  EXPECT_DOUBLE_EQ(s[ClearanceMap::kForward], 30.0);
  EXPECT_DOUBLE_EQ(s[ClearanceMap::kBack], 10.0);
  EXPECT_DOUBLE_EQ(s[ClearanceMap::kLeft], 30.0);
  EXPECT_DOUBLE_EQ(s[ClearanceMap::kRight], 10.0);
  EXPECT_DOUBLE_EQ(s[ClearanceMap::kUp], 9.5);
  EXPECT_DOUBLE_EQ(s[ClearanceMap::kDown], 10.5);
  // Heading +y: left is -x.
  s = map.sectors(p, Vec3::UnitY(), kFar);
  EXPECT_DOUBLE_EQ(s[ClearanceMap::kForward], 30.0);
  EXPECT_DOUBLE_EQ(s[ClearanceMap::kBack], 10.0);
  EXPECT_DOUBLE_EQ(s[ClearanceMap::kLeft], 10.0);
  EXPECT_DOUBLE_EQ(s[ClearanceMap::kRight], 30.0);
  // Heading 45 deg (toward the paper's goal): corners at 30*sqrt2 and 10*sqrt2.
  s = map.sectors(p, Vec3(1, 1, 0).normalized(), kFar);
  EXPECT_NEAR(s[ClearanceMap::kForward], 30.0 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(s[ClearanceMap::kBack], 10.0 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(s[ClearanceMap::kLeft], 10.0 * std::sqrt(2.0), 1e-12);  // (-1, 1): x hits -10
  EXPECT_NEAR(s[ClearanceMap::kRight], 10.0 * std::sqrt(2.0), 1e-12);
  // Heading 30 deg from (5, 2, 4): forward exits x = 30 at t = 25 / cos30 = 28.87 before y = 30
  // (t = 28 / sin30 = 56).
  const Vec3 q(5, 2, 4);
  const Vec3 h(std::cos(M_PI / 6), std::sin(M_PI / 6), 0);
  s = map.sectors(q, h, kFar);
  EXPECT_NEAR(s[ClearanceMap::kForward], 25.0 / std::cos(M_PI / 6), 1e-12);
  // back (-cos, -sin): x = -10 at 15 / cos30 = 17.32, y = -10 at 12 / sin30 = 24.
  EXPECT_NEAR(s[ClearanceMap::kBack], 15.0 / std::cos(M_PI / 6), 1e-12);
  // left (-sin, cos): x = -10 at 15 / 0.5 = 30, y = 30 at 28 / cos30 = 32.33.
  EXPECT_NEAR(s[ClearanceMap::kLeft], 30.0, 1e-12);
  // right (sin, -cos): x = 30 at 50, y = -10 at 12 / cos30 = 13.86.
  EXPECT_NEAR(s[ClearanceMap::kRight], 12.0 / std::cos(M_PI / 6), 1e-12);
  EXPECT_DOUBLE_EQ(s[ClearanceMap::kUp], 16.0);
  EXPECT_DOUBLE_EQ(s[ClearanceMap::kDown], 4.0);
  // Non-horizontal headings are projected; a zero heading means +x.
  EXPECT_EQ(map.sectors(p, Vec3(2, 0, 5), kFar), map.sectors(p, Vec3::UnitX(), kFar));
  EXPECT_EQ(map.sectors(p, Vec3(0, 0, 1), kFar), map.sectors(p, Vec3::UnitX(), kFar));
}

TEST(ClearanceMapTest, InnerWallsCapEveryRay) {
  const ClearanceMap map(templateAirspace(), {box("b", Vec3(4, -1, 0), Vec3(6, 1, 20))}, kRes);
  const Aabb walls{Vec3(-2, -3, 0), Vec3(12, 5, 15)};
  const Vec3 p(0, 0, 10.5);
  const auto s = map.sectors(p, Vec3::UnitX(), kFar, walls);
  const auto whole = map.sectors(p, Vec3::UnitX(), kFar);
  EXPECT_DOUBLE_EQ(s[ClearanceMap::kForward], whole[ClearanceMap::kForward]);  // building first
  EXPECT_LT(s[ClearanceMap::kForward], 4.0 + kRes);
  EXPECT_DOUBLE_EQ(s[ClearanceMap::kBack], 2.0);
  EXPECT_DOUBLE_EQ(s[ClearanceMap::kLeft], 5.0);
  EXPECT_DOUBLE_EQ(s[ClearanceMap::kRight], 3.0);
  EXPECT_DOUBLE_EQ(s[ClearanceMap::kUp], 4.5);
  EXPECT_DOUBLE_EQ(s[ClearanceMap::kDown], 10.5);
  // The map's own airspace as walls changes nothing; outside the walls everything is 0.
  EXPECT_EQ(map.sectors(p, Vec3::UnitX(), kFar, templateAirspace()), whole);
  for (double c : map.sectors(Vec3(20, 0, 10), Vec3::UnitX(), kFar, walls)) EXPECT_EQ(c, 0.0);
}

TEST(ClearanceMapTest, CappedAtMaxRange) {
  const ClearanceMap open(templateAirspace(), {}, kRes);
  for (double c : open.sectors(Vec3(10, 10, 10), Vec3::UnitX(), 2.0)) EXPECT_DOUBLE_EQ(c, 2.0);
  const ClearanceMap built(templateAirspace(), {box("b", Vec3(10, -2, 0), Vec3(14, 2, 15))}, kRes);
  EXPECT_DOUBLE_EQ(built.clearance(Vec3(5, 0, 10.5), Vec3::UnitX(), 3.0), 3.0);
  EXPECT_DOUBLE_EQ(built.clearance(Vec3(5, 0, 10.5), Vec3::UnitX(), 5.5), 5.0);
  // A voxel just beyond the cap: face at 5, cap 4.99.
  EXPECT_DOUBLE_EQ(built.clearance(Vec3(5, 0, 10.5), Vec3::UnitX(), 4.99), 4.99);
  EXPECT_DOUBLE_EQ(built.clearance(Vec3(5, 0, 10.5), Vec3::UnitX(), 0.0), 0.0);
}

TEST(ClearanceMapTest, NextToBoxBuilding) {
  // Box faces on the 0.25 m grid: exact.
  const ClearanceMap map(templateAirspace(), {box("b", Vec3(10, -2, 0), Vec3(14, 2, 15))}, kRes);
  EXPECT_TRUE(map.hasObstacles());
  auto s = map.sectors(Vec3(5, 0, 10.5), Vec3::UnitX(), kFar);
  EXPECT_NEAR(s[ClearanceMap::kForward], 5.0, 1e-5);  // face x = 10
  EXPECT_DOUBLE_EQ(s[ClearanceMap::kBack], 15.0);     // boundary x = -10
  EXPECT_DOUBLE_EQ(s[ClearanceMap::kLeft], 30.0);     // boundary y = 30
  EXPECT_DOUBLE_EQ(s[ClearanceMap::kRight], 10.0);    // boundary y = -10
  EXPECT_DOUBLE_EQ(s[ClearanceMap::kUp], 9.5);
  EXPECT_DOUBLE_EQ(s[ClearanceMap::kDown], 10.5);
  // South of the building, heading +y: forward meets the face y = -2 after 4 m.
  s = map.sectors(Vec3(12, -6, 5), Vec3::UnitY(), kFar);
  EXPECT_NEAR(s[ClearanceMap::kForward], 4.0, 1e-5);
  EXPECT_DOUBLE_EQ(s[ClearanceMap::kBack], 4.0);  // boundary y = -10
  // Above the roof: down to the roof z = 15.
  s = map.sectors(Vec3(12, 0, 18), Vec3::UnitX(), kFar);
  EXPECT_NEAR(s[ClearanceMap::kDown], 3.0, 1e-5);
  EXPECT_DOUBLE_EQ(s[ClearanceMap::kUp], 2.0);

  // Faces off the grid (x = 10.1): within one voxel, never optimistic.
  const ClearanceMap off(templateAirspace(), {box("b", Vec3(10.1, -2, 0), Vec3(14, 2, 15))}, kRes);
  const double c = off.clearance(Vec3(5, 0, 10.5), Vec3::UnitX(), kFar);
  EXPECT_LE(c, 5.1 + 1e-5);
  EXPECT_GT(c, 5.1 - kRes);
  EXPECT_NEAR(c, 5.0, 1e-5);  // the voxel [10, 10.25] touches the box
  // An oblique ray onto the face x = 10 from (5, 0, 10.5) at 30 deg: true 5 / cos30.
  const Vec3 d(std::cos(M_PI / 6), std::sin(M_PI / 6), 0);
  // At x = 10 the 30 deg ray is at y = 2.89 > 2: it misses the box and exits at x = 30.
  EXPECT_NEAR(map.clearance(Vec3(5, 0, 10.5), d, kFar), 25.0 / std::cos(M_PI / 6), 1e-12);
  const Vec3 d2(std::cos(M_PI / 12), std::sin(M_PI / 12), 0);  // 15 deg: hits at y = 1.34
  const double t2 = 5.0 / std::cos(M_PI / 12);
  const double c2 = map.clearance(Vec3(5, 0, 10.5), d2, kFar);
  EXPECT_LE(c2, t2 + 1e-5);
  EXPECT_GT(c2, t2 - std::sqrt(3.0) * kRes);
}

TEST(ClearanceMapTest, NextToCylinder) {
  const ClearanceMap map(templateAirspace(), {cylinder("tower", Vec3(0, 10, 0), 2.0, 12.0)}, kRes);
  // Ray through the axis onto the surface at x = -2: true 4.
  double c = map.clearance(Vec3(-6, 10, 5), Vec3::UnitX(), kFar);
  EXPECT_LE(c, 4.0 + 1e-5);
  EXPECT_GT(c, 4.0 - kRes);
  // Off-axis chord at y = 11: surface at x = -sqrt(3).
  const double t = 6.0 - std::sqrt(3.0);
  c = map.clearance(Vec3(-6, 11, 5), Vec3::UnitX(), kFar);
  EXPECT_LE(c, t + 1e-5);
  EXPECT_GT(c, t - kRes);
  // From the far side, heading -x: surface at x = 2.
  c = map.clearance(Vec3(7, 10, 5), -Vec3::UnitX(), kFar);
  EXPECT_LE(c, 5.0 + 1e-5);
  EXPECT_GT(c, 5.0 - kRes);
  // Above the top (z = 12).
  EXPECT_NEAR(map.clearance(Vec3(0, 10, 15), -Vec3::UnitZ(), kFar), 3.0, 1e-5);
  // Passing beside it (y = 12.5 > 2 + voxel): boundary x = 30.
  EXPECT_DOUBLE_EQ(map.clearance(Vec3(-6, 12.5, 5), Vec3::UnitX(), kFar), 36.0);
}

TEST(ClearanceMapTest, InsideObstacleIsZero) {
  const ClearanceMap map(
      templateAirspace(),
      {box("b", Vec3(10, -2, 0), Vec3(14, 2, 15)), cylinder("tower", Vec3(0, 10, 0), 2.0, 12.0)},
      kRes);
  for (const Vec3& p : {Vec3(12, 0, 5), Vec3(10.01, -1.99, 0.01), Vec3(0.5, 10.5, 11.9)}) {
    EXPECT_TRUE(map.occupied(p)) << p.transpose();
    for (double c : map.sectors(p, Vec3::UnitX(), kFar)) EXPECT_EQ(c, 0.0) << p.transpose();
  }
  EXPECT_FALSE(map.occupied(Vec3(5, 0, 10.5)));
  EXPECT_FALSE(map.occupied(Vec3(0, 10, 12.3)));
  EXPECT_FALSE(map.occupied(Vec3(1.9, 11.9, 5)));  // inside the bounding box, outside the disc
}

TEST(ClearanceMapTest, DegenerateInputsGiveZero) {
  const ClearanceMap map(templateAirspace(), {box("b", Vec3(10, -2, 0), Vec3(14, 2, 15))}, kRes);
  const double nan = std::nan("");
  EXPECT_EQ(map.clearance(Vec3(5, 0, 5), Vec3::Zero(), kFar), 0.0);
  EXPECT_EQ(map.clearance(Vec3(nan, 0, 5), Vec3::UnitX(), kFar), 0.0);
  EXPECT_EQ(map.clearance(Vec3(5, 0, 5), Vec3(nan, 0, 0), kFar), 0.0);
  EXPECT_EQ(map.clearance(Vec3(50, 0, 5), Vec3::UnitX(), kFar), 0.0);        // outside the airspace
  EXPECT_EQ(map.clearance(Vec3(30, 0, 5), Vec3::UnitX(), kFar), 0.0);        // on the boundary
  EXPECT_DOUBLE_EQ(map.clearance(Vec3(5, 0, 5), Vec3(2, 0, 0), kFar), 5.0);  // normalised
  EXPECT_FALSE(map.occupied(Vec3(nan, 0, 0)));
}

TEST(ClearanceMapTest, RejectsBadResolutionAndAirspace) {
  EXPECT_THROW(ClearanceMap(templateAirspace(), {}, 0.0), std::invalid_argument);
  EXPECT_THROW(ClearanceMap(templateAirspace(), {}, -1.0), std::invalid_argument);
  EXPECT_THROW(ClearanceMap(templateAirspace(), {}, std::nan("")), std::invalid_argument);
  EXPECT_THROW(ClearanceMap(Aabb{Vec3(0, 0, 0), Vec3(0, 10, 10)}, {}, 0.25), std::invalid_argument);
  EXPECT_THROW(ClearanceMap(Aabb{Vec3(0, 0, 0), Vec3(1e5, 10, 10)}, {}, 0.25),
               std::invalid_argument);
  try {
    ClearanceMap(templateAirspace(), {}, -0.5);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("-0.5"), std::string::npos) << e.what();
  }
}

TEST(ClearanceMapTest, RejectsNonFiniteAndOversizedObstacles) {
  try {
    ClearanceMap(templateAirspace(), {box("nanbox", Vec3(std::nan(""), 0, 0), Vec3(1, 1, 1))},
                 kRes);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("nanbox"), std::string::npos) << e.what();
  }
  // 4 km x 4 km x 100 m of building at 0.25 m: 1e11 voxels, refused before inserting any.
  const Aabb huge{Vec3(-2000, -2000, 0), Vec3(2000, 2000, 100)};
  try {
    ClearanceMap(huge, {box("block", Vec3(-2000, -2000, 0), Vec3(2000, 2000, 100))}, kRes);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("block"), std::string::npos) << e.what();
  }
  // Two small obstacles at opposite corners: few voxels, but a 1.6e10-voxel distance grid (the
  // second obstacle takes the estimate over the limits).
  try {
    ClearanceMap(huge,
                 {box("a", Vec3(-1999, -1999, 0), Vec3(-1998, -1998, 1)),
                  box("b", Vec3(1998, 1998, 98), Vec3(1999, 1999, 99))},
                 kRes);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("obstacle 'b': the clearance map would hold 128 voxels"),
              std::string::npos)
        << e.what();
  }
}

TEST(ClearanceMapTest, BtFileRoundTrip) {
  // A 0.5 m tree with the cells of x in [10, 12], y in [-1, 1], z in [0, 14] occupied.
  octomap::OcTree src(0.5);
  for (double x = 10.25; x < 12; x += 0.5) {
    for (double y = -0.75; y < 1; y += 0.5) {
      for (double z = 0.25; z < 14; z += 0.5) src.updateNode(x, y, z, true);
    }
  }
  src.updateNode(0.25, 0.25, 19.75, false);  // a free cell must not become an obstacle
  const std::string path = tempPath("roundtrip.bt");
  ASSERT_TRUE(src.writeBinary(path));
  const ClearanceMap from_file(templateAirspace(), {}, kRes, path);
  const ClearanceMap declared(templateAirspace(), {box("b", Vec3(10, -1, 0), Vec3(12, 1, 14))},
                              kRes);
  EXPECT_TRUE(from_file.hasObstacles());
  EXPECT_NEAR(from_file.clearance(Vec3(5, 0, 10.5), Vec3::UnitX(), kFar), 5.0, 1e-5);
  EXPECT_TRUE(from_file.occupied(Vec3(11, 0, 5)));
  EXPECT_FALSE(from_file.occupied(Vec3(0.25, 0.25, 19.75)));
  for (const Vec3& p : {Vec3(5, 0, 10.5), Vec3(11, -5, 3), Vec3(11, 0, 17), Vec3(20, 0.5, 1)}) {
    for (const Vec3& h : {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0), Vec3(-1, 0.3, 0)}) {
      const auto a = from_file.sectors(p, h, kFar);
      const auto b = declared.sectors(p, h, kFar);
      for (int i = 0; i < 6; ++i) EXPECT_NEAR(a[i], b[i], 1e-9) << p.transpose() << " " << i;
    }
  }
  // Declared obstacles and the file are merged.
  const ClearanceMap both(templateAirspace(), {box("w", Vec3(0, -2, 0), Vec3(1, 2, 20))}, kRes,
                          path);
  EXPECT_NEAR(both.clearance(Vec3(5, 0, 10.5), Vec3::UnitX(), kFar), 5.0, 1e-5);
  EXPECT_NEAR(both.clearance(Vec3(5, 0, 10.5), -Vec3::UnitX(), kFar), 4.0, 1e-5);
  std::remove(path.c_str());
}

void expectBtError(const std::string& path, const std::string& what) {
  try {
    ClearanceMap map(templateAirspace(), {}, kRes, path);
    FAIL() << "no throw for " << what;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(ClearanceMapTest, BadBtFileThrowsWithFileName) {
  expectBtError(tempPath("does_not_exist.bt"), "missing file");

  const std::string text = tempPath("text.bt");
  std::ofstream(text) << "this is not an octree\n1 2 3\n";
  expectBtError(text, "text file");

  // A valid file cut in the middle of its data.
  octomap::OcTree src(0.5);
  for (double x = 0.25; x < 5; x += 0.5) src.updateNode(x, 0.25, 0.25, true);
  const std::string good = tempPath("good.bt");
  ASSERT_TRUE(src.writeBinary(good));
  std::ifstream in(good, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string cut = tempPath("cut.bt");
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() - 5);
  expectBtError(cut, "truncated file");
  EXPECT_NO_THROW(ClearanceMap(templateAirspace(), {}, kRes, good));

  // Header edits of the valid file.
  auto edited = [&](const std::string& name, const std::string& from, const std::string& to) {
    std::string b = bytes;
    const std::size_t at = b.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) b.replace(at, from.size(), to);
    const std::string path = tempPath(name);
    std::ofstream(path, std::ios::binary) << b;
    return path;
  };
  const std::string color = edited("color.bt", "id OcTree", "id ColorOcTree");
  const std::string res = edited("res.bt", "res 0.5", "res -0.5");
  const std::string count = edited("count.bt", "size ", "size 9");
  expectBtError(color, "other tree type");
  expectBtError(res, "bad resolution");
  expectBtError(count, "node count mismatch");
  const std::string extra = tempPath("extra.bt");
  std::ofstream(extra, std::ios::binary) << bytes << "xyz";
  expectBtError(extra, "trailing bytes");
  for (const std::string& p : {text, good, cut, color, res, count, extra}) std::remove(p.c_str());
}

// Reference: OctoMap's own castRay on the map's tree, converted to the entry distance of the hit
// voxel and combined with the exact boundary distance like ClearanceMap::clearance.
double castRayReference(const ClearanceMap& map, const Vec3& p, const Vec3& d, double range) {
  const Aabb& a = map.airspace();
  double cap = range;
  for (int i = 0; i < 3; ++i) {
    if (d[i] > 0) cap = std::min(cap, (a.hi[i] - p[i]) / d[i]);
    if (d[i] < 0) cap = std::min(cap, (a.lo[i] - p[i]) / d[i]);
  }
  const double res = map.resolution();
  octomap::point3d end;
  const octomap::point3d o(p.x(), p.y(), p.z()), dir(d.x(), d.y(), d.z());
  if (!map.tree().castRay(o, dir, end, true, cap + std::sqrt(3.0) * res)) return cap;
  double t = 0.0;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0) continue;
    const double ta = (end(i) - 0.5 * res - p[i]) / d[i], tb = (end(i) + 0.5 * res - p[i]) / d[i];
    t = std::max(t, std::min(ta, tb));
  }
  return std::min(cap, t);
}

TEST(ClearanceMapTest, DistanceGridWalkHitsTheSameVoxelsAsCastRay) {
  // Random rays in every direction (not only the sectors) among several shapes, also from
  // points outside the obstacles' bounding box.
  for (double res : {0.25, 0.4}) {
    const ClearanceMap map(
        templateAirspace(),
        {box("b", Vec3(10.1, -2, 0), Vec3(14, 2.3, 15)),
         cylinder("tower", Vec3(0, 10, 0), 2.0, 12.0), box("c", Vec3(15, 15, 3), Vec3(18, 25, 9)),
         cylinder("thin", Vec3(20, 5, 0), 0.3, 19.5)},
        res);
    std::uint64_t state = 12345;
    auto uniform = [&state](double lo, double hi) {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      return lo + (hi - lo) * static_cast<double>(state >> 11) / 9007199254740992.0;
    };
    int differ = 0, hits = 0;
    for (int k = 0; k < 20000; ++k) {
      const Vec3 p(uniform(-10, 30), uniform(-10, 30), uniform(0, 20));
      Vec3 d(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
      if (k % 3 == 0) d.z() = 0;  // many horizontal rays, as in the sectors
      if (d.norm() < 1e-3) continue;
      d.normalize();
      const double range = k % 5 == 0 ? 7.0 : kFar;
      const double got = map.clearance(p, d, range);
      const double want = castRayReference(map, p, d, range);
      hits += want < range && got < range;
      // Same voxel: equal up to OctoMap's float coordinates.
      if (std::abs(got - want) > 1e-4) {
        ++differ;
        ADD_FAILURE() << "res " << res << " p " << p.transpose() << " d " << d.transpose()
                      << " got " << got << " castRay " << want;
        if (differ > 5) return;
      }
    }
    EXPECT_GT(hits, 1000);  // the scene is not trivially empty
  }
}

TEST(ClearanceMapTest, ConcurrentQueriesMatchSerial) {
  const ClearanceMap map(
      templateAirspace(),
      {box("b", Vec3(10, -2, 0), Vec3(14, 2, 15)), cylinder("tower", Vec3(0, 10, 0), 2.0, 12.0),
       box("c", Vec3(15, 15, 0), Vec3(18, 25, 9))},
      kRes);
  std::vector<std::array<double, 6>> serial;
  auto query = [&](int k) {
    const double a = 0.1 * k;
    const Vec3 p(-9.0 + std::fmod(0.37 * k, 38.0), -9.0 + std::fmod(0.53 * k, 38.0),
                 0.5 + std::fmod(0.11 * k, 19.0));
    return map.sectors(p, Vec3(std::cos(a), std::sin(a), 0), kFar);
  };
  constexpr int kN = 2000;
  for (int k = 0; k < kN; ++k) serial.push_back(query(k));
  std::vector<std::thread> threads;
  std::vector<int> mismatches(4, 0);
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int k = 0; k < kN; ++k) mismatches[t] += query(k) != serial[k];
    });
  }
  for (auto& th : threads) th.join();
  for (int m : mismatches) EXPECT_EQ(m, 0);
}

TEST(ClearanceMapLimits, EstimateBlamesTheObstacleBeforeAllocating) {
  Obstacle kiosk, hall;
  kiosk.id = "kiosk";
  kiosk.box = Aabb{Vec3(5, 5, 0), Vec3(6, 6, 1)};
  hall.id = "hall";
  hall.box = Aabb{Vec3(8, 8, 0), Vec3(18, 18, 19)};
  const Aabb air = templateAirspace();
  const ClearanceMapEstimate small = ClearanceMap::estimate(air, {kiosk}, 0.02);
  EXPECT_EQ(small.first_over, -1);
  EXPECT_DOUBLE_EQ(small.voxels, 50.0 * 50 * 50);  // 1 m at 2 cm per axis
  const ClearanceMapEstimate big = ClearanceMap::estimate(air, {kiosk, hall}, 0.02);
  EXPECT_EQ(big.first_over, 1);
  EXPECT_GT(big.bytes, ClearanceMapEstimate::kMaxBytes);
  try {
    ClearanceMap(air, {kiosk, hall}, 0.02);  // 2.4e8 voxels: refused at once, no bad_alloc
    ADD_FAILURE() << "no ClearanceMapError";
  } catch (const ClearanceMapError& e) {
    EXPECT_EQ(e.cause(), ClearanceMapError::Cause::kObstacle);
    EXPECT_EQ(e.obstacle(), 1);
    EXPECT_NE(std::string(e.what()).find("'hall'"), std::string::npos) << e.what();
  }
  try {
    ClearanceMap(air, {}, 0.25, "/dev/null");
    ADD_FAILURE() << "no ClearanceMapError";
  } catch (const ClearanceMapError& e) {
    EXPECT_EQ(e.cause(), ClearanceMapError::Cause::kOctomapFile);
  }
}

}  // namespace
}  // namespace utm
