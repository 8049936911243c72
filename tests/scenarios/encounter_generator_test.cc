#include "scenarios/encounter_generator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "scenarios/loader.h"
#include "scenarios/world_builder.h"
#include "tests/scenarios/bad_files.h"
#include "utm/route_planner.h"

namespace utm::scenario {
namespace {

using testing::expectError;

const std::string kRobust = std::string(UTM_SOURCE_DIR) + "/scenarios/stock/robust.pbtxt";

// A generated-encounter file with an obstacle in the middle of the airspace.
constexpr const char* kWithTower =
    R"(airspace { min { x: -40 y: -40 z: 0 } max { x: 40 y: 40 z: 20 } }
obstacle { id: "tower" box { min { x: -5 y: -5 z: 0 } max { x: 5 y: 5 z: 20 } } }
agent { id: "hero" role: HERO }
agent { id: "friend" role: FRIEND }
agent { id: "adversary" role: ADVERSARY }
encounters {
  mission_length_m { min: 20 max: 40 }
  cruise_altitude_m { min: 8 max: 12 }
  adversary_range_m { min: 10 max: 15 }
  adversary_mode: SINGLE_ATTACK
  adversary_mode: PERSISTENT
  gps_noise_sigma_m { min: 0.1 max: 0.2 }
}
simulation { max_steps: 400 }
)";

struct Generated {
  Scenario file;
  std::unique_ptr<EncounterGenerator> gen;
};

Generated load(const std::string& text) {
  Generated g;
  g.file = parseScenario(text, "inline.pbtxt", "");
  g.gen = std::make_unique<EncounterGenerator>(g.file, buildWorld(g.file, "inline.pbtxt"),
                                               "inline.pbtxt");
  return g;
}

TEST(EncounterGeneratorTest, SameSeedSameWorldOtherSeedOtherGeometry) {
  const Generated g = load(kWithTower);
  const auto a = g.gen->generate(42);
  const auto b = g.gen->generate(42);
  const auto c = g.gen->generate(43);
  ASSERT_EQ(a->agents.size(), 3u);
  for (std::size_t i = 0; i < a->agents.size(); ++i) {
    EXPECT_EQ(a->agents[i].start, b->agents[i].start);
    EXPECT_EQ(a->agents[i].route, b->agents[i].route);
  }
  EXPECT_EQ(a->rules.target_zone, b->rules.target_zone);
  EXPECT_NE(a->agents[a->hero].start, c->agents[c->hero].start);
}

TEST(EncounterGeneratorTest, EveryDrawRespectsRangesAirspaceAndObstacles) {
  const Generated g = load(kWithTower);
  int single = 0;
  for (std::uint64_t seed = 0; seed < 300; ++seed) {
    const auto w = g.gen->generate(seed);
    const AgentSpec& hero = w->agents[w->hero];
    const AgentSpec& fr = w->agents[w->friend_];
    const AgentSpec& adv = w->agents[w->adversary];
    const double length = (hero.goal - hero.start).head<2>().norm();
    EXPECT_GE(length, 20.0 - 1e-9);
    EXPECT_LE(length, 40.0 + 1e-9);
    ASSERT_EQ(hero.route.size(), 3u);
    EXPECT_GE(w->sim.cruise_altitude, 8.0);
    EXPECT_LE(w->sim.cruise_altitude, 12.0);
    EXPECT_DOUBLE_EQ(hero.route[0].z(), w->sim.cruise_altitude);
    EXPECT_GE(w->sensors.gps_sigma, 0.1);
    EXPECT_LE(w->sensors.gps_sigma, 0.2);
    // The Friend's route is parallel, 2.5-5 m to one side.
    const double lateral = (fr.start - hero.start).norm();
    EXPECT_GE(lateral, 2.5 - 1e-9);
    EXPECT_LE(lateral, 5.0 + 1e-9);
    EXPECT_NEAR((fr.goal - fr.start - (hero.goal - hero.start)).norm(), 0.0, 1e-9);
    for (const utm::Vec3& p : {hero.start, hero.goal, fr.start, fr.goal, adv.start}) {
      EXPECT_TRUE(w->airspace.contains(p)) << p.transpose();
    }
    // Straight routes keep the planning margin from the tower.
    for (const AgentSpec* a : {&hero, &fr}) {
      utm::Vec3 prev = a->start;
      for (const utm::Vec3& p : a->route) {
        EXPECT_GE(segmentObstacleDistance(prev, p, w->obstacles[0]), 1.0 - 1e-9);
        prev = p;
      }
    }
    const double range = (adv.start - w->rules.target_zone).head<2>().norm();
    EXPECT_GE(range, 10.0 - 1e-9);
    EXPECT_LE(range, 15.0 + 1e-9);
    single += w->rules.mode == AdversaryMode::kSingleAttack ? 1 : 0;
  }
  // Both listed modes are drawn.
  EXPECT_GT(single, 100);
  EXPECT_LT(single, 200);
}

TEST(EncounterGeneratorTest, AirspaceMarginShrinksTheGeofenceAroundTheEncounter) {
  std::string text = kWithTower;
  text.replace(text.find("encounters {") + 12, 0, "\n  airspace_margin_m { min: 3 max: 6 }");
  const Generated g = load(text);
  const Generated whole = load(kWithTower);
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const auto w = g.gen->generate(seed);
    const auto u = whole.gen->generate(seed);
    // The same encounter as without the field: only the geofence changes.
    for (std::size_t i = 0; i < w->agents.size(); ++i) {
      EXPECT_EQ(w->agents[i].start, u->agents[i].start);
      EXPECT_EQ(w->agents[i].goal, u->agents[i].goal);
    }
    EXPECT_EQ(u->airspace.lo, utm::Vec3(-40, -40, 0));  // unset: the file's airspace
    EXPECT_EQ(u->airspace.hi, utm::Vec3(40, 40, 20));
    // Inside the file's airspace, same z range, and every start, goal and the target zone at
    // least 3 m (the smallest margin) from the walls unless the file's wall is nearer.
    EXPECT_TRUE((w->airspace.lo.array() >= u->airspace.lo.array()).all());
    EXPECT_TRUE((w->airspace.hi.array() <= u->airspace.hi.array()).all());
    EXPECT_EQ(w->airspace.lo.z(), u->airspace.lo.z());
    EXPECT_EQ(w->airspace.hi.z(), u->airspace.hi.z());
    utm::Vec3 lo = w->rules.target_zone, hi = w->rules.target_zone;
    for (const AgentSpec& a : w->agents) {
      for (const utm::Vec3& p : {a.start, a.goal}) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
    }
    for (int k = 0; k < 2; ++k) {
      const double below = lo[k] - w->airspace.lo[k];
      const double above = w->airspace.hi[k] - hi[k];
      EXPECT_TRUE((below >= 3.0 - 1e-9 && below <= 6.0 + 1e-9) ||
                  w->airspace.lo[k] == u->airspace.lo[k])
          << "seed " << seed << " axis " << k << " margin " << below;
      EXPECT_TRUE((above >= 3.0 - 1e-9 && above <= 6.0 + 1e-9) ||
                  w->airspace.hi[k] == u->airspace.hi[k])
          << "seed " << seed << " axis " << k << " margin " << above;
      // Both sides of an axis use the same drawn margin when neither is clipped.
      if (w->airspace.lo[k] != u->airspace.lo[k] && w->airspace.hi[k] != u->airspace.hi[k]) {
        EXPECT_NEAR(below, above, 1e-9);
      }
    }
  }
  std::string bad = kWithTower;
  bad.replace(bad.find("encounters {") + 12, 0, "\n  airspace_margin_m { min: 0 max: 6 }");
  const ScenarioError e = expectError([&] { parseScenario(bad, "inline.pbtxt", ""); });
  EXPECT_EQ(e.field_path(), "encounters.airspace_margin_m.min");
  EXPECT_EQ(e.line(), 7);
}

