#include "scenarios/world_builder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "scenarios/loader.h"
#include "scenarios/scenario_error.h"

namespace utm::scenario {
namespace {

// The simulator vector (utm::scenario::Vec3 is the proto message).
using V3 = utm::Vec3;

World build(const std::string& text) {
  return buildWorld(parseScenario(text, "inline.pbtxt", ""), "inline.pbtxt");
}

World stock(const std::string& name) {
  const std::string file = std::string(UTM_SOURCE_DIR) + "/scenarios/stock/" + name + ".pbtxt";
  return buildWorld(loadScenario(file), file);
}

const char* kAirspace = "airspace { min { x: -10 y: -10 z: 0 } max { x: 30 y: 30 z: 20 } }\n";

const char* kTemplateAgents = R"pb(
  agent {
    id: "hero"
    role: HERO
    start { x: 0 y: 0 z: 0 }
    goal { x: 20.3 y: 20.3 z: 0 }
  }
  agent {
    id: "friend"
    role: FRIEND
    start { x: 0 y: 3 z: 0 }
    goal { x: 20.3 y: 23.3 z: 0 }
  }
  agent {
    id: "adversary"
    role: ADVERSARY
    start { x: 20 y: 0 z: 10 }
  }
)pb";

void expectVec(const V3& got, const V3& want, double tol = 1e-12) {
  EXPECT_NEAR((got - want).norm(), 0.0, tol) << got.transpose() << " vs " << want.transpose();
}

TEST(WorldBuilderTest, RolesMap) {
  EXPECT_EQ(toRole(HERO), utm::Role::kHero);
  EXPECT_EQ(toRole(FRIEND), utm::Role::kFriend);
  EXPECT_EQ(toRole(ADVERSARY), utm::Role::kAdversary);
  EXPECT_EQ(toRole(ROLE_UNSPECIFIED), utm::Role::kHero);
}

TEST(WorldBuilderTest, DefaultsAreThePapersValues) {
  const World w = build(std::string("name: \"t\"\n") + kAirspace + kTemplateAgents);
  EXPECT_EQ(w.name, "t");
  expectVec(w.airspace.lo, V3(-10, -10, 0));
  expectVec(w.airspace.hi, V3(30, 30, 20));
  EXPECT_EQ(w.sim.dt, 0.1);
  EXPECT_EQ(w.sim.move_delta, 0.75);
  EXPECT_EQ(w.sim.collision_radius, 1.5);
  EXPECT_EQ(w.sim.max_steps, 200);
  EXPECT_EQ(w.sim.evasion_range, 25.0);
  EXPECT_EQ(w.sim.goal_radius, 1.0);
  EXPECT_EQ(w.sim.separation_shaping, 10.0);
  EXPECT_EQ(w.sim.cruise_altitude, 10.5);
  EXPECT_EQ(w.sensors.camera_range, 50.0);
  EXPECT_EQ(w.sensors.lidar_range, 100.0);
  EXPECT_EQ(w.sensors.gps_sigma, 0.0);
  EXPECT_TRUE(w.sensors.v2v);
  EXPECT_EQ(w.sensors.ttc_cap, 10.0);
  EXPECT_EQ(w.rules.mode, AdversaryMode::kUnlimited);
  EXPECT_EQ(w.rules.max_passes, 3);
  EXPECT_EQ(w.rules.pass_radius, 4.0);
  EXPECT_EQ(w.rules.reposition_fraction, 0.6);
  expectVec(w.rules.target_zone, V3(10, 10, 10));
  EXPECT_EQ(w.start_jitter, 0.0);
  EXPECT_EQ(w.seed, 1u);
  ASSERT_NE(w.clearance, nullptr);
  EXPECT_FALSE(w.clearance->hasObstacles());
  EXPECT_EQ(w.clearance->resolution(), 0.25);
  EXPECT_FALSE(w.octomap_obstacles);
}

TEST(WorldBuilderTest, EveryValueIsCarriedOver) {
  const World w = build(std::string(kAirspace) + kTemplateAgents + R"pb(
    simulation {
      dt_s: 0.2
      move_delta_m: 0.5
      collision_radius_m: 2
      max_steps: 123
      evasion_range_m: 30
      goal_radius_m: 0.8
      separation_shaping_m: 12
      cruise_altitude_m: 12
    }
    sensors { camera_range_m: 40 lidar_range_m: 60 gps_noise_sigma_m: 0.1 v2v: false ttc_cap_s: 8 }
    adversary {
      mode: PERSISTENT
      max_passes: 5
      pass_radius_m: 3
      reposition_fraction: 0.5
      target_zone { x: 5 y: 6 z: 7 }
    }
    randomization { start_jitter_m: 0.5 }
    planning { octree_resolution_m: 0.5 }
    seed: 99
  )pb");
  EXPECT_EQ(w.sim.dt, 0.2);
  EXPECT_EQ(w.sim.move_delta, 0.5);
  EXPECT_EQ(w.sim.collision_radius, 2.0);
  EXPECT_EQ(w.sim.max_steps, 123);
  EXPECT_EQ(w.sim.evasion_range, 30.0);
  EXPECT_EQ(w.sim.goal_radius, 0.8);
  EXPECT_EQ(w.sim.separation_shaping, 12.0);
  EXPECT_EQ(w.sim.cruise_altitude, 12.0);
  EXPECT_EQ(w.sensors.camera_range, 40.0);
  EXPECT_EQ(w.sensors.lidar_range, 60.0);
  EXPECT_EQ(w.sensors.gps_sigma, 0.1);
  EXPECT_FALSE(w.sensors.v2v);
  EXPECT_EQ(w.sensors.ttc_cap, 8.0);
  EXPECT_EQ(w.rules.mode, AdversaryMode::kPersistent);
  EXPECT_EQ(w.rules.max_passes, 5);
  EXPECT_EQ(w.rules.pass_radius, 3.0);
  EXPECT_EQ(w.rules.reposition_fraction, 0.5);
  expectVec(w.rules.target_zone, V3(5, 6, 7));
  EXPECT_EQ(w.start_jitter, 0.5);
  EXPECT_EQ(w.seed, 99u);
  EXPECT_EQ(w.clearance->resolution(), 0.5);
  // Routes use the scenario's cruise altitude.
  expectVec(w.agents[0].route.front(), V3(0, 0, 12));
}

TEST(WorldBuilderTest, AdversaryModes) {
  const std::string base = std::string(kAirspace) + kTemplateAgents;
  EXPECT_EQ(build(base + "adversary { mode: SINGLE_ATTACK }").rules.mode,
            AdversaryMode::kSingleAttack);
  EXPECT_EQ(build(base + "adversary { mode: PERSISTENT }").rules.mode, AdversaryMode::kPersistent);
  EXPECT_EQ(build(base + "adversary { mode: UNLIMITED }").rules.mode, AdversaryMode::kUnlimited);
}

TEST(WorldBuilderTest, OpenAirspaceGivesThePapersStraightRoutes) {
  const World w = build(std::string(kAirspace) + kTemplateAgents);
  ASSERT_EQ(w.size(), 3);
  EXPECT_EQ(w.hero, 0);
  EXPECT_EQ(w.friend_, 1);
  EXPECT_EQ(w.adversary, 2);
  const AgentSpec& hero = w.agents[0];
  EXPECT_EQ(hero.id, "hero");
  EXPECT_EQ(hero.role, utm::Role::kHero);
  expectVec(hero.start, V3(0, 0, 0));
  expectVec(hero.goal, V3(20.3, 20.3, 0));
  ASSERT_EQ(hero.route.size(), 3u);
  expectVec(hero.route[0], V3(0, 0, 10.5));
  expectVec(hero.route[1], V3(20.3, 20.3, 10.5));
  expectVec(hero.route[2], V3(20.3, 20.3, 0));
  EXPECT_NEAR(hero.nominal_length, 21.0 + 20.3 * std::sqrt(2.0), 1e-9);
  const AgentSpec& fr = w.agents[1];
  EXPECT_EQ(fr.role, utm::Role::kFriend);
  ASSERT_EQ(fr.route.size(), 3u);
  expectVec(fr.route[0], V3(0, 3, 10.5));
  expectVec(fr.route[1], V3(20.3, 23.3, 10.5));
  expectVec(fr.route[2], V3(20.3, 23.3, 0));
  const AgentSpec& adv = w.agents[2];
  EXPECT_EQ(adv.role, utm::Role::kAdversary);
  expectVec(adv.start, V3(20, 0, 10));
  EXPECT_TRUE(adv.route.empty());
}

TEST(WorldBuilderTest, RoleIndicesFollowTheFileOrder) {
  const World w = build(std::string(kAirspace) + R"pb(
    agent {
      id: "a"
      role: ADVERSARY
      start { x: 20 y: 0 z: 10 }
    }
    agent {
      id: "f"
      role: FRIEND
      start { x: 0 y: 3 z: 0 }
      goal { x: 20.3 y: 23.3 z: 0 }
    }
    agent {
      id: "h"
      role: HERO
      start { x: 0 y: 0 z: 0 }
      goal { x: 20.3 y: 20.3 z: 0 }
    }
    agent {
      id: "f2"
      role: FRIEND
      start { x: 5 y: 0 z: 0 }
      goal { x: 5 y: 20 z: 0 }
    }
  )pb");
  ASSERT_EQ(w.size(), 4);
  EXPECT_EQ(w.adversary, 0);
  EXPECT_EQ(w.friend_, 1);  // the first Friend
  EXPECT_EQ(w.hero, 2);
  EXPECT_EQ(w.agents[3].id, "f2");
  EXPECT_EQ(w.agents[3].role, utm::Role::kFriend);
  EXPECT_EQ(w.agents[3].route.size(), 3u);
}

TEST(WorldBuilderTest, BuildingsRoutesKeepTheMarginAndAreDeterministic) {
  const World w = stock("buildings");
  ASSERT_EQ(w.obstacles.size(), 2u);
  EXPECT_TRUE(w.clearance->hasObstacles());
  EXPECT_TRUE(w.clearance->occupied(V3(9.5, 9, 8)));  // inside the tower block
  EXPECT_TRUE(w.clearance->occupied(V3(16, 20, 7)));  // inside the round tower
  EXPECT_FALSE(w.clearance->occupied(V3(0, 0, 5)));
  const double margin = 1.0;  // planning.clearance_margin_m of the file
  for (const AgentSpec& a : w.agents) {
    if (a.role == utm::Role::kAdversary) continue;
    ASSERT_GE(a.route.size(), 3u) << a.id;
    // Takeoff top, cruise end and goal are the documented fixed points.
    expectVec(a.route.front(), V3(a.start.x(), a.start.y(), w.sim.cruise_altitude));
    expectVec(a.route[a.route.size() - 2], V3(a.goal.x(), a.goal.y(), w.sim.cruise_altitude));
    expectVec(a.route.back(), a.goal);
    // The straight diagonal would cut the tower block: the cruise bends.
    EXPECT_GT(a.route.size(), 3u) << a.id;
    // Margin on the final polyline, sampled every 1 cm; length matches the polyline.
    V3 prev = a.start;
    double length = 0.0;
    for (const V3& wp : a.route) {
      EXPECT_TRUE(w.airspace.contains(wp)) << a.id;
      const double seg = (wp - prev).norm();
      length += seg;
      const int n = std::max(1, static_cast<int>(seg / 0.01));
      for (int k = 0; k <= n; ++k) {
        const V3 p = prev + (wp - prev) * (static_cast<double>(k) / n);
        for (const utm::Obstacle& o : w.obstacles) {
          ASSERT_GE(o.distance(p), margin - 1e-6)
              << a.id << " near " << o.id << " at " << p.transpose();
        }
      }
      prev = wp;
    }
    EXPECT_NEAR(a.nominal_length, length, 1e-9) << a.id;
  }
  const World again = stock("buildings");
  for (int i = 0; i < w.size(); ++i) EXPECT_EQ(w.agents[i].route, again.agents[i].route);
}

TEST(WorldBuilderTest, BlockedTakeoffColumnIsAScenarioError) {
  // A roof over the Hero's start (the start itself is free).
  const std::string text = std::string(kAirspace) + R"pb(
    obstacle {
      id: "roof"
      box {
        min { x: -2 y: -2 z: 5 }
        max { x: 2 y: 2 z: 6 }
      }
    }
    agent {
      id: "hero"
      role: HERO
      start { x: 0 y: 0 z: 0 }
      goal { x: 20.3 y: 20.3 z: 0 }
    }
  )pb";
  const Scenario s = parseScenario(text, "inline.pbtxt", "");
  try {
    buildWorld(s, "inline.pbtxt");
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), "inline.pbtxt");
    EXPECT_EQ(e.field_path(), "agent[0]");
    EXPECT_NE(std::string(e.what()).find("hero"), std::string::npos) << e.what();
  }
}

