#include "utm/ego_observation.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <set>
#include <vector>

#include "tests/utm/test_worlds.h"
#include "utm/observation.h"
#include "utm/observation_layout.h"
#include "utm/step.h"

namespace utm {
namespace {

using testing::adversaryAgent;
using testing::indexRoles;
using testing::rebuildClearance;
using testing::straightRouteAgent;

// The template encounter rotated by `angle` about the vertical through the origin and moved by
// `shift`, in an airspace so large that every LiDAR ray is capped (so boundaries do not break
// the symmetry).
World movedTemplate(double angle, const Vec3& shift) {
  const Eigen::AngleAxisd rot(angle, Vec3::UnitZ());
  const auto T = [&](const Vec3& p) { return Vec3(rot * p + shift); };
  World w;
  w.name = "moved";
  w.airspace = Aabb{Vec3(-1000, -1000, 0), Vec3(1000, 1000, 300)};
  w.agents.push_back(straightRouteAgent("hero", Role::kHero, T({0, 0, 0}), T({20.3, 20.3, 0})));
  w.agents.push_back(straightRouteAgent("friend", Role::kFriend, T({0, 3, 0}), T({20.3, 23.3, 0})));
  w.agents.push_back(adversaryAgent("adversary", T({20, 0, 10})));
  w.rules.target_zone = T({10, 10, 10});
  indexRoles(w);
  rebuildClearance(w);
  return w;
}

std::vector<float> egoHero(const World& w, const SimState& s) {
  std::vector<float> obs(kEgoHeroObsDim);
  buildEgoHeroObservation(w, s, w.hero, w.adversary, w.friend_, obs);
  return obs;
}

std::vector<float> egoAdversary(const World& w, const SimState& s) {
  std::vector<float> obs(kEgoAdversaryObsDim);
  buildEgoAdversaryObservation(w, s, w.adversary, w.hero, obs);
  return obs;
}

TEST(EgoObservationTest, RotatedAndMovedEncounterGivesTheSameObservations) {
  const World a = movedTemplate(0.0, Vec3::Zero());
  const World b = movedTemplate(1.1, Vec3(-300, 170, 0));
  SimState sa = resetState(a, 5);
  SimState sb = resetState(b, 5);
  // The same ego actions in both (actions are relative to each drone's own frame).
  const std::vector<std::vector<int>> plan = {{0, 0, 1}, {0, 1, 0}, {1, 3, 2}, {4, 1, 5}};
  for (int k = 0; k < 30; ++k) {
    const std::vector<float> ha = egoHero(a, sa), hb = egoHero(b, sb);
    const std::vector<float> aa = egoAdversary(a, sa), ab = egoAdversary(b, sb);
    for (int f = 0; f < kEgoHeroObsDim; ++f)
      EXPECT_NEAR(ha[f], hb[f], 1e-3) << "step " << k << " f " << f;
    for (int f = 0; f < kEgoAdversaryObsDim; ++f) EXPECT_NEAR(aa[f], ab[f], 1e-3) << "step " << k;
    const std::vector<int>& act = plan[k % plan.size()];
    step(a, sa, act);
    step(b, sb, act);
    if (sa.outcome != EpisodeStatus::kRunning) break;
  }
  EXPECT_GT(sa.step, 5);
}

TEST(EgoObservationTest, PaperLayoutIsNotInvariantButEgoHasNoAbsolutePosition) {
  const World a = movedTemplate(0.0, Vec3::Zero());
  const World b = movedTemplate(0.0, Vec3(50, 0, 0));
  const SimState sa = resetState(a, 1), sb = resetState(b, 1);
  std::vector<float> pa(kHeroObsDim), pb(kHeroObsDim);
  buildHeroObservation(a, sa, a.hero, pa);
  buildHeroObservation(b, sb, b.hero, pb);
  EXPECT_NE(pa[kOwnX], pb[kOwnX]);  // the paper's layout carries the world position
  const std::vector<float> ea = egoHero(a, sa), eb = egoHero(b, sb);
  for (int f = 0; f < kEgoHeroObsDim; ++f) EXPECT_NEAR(ea[f], eb[f], 1e-4) << f;
}

TEST(EgoObservationTest, SchemaMatchesTheVectorAndNamesAreUnique) {
  const World w = movedTemplate(0.0, Vec3::Zero());
  const auto hero = egoHeroFeatureSchema(w);
  const auto adv = egoAdversaryFeatureSchema(w);
  ASSERT_EQ(static_cast<int>(hero.size()), kEgoHeroObsDim);
  ASSERT_EQ(static_cast<int>(adv.size()), kEgoAdversaryObsDim);
  std::set<std::string> names;
  for (const Feature& f : hero) EXPECT_TRUE(names.insert(f.name).second) << f.name;
  EXPECT_EQ(hero[kEgoTimeToGo].name, "time_to_go");
  EXPECT_EQ(hero[kEgoAdvRelF].name, "adv_rel_fwd");
  EXPECT_EQ(adv[kEgoAHeroDistance].name, "hero_distance");
  EXPECT_EQ(heroObsDim(ObservationLayout::kEgo), kEgoHeroObsDim);
  EXPECT_EQ(heroObsDim(ObservationLayout::kPaper), kHeroObsDim);
  EXPECT_EQ(parseLayout("ego"), ObservationLayout::kEgo);
  EXPECT_FALSE(parseLayout("egocentric").has_value());
}

TEST(EgoObservationTest, TimeToGoCountsDownAndDropoutsHideTheIntruder) {
  World w = movedTemplate(0.0, Vec3::Zero());
  SimState s = resetState(w, 3);
  EXPECT_FLOAT_EQ(egoHero(w, s)[kEgoTimeToGo], w.sim.max_steps * w.sim.dt);
  step(w, s, std::vector<int>{0, 0, 1});
  EXPECT_NEAR(egoHero(w, s)[kEgoTimeToGo], (w.sim.max_steps - 1) * w.sim.dt, 1e-5);
  EXPECT_EQ(egoHero(w, s)[kEgoAdvVisible], 1.0f);
  w.sensors.camera_dropout = 0.5;
  int seen = 0;
  for (int k = 0; k < 200; ++k) {
    s.step = k;
    seen += egoHero(w, s)[kEgoAdvVisible] > 0.5f ? 1 : 0;
  }
  EXPECT_GT(seen, 60);
  EXPECT_LT(seen, 140);
}

}  // namespace
}  // namespace utm