TEST(EncounterGeneratorTest, StockRobustFileCoversEveryMissionDirection) {
  const Scenario s = loadScenario(kRobust);
  const EncounterGenerator gen(s, buildWorld(s, kRobust), kRobust);
  int quadrant[4] = {0, 0, 0, 0};
  for (std::uint64_t seed = 0; seed < 400; ++seed) {
    const auto w = gen.generate(seed);
    const utm::Vec3 d = w->agents[w->hero].goal - w->agents[w->hero].start;
    const double angle = std::atan2(d.y(), d.x()) + std::numbers::pi;
    ++quadrant[std::min(3, static_cast<int>(angle / (std::numbers::pi / 2)))];
  }
  for (int q : quadrant) EXPECT_GT(q, 60);
}

TEST(EncounterGeneratorTest, ImpossibleRangesAreALocatedError) {
  // A 120 m mission cannot fit a 40 m airspace.
  std::string text = kWithTower;
  text.replace(text.find("min: 20 max: 40"), 15, "min: 100 max: 120");
  // Build errors are located by re-reading the file, so this one lives on disk.
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / "utm_encounters_too_long.pbtxt";
  std::ofstream(file) << text;
  const ScenarioError e = expectError([&] {
    const Scenario s = loadScenario(file);
    EncounterGenerator(s, buildWorld(s, file.string()), file.string());
  });
  std::filesystem::remove(file);
  EXPECT_EQ(e.field_path(), "encounters");
  EXPECT_EQ(e.line(), 6);
  EXPECT_NE(std::string(e.what()).find("no encounter fits"), std::string::npos) << e.what();
}

TEST(EncounterGeneratorTest, LoaderLocatesBadIntervalsAndShortStepLimits) {
  std::string inverted = kWithTower;
  inverted.replace(inverted.find("min: 8 max: 12"), 14, "min: 12 max: 8");
  const ScenarioError e1 = expectError([&] { parseScenario(inverted, "inline.pbtxt", ""); });
  EXPECT_EQ(e1.field_path(), "encounters.cruise_altitude_m.max");
  EXPECT_EQ(e1.line(), 8);

  std::string short_steps = kWithTower;
  short_steps.replace(short_steps.find("max_steps: 400"), 14, "max_steps: 50");
  const ScenarioError e2 = expectError([&] { parseScenario(short_steps, "inline.pbtxt", ""); });
  EXPECT_EQ(e2.field_path(), "simulation.max_steps");
  EXPECT_NE(std::string(e2.what()).find("longest generated mission"), std::string::npos);

  const std::string two_adversaries =
      std::string(kWithTower) + "agent { id: \"adv2\" role: ADVERSARY }\n";
  const ScenarioError e3 = expectError([&] { parseScenario(two_adversaries, "inline.pbtxt", ""); });
  EXPECT_EQ(e3.field_path(), "agent[3].role");
}

}  // namespace
}  // namespace utm::scenario
