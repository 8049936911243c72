#include "policy/policy_controller.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "policy/checkpoint.h"
#include "policy/controller_factory.h"
#include "policy/evasion_shield.h"
#include "scenarios/loader.h"
#include "scenarios/world_builder.h"
#include "utm/step.h"

namespace utm::policy {
namespace {

// A shielded checkpoint flies shieldedAction of its own logits: over a whole Scenario 1 episode
// flown by the unshielded Hero, every decision of the shielded controller is the shield's, and
// the shield (slack 0, about the reference evader) overrules the policy somewhere.
TEST(PolicyControllerTest, FliesTheCheckpointsShield) {
  const std::string dir = std::string(UTM_SOURCE_DIR);
  const std::string file = dir + "/scenarios/stock/scenario1.pbtxt";
  const scenario::Scenario sc = scenario::loadScenario(file);
  const World w = scenario::buildWorld(sc, file);
  const auto controllers = makeControllers(sc, w);
  Checkpoint plain = loadCheckpoint(dir + "/policy/hero_robust.ckpt");
  ASSERT_FALSE(plain.shield.has_value());
  Checkpoint shielded = plain;
  shielded.shield = EvasionShieldParams{.slack = 0.0};
  PolicyController hero(plain, true);  // as the file's Hero
  PolicyController guarded(shielded, true);
  Actor actor(plain.policy, plain.normalizer);
  SimState s = resetState(w, 3);
  Rng rng(1);
  std::vector<float> obs;
  std::vector<int> actions(w.size());
  int overruled = 0;
  while (s.outcome == EpisodeStatus::kRunning) {
    for (int i = 0; i < w.size(); ++i) {
      if (!s.flying(i)) continue;
      actions[i] = controllers[i]->act(w, s, i, rng);
      if (i != w.hero) continue;
      hero.observe(w, s, i, obs);
      const int want = shieldedAction(w, s, i, actor.logits(obs), *shielded.shield, true, rng);
      EXPECT_EQ(guarded.act(w, s, i, rng), want) << "step " << s.step;
      overruled += want != actions[i];
    }
    step(w, s, actions);
  }
  EXPECT_GT(overruled, 0);
}

}  // namespace
}  // namespace utm::policy
