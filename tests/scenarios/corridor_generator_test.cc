#include "scenarios/corridor_generator.h"

#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>

#include "scenarios/corridor_builder.h"
#include "scenarios/corridor_loader.h"
#include "scenarios/obstacles.h"

namespace utm::scenario {
namespace {

std::string text(const CorridorScenario& c) {
  std::string out;
  google::protobuf::TextFormat::PrintToString(c, &out);
  return out;
}

// Heading change [deg] at centreline point k (0 < k < size - 1).
double bendDeg(const Tube& t, int k) {
  const double a = std::atan2(t.centreline(k).y() - t.centreline(k - 1).y(),
                              t.centreline(k).x() - t.centreline(k - 1).x());
  const double b = std::atan2(t.centreline(k + 1).y() - t.centreline(k).y(),
                              t.centreline(k + 1).x() - t.centreline(k).x());
  double d = std::abs(b - a) * 180.0 / std::numbers::pi;
  return d > 180.0 ? 360.0 - d : d;
}

// 300 seeds: the loader accepts each corridor's text, and a 40-flight fleet builds with every
// flight's route inside the volume (boxes) or the tube. The fleets are built with a 5 m octree:
// routes are planned and verified against the exact building shapes, the octree only serves the
// clearance sensors, and at the generated 1 m most of the build time is voxelising buildings.
TEST(CorridorGeneratorTest, LoaderAcceptsAndFleetRoutesStayInsideFor300Seeds) {
  CorridorOptions fleet_options;
  fleet_options.flights = 40;
  for (std::uint64_t seed = 0; seed < 300; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const CorridorScenario generated = generateCorridor(seed);
    const std::string file = "generated_" + std::to_string(seed) + ".pbtxt";
    CorridorScenario c;
    ASSERT_NO_THROW(c = parseCorridor(text(generated), file));
    c.mutable_planning()->set_octree_resolution_m(5.0);
    Fleet fleet;
    ASSERT_NO_THROW(fleet = buildCorridorFleet(c, seed, fleet_options, file));
    ASSERT_EQ(fleet.tube.has_value(), c.has_tube());
    int flights = 0;
    for (int i = 0; i < fleet.size(); ++i) {
      if (!fleet.isFlight(i)) continue;
      ++flights;
      const AgentSpec& a = fleet.world.agents[i];
      utm::Vec3 prev = a.start;
      for (const utm::Vec3& p : a.route) {
        if (fleet.tube) {
          ASSERT_TRUE(fleet.tube->containsSegment(prev, p))
              << a.id << ": (" << prev.transpose() << ") -> (" << p.transpose() << ")";
        } else {
          ASSERT_TRUE(fleet.world.airspace.contains(p, 1e-9)) << a.id << ": " << p.transpose();
        }
        prev = p;
      }
    }
    EXPECT_GE(flights, 40);
  }
}

TEST(CorridorGeneratorTest, SameSeedGivesByteIdenticalTextOtherSeedsDiffer) {
  std::set<std::string> texts;
  for (std::uint64_t seed = 1000; seed < 1020; ++seed) {
    const std::string a = text(generateCorridor(seed));
    EXPECT_EQ(a, text(generateCorridor(seed))) << "seed " << seed;
    texts.insert(a);
  }
  EXPECT_EQ(texts.size(), 20u);
}

TEST(CorridorGeneratorTest, HundredSeedsSpanKindsShapesCountsAndLayouts) {
  const CorridorGeneratorOptions o;
  int boxes = 0, tubes = 0;
  std::set<int> buildings, vertiports, points, layers;
  std::set<std::string> layouts;
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const CorridorScenario c = generateCorridor(seed);
    EXPECT_EQ(c.seed(), seed);
    EXPECT_EQ(c.name(), "generated_" + std::to_string(seed));
    buildings.insert(c.obstacle_size());
    vertiports.insert(c.vertiport_size());
    layers.insert(c.altitude_layers());
    for (const char* l : {"(ends)", "(sides)", "(hubs)"}) {
      if (c.description().find(l) != std::string::npos) layouts.insert(l);
    }
    for (const Vertiport& v : c.vertiport()) {
      EXPECT_GE(v.pad_radius_m(), o.pad_radius_m.min - 0.05);
      EXPECT_LE(v.pad_radius_m(), o.pad_radius_m.max + 0.05);
    }
    if (c.has_tube()) {
      ++tubes;
      const Tube& t = c.tube();
      points.insert(t.centreline_size());
      EXPECT_GE(t.width_m(), o.tube_width_m.min - 0.05);
      EXPECT_LE(t.width_m(), o.tube_width_m.max + 0.05);
      const double ceiling = c.altitude_max_m() + t.headroom_m();
      EXPECT_GE(ceiling, o.ceiling_m.min - 0.1);
      EXPECT_LE(ceiling, o.ceiling_m.max + 0.1);
      for (int k = 1; k + 1 < t.centreline_size(); ++k) {
        EXPECT_GE(bendDeg(t, k), o.bend_deg.min - 0.5) << "bend " << k;
        EXPECT_LE(bendDeg(t, k), o.bend_deg.max + 0.5) << "bend " << k;
      }
    } else {
      ++boxes;
      const double length = std::max(c.volume().max().x(), c.volume().max().y());
      const double width = std::min(c.volume().max().x(), c.volume().max().y());
      EXPECT_LE(width, length);
      EXPECT_GE(length, o.box_length_m.min - 0.05);
      EXPECT_LE(length, o.box_length_m.max + 0.05);
      EXPECT_GE(width, o.box_width_m.min - 0.05);
      EXPECT_LE(width, o.box_width_m.max + 0.05);
      EXPECT_GE(c.volume().max().z(), o.ceiling_m.min - 0.05);
      EXPECT_LE(c.volume().max().z(), o.ceiling_m.max + 0.05);
      for (const Obstacle& b : c.obstacle()) {
        const utm::Aabb fb = toObstacle(b).bounds();
        EXPECT_GE(fb.lo.x(), 0.0) << b.id();
        EXPECT_GE(fb.lo.y(), 0.0) << b.id();
        EXPECT_LE(fb.hi.x(), c.volume().max().x()) << b.id();
        EXPECT_LE(fb.hi.y(), c.volume().max().y()) << b.id();
      }
      EXPECT_NEAR(c.demand().concurrent().departure_window_s(), o.departure_window_s_per_m * length,
                  0.051);
    }
    EXPECT_GE(c.altitude_max_m() - c.altitude_min_m() + 1e-9,
              o.min_layer_spacing_m * (c.altitude_layers() - 1));
    EXPECT_EQ(c.demand().concurrent().flights(), o.flights);
    EXPECT_DOUBLE_EQ(c.mix().cooperative(), 2.0 / 3.0);
    EXPECT_DOUBLE_EQ(c.mix().interceptor_rate(), 0.1);
    EXPECT_EQ(c.planning().octree_resolution_m(), 1.0);
  }
  EXPECT_GT(boxes, 25);
  EXPECT_GT(tubes, 25);
  EXPECT_EQ(buildings, (std::set<int>{0, 1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_EQ(vertiports, (std::set<int>{2, 3, 4, 5, 6, 7, 8}));
  EXPECT_EQ(points, (std::set<int>{2, 3, 4, 5}));
  EXPECT_EQ(layers, (std::set<int>{2, 3, 4}));
  EXPECT_EQ(layouts.size(), 3u);
}

TEST(CorridorGeneratorTest, OptionsAreRespected) {
  CorridorGeneratorOptions boxes;
  boxes.tube_share = 0.0;
  boxes.flights = 17;
  boxes.buildings = {3, 3};
  boxes.vertiports = {5, 5};
  boxes.interceptor_rate = {0.2, 0.3};
  boxes.cooperative_fraction = {0.0, 0.5};
  CorridorGeneratorOptions tubes;
  tubes.tube_share = 1.0;
  tubes.tube_points = {4, 4};
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const CorridorScenario b = generateCorridor(seed, boxes);
    EXPECT_TRUE(b.has_volume());
    EXPECT_EQ(b.demand().concurrent().flights(), 17);
    EXPECT_EQ(b.obstacle_size(), 3);
    EXPECT_EQ(b.vertiport_size(), 5);
    EXPECT_GE(b.mix().interceptor_rate(), 0.2);
    EXPECT_LE(b.mix().interceptor_rate(), 0.3);
    EXPECT_LE(b.mix().cooperative(), 0.5);
    EXPECT_DOUBLE_EQ(b.mix().cooperative() + b.mix().noncooperative(), 1.0);
    const CorridorScenario t = generateCorridor(seed, tubes);
    ASSERT_TRUE(t.has_tube());
    EXPECT_EQ(t.tube().centreline_size(), 4);
  }
}

TEST(CorridorGeneratorTest, RejectsOptionsOutOfRange) {
  const auto expectInvalid = [](const CorridorGeneratorOptions& o, const std::string& field) {
    try {
      generateCorridor(1, o);
      ADD_FAILURE() << "no error for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  CorridorGeneratorOptions o;
  o.tube_share = 1.5;
  expectInvalid(o, "tube_share = 1.5");
  o = {};
  o.vertiports = {1, 4};
  expectInvalid(o, "vertiports = [1, 4]");
  o = {};
  o.box_width_m = {300, 200};
  expectInvalid(o, "box_width_m = [300, 200]");
  o = {};
  o.pad_radius_m = {30, 40};
  expectInvalid(o, "pad_radius_m.min = 30");
  o = {};
  o.flights = 0;
  expectInvalid(o, "flights = 0");
}

TEST(CorridorGeneratorTest, ImpossibleOptionsFailAfterTheAttemptBudget) {
  CorridorGeneratorOptions o;
  o.tube_share = 0.0;
  o.box_length_m = {100, 100};
  o.box_width_m = {60, 60};
  o.vertiports = {8, 8};
  o.pad_radius_m = {20, 20};
  EXPECT_THROW(generateCorridor(3, o), std::runtime_error);
}

}  // namespace
}  // namespace utm::scenario
