#include "tools/viewer/replay_scene.h"

#include <gtest/gtest.h>

#include <string>

#include "scenarios/corridor_builder.h"
#include "scenarios/corridor_loader.h"
#include "scenarios/scenario_error.h"
#include "utm/fleet_step.h"

namespace utm::viewer {
namespace {

const std::string kRoot = UTM_SOURCE_DIR;

TEST(ReplayScene, ThreeAgentScenarioGivesAirspaceAndTheFormation) {
  Replay r;
  r.drones = {{"adversary", "adversary"}, {"hero", "hero"}, {"friend", "friend"}};
  attachScene(r, kRoot + "/scenarios/stock/buildings.pbtxt");
  ASSERT_TRUE(r.airspace.has_value());
  EXPECT_EQ(r.airspace->lo, Vec3(-10, -10, 0));
  EXPECT_EQ(r.airspace->hi, Vec3(30, 30, 20));
  EXPECT_FALSE(r.obstacles.empty());
  EXPECT_FALSE(r.tube.has_value());
  EXPECT_EQ(r.partner, (std::vector<int>{-1, 2, 1}));
}

TEST(ReplayScene, CorridorGivesKindsAndPartnersById) {
  const std::string path = kRoot + "/scenarios/corridors/corridor_low.pbtxt";
  const scenario::CorridorScenario c = scenario::loadCorridor(path);
  const Fleet fleet = scenario::buildCorridorFleet(c, c.seed(), {}, path);
  int lead = 0;
  while (lead < fleet.size() && fleet.partner[lead] < 0) ++lead;
  ASSERT_LT(lead, fleet.size());
  const int mate = fleet.partner[lead];
  Replay r;
  r.drones = {{"not-a-flight", "hero"},
              {fleet.world.agents[mate].id, "friend"},
              {fleet.world.agents[lead].id, "hero"}};
  attachScene(r, path);
  EXPECT_EQ(r.obstacles.size(), 3u);
  ASSERT_TRUE(r.airspace.has_value());
  EXPECT_EQ(r.airspace->hi, Vec3(800, 240, 60));
  EXPECT_EQ(r.drones[0].kind, "hero");  // unknown ids keep their FCD type
  EXPECT_EQ(r.drones[1].kind, "cooperative");
  EXPECT_EQ(r.drones[2].kind, "cooperative");
  EXPECT_EQ(r.partner, (std::vector<int>{-1, 2, 1}));
  EXPECT_EQ(r.zones.protected_radius_m, fleet.conflict.protected_radius_m);
}

TEST(ReplayScene, BadFileIsAScenarioError) {
  Replay r;
  EXPECT_THROW(attachScene(r, std::string(UTM_TEST_DATA) + "/nonexistent.pbtxt"),
               scenario::ScenarioError);
}

}  // namespace
}  // namespace utm::viewer
