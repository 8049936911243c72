#include "utm/feature_schema.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "tests/utm/test_worlds.h"
#include "utm/observation.h"
#include "utm/rng.h"
#include "utm/step.h"

namespace utm {
namespace {

using testing::templateWorld;

bool snakeCase(const std::string& s) {
  if (s.empty() || !(s[0] >= 'a' && s[0] <= 'z')) return false;
  for (char c : s) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  }
  return true;
}

void expectWellFormed(const std::vector<Feature>& f) {
  const std::set<std::string> groups = {"own",       "adversary", "friend", "goal",
                                        "clearance", "threat",    "hero"};
  std::set<std::string> names;
  for (const Feature& x : f) {
    EXPECT_TRUE(snakeCase(x.name)) << x.name;
    EXPECT_TRUE(names.insert(x.name).second) << "duplicate " << x.name;
    EXPECT_TRUE(groups.count(x.group)) << x.name << " group " << x.group;
    EXPECT_FALSE(x.unit.empty()) << x.name;
    EXPECT_TRUE(std::isfinite(x.lo) && std::isfinite(x.hi)) << x.name;
    EXPECT_LE(x.lo, x.hi) << x.name;
  }
}

TEST(FeatureSchemaTest, HeroSchemaLayout) {
  const World w = templateWorld();
  const std::vector<Feature> f = heroFeatureSchema(w);
  ASSERT_EQ(kHeroObsDim, 36);
  ASSERT_EQ(f.size(), 36u);
  expectWellFormed(f);
  // Names the design fixes, at their enum index.
  const std::map<int, std::string> fixed = {
      {kAdvTtc, "adv_ttc"},         {kClForward, "cl_forward"},  {kClBack, "cl_back"},
      {kClLeft, "cl_left"},         {kClRight, "cl_right"},      {kClUp, "cl_up"},
      {kClDown, "cl_down"},         {kAdvRisk, "adv_risk"},      {kAdvDistance, "adv_distance"},
      {kHeadingSin, "heading_sin"}, {kHeadingCos, "heading_cos"}};
  for (const auto& [i, name] : fixed) EXPECT_EQ(f[i].name, name) << i;
  // Groups by slot.
  auto groupOf = [&](int i) { return f[i].group; };
  for (int i = kOwnX; i <= kHeadingCos; ++i) EXPECT_EQ(groupOf(i), "own") << i;
  for (int i = kAdvRelX; i <= kAdvBearingCos; ++i) EXPECT_EQ(groupOf(i), "adversary") << i;
  for (int i = kFriendRelX; i <= kFriendRelVz; ++i) EXPECT_EQ(groupOf(i), "friend") << i;
  for (int i = kWaypointRelX; i <= kWaypointRelZ; ++i) EXPECT_EQ(groupOf(i), "goal") << i;
  for (int i = kClForward; i <= kClDown; ++i) EXPECT_EQ(groupOf(i), "clearance") << i;
  for (int i : {int(kAdvTtc), int(kAdvRisk), int(kThreatInRange), int(kThreatOnPath)}) {
    EXPECT_EQ(groupOf(i), "threat") << i;
  }
  // Units.
  EXPECT_EQ(f[kOwnX].unit, "m");
  EXPECT_EQ(f[kOwnVz].unit, "m/s");
  EXPECT_EQ(f[kAdvTtc].unit, "s");
  EXPECT_EQ(f[kAdvRisk].unit, "1");
  EXPECT_EQ(f[kClUp].unit, "m");
  // Bounds for this world.
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(f[kOwnX + k].lo, w.airspace.lo[k]);
    EXPECT_EQ(f[kOwnX + k].hi, w.airspace.hi[k]);
  }
  EXPECT_EQ(f[kAdvDistance].lo, 0.0);
  EXPECT_EQ(f[kAdvDistance].hi, w.sensors.camera_range);
  EXPECT_EQ(f[kAdvTtc].lo, 0.0);
  EXPECT_EQ(f[kAdvTtc].hi, w.sensors.ttc_cap);
  EXPECT_EQ(f[kAdvRisk].lo, 0.0);
  EXPECT_EQ(f[kAdvRisk].hi, 1.0);
  for (int i = kClForward; i <= kClDown; ++i) {
    EXPECT_EQ(f[i].lo, 0.0);
    EXPECT_EQ(f[i].hi, w.sensors.lidar_range);
  }
  EXPECT_EQ(f[kThreatInRange].hi, 1.0);
}