TEST(WorldBuilderTest, EveryStockScenarioBuilds) {
  for (const char* name : {"phase1", "phase2", "scenario1", "scenario2", "buildings"}) {
    const World w = stock(name);
    EXPECT_EQ(w.name, name);
    EXPECT_GE(w.hero, 0) << name;
    EXPECT_GE(w.friend_, 0) << name;
  }
  EXPECT_EQ(stock("phase1").adversary, -1);
  EXPECT_EQ(stock("scenario1").rules.mode, AdversaryMode::kSingleAttack);
  EXPECT_EQ(stock("scenario2").rules.mode, AdversaryMode::kPersistent);
  EXPECT_EQ(stock("scenario2").sim.max_steps, 600);
}

}  // namespace
}  // namespace utm::scenario

namespace utm::scenario {
namespace {

TEST(WorldBuilderTest, AnExhaustedPlannerBudgetIsALocatedErrorAtTheAgent) {
  const std::string file =
      std::string(UTM_SOURCE_DIR) + "/tests/data/scenarios/unplannable/tiny_planner_budget.pbtxt";
  const Scenario s = loadScenario(file);
  for (int k = 0; k < 2; ++k) {  // deterministic: the same error every time
    try {
      buildWorld(s, file);
      FAIL() << "expected a ScenarioError";
    } catch (const ScenarioError& e) {
      EXPECT_EQ(e.line(), 8);
      EXPECT_EQ(e.column(), 1);
      EXPECT_EQ(e.field_path(), "agent[0]");
      EXPECT_NE(std::string(e.what()).find("planner budget of 1 evaluations exhausted"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(WorldBuilderTest, InMemoryTextKeepsAnUnlocatedBuildError) {
  std::string text = R"pb(
    airspace {
      min { x: -10 y: -10 z: 0 }
      max { x: 30 y: 30 z: 20 }
    }
    obstacle {
      id: "tower"
      box {
        min { x: 7 y: 7 z: 0 }
        max { x: 13 y: 13 z: 18 }
      }
    }
    agent {
      id: "hero"
      role: HERO
      start { x: 0 y: 0 z: 0 }
      goal { x: 20.3 y: 20.3 z: 0 }
    }
    planning { max_evaluations: 1 }
  )pb";
  try {
    buildWorld(parseScenario(text, "inline.pbtxt", ""), "inline.pbtxt");
    FAIL() << "expected a ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.line(), 0);  // no file to locate it in
    EXPECT_EQ(e.field_path(), "agent[0]");
  }
}

}  // namespace
}  // namespace utm::scenario