TEST(FeatureSchemaTest, AdversarySchemaLayout) {
  const World w = templateWorld();
  const std::vector<Feature> f = adversaryFeatureSchema(w);
  ASSERT_EQ(kAdversaryObsDim, 18);
  ASSERT_EQ(f.size(), 18u);
  expectWellFormed(f);
  for (int i = kAdvOwnX; i <= kAdvOwnVz; ++i) EXPECT_EQ(f[i].group, "own") << i;
  for (int i = kHeroRelX; i <= kHeroBearingCos; ++i) EXPECT_EQ(f[i].group, "hero") << i;
  EXPECT_EQ(f[kHeroTtc].unit, "s");
  EXPECT_EQ(f[kHeroTtc].hi, w.sensors.ttc_cap);
  EXPECT_EQ(f[kHeroClosingSpeed].unit, "m/s");
  EXPECT_EQ(f[kHeroInCruiseZone].lo, 0.0);
  EXPECT_EQ(f[kHeroInCruiseZone].hi, 1.0);
  EXPECT_EQ(f[kHeroDistance].hi, w.sensors.camera_range);
}

TEST(FeatureSchemaTest, BoundsFollowTheWorld) {
  World w = templateWorld();
  w.sensors.camera_range = 30;
  w.sensors.lidar_range = 12;
  w.sensors.ttc_cap = 4;
  w.airspace = Aabb{Vec3(0, 0, 0), Vec3(100, 50, 40)};
  const std::vector<Feature> f = heroFeatureSchema(w);
  EXPECT_EQ(f[kAdvDistance].hi, 30.0);
  EXPECT_EQ(f[kClLeft].hi, 12.0);
  EXPECT_EQ(f[kAdvTtc].hi, 4.0);
  EXPECT_EQ(f[kOwnY].hi, 50.0);
  EXPECT_EQ(f[kOwnZ].hi, 40.0);
  EXPECT_EQ(adversaryFeatureSchema(w)[kHeroTtc].hi, 4.0);
}

// Every observation value seen while three drones fly random actions lies inside the schema's
// bounds (GPS noise off: the own-position bounds are the airspace).
TEST(FeatureSchemaTest, ObservationsStayInsideTheBounds) {
  const World w = templateWorld();
  const std::vector<Feature> hero = heroFeatureSchema(w);
  const std::vector<Feature> adv = adversaryFeatureSchema(w);
  Rng rng(17);
  std::array<float, kHeroObsDim> ho;
  std::array<float, kAdversaryObsDim> ao;
  int checked = 0;
  for (int episode = 0; episode < 30; ++episode) {
    SimState s = resetState(w, episode);
    while (s.outcome == EpisodeStatus::kRunning) {
      if (s.flying(w.hero)) {
        buildHeroObservation(w, s, w.hero, ho);
        for (int i = 0; i < kHeroObsDim; ++i) {
          ASSERT_GE(ho[i], hero[i].lo - 1e-4) << hero[i].name << " step " << s.step;
          ASSERT_LE(ho[i], hero[i].hi + 1e-4) << hero[i].name << " step " << s.step;
        }
        ++checked;
      }
      if (s.flying(w.adversary)) {
        buildAdversaryObservation(w, s, w.adversary, w.hero, ao);
        for (int i = 0; i < kAdversaryObsDim; ++i) {
          ASSERT_GE(ao[i], adv[i].lo - 1e-4) << adv[i].name;
          ASSERT_LE(ao[i], adv[i].hi + 1e-4) << adv[i].name;
        }
      }
      const std::vector<int> actions = {static_cast<int>(rng.below(6)),
                                        static_cast<int>(rng.below(6)),
                                        static_cast<int>(rng.below(6))};
      step(w, s, actions);
    }
  }
  EXPECT_GT(checked, 1000);
}

}  // namespace
}  // namespace utm
