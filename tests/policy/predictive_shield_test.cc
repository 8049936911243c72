#include "policy/predictive_shield.h"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "policy/checkpoint.h"
#include "policy/episode_runner.h"
#include "policy/policy_controller.h"
#include "policy/scripted_controllers.h"
#include "scenarios/loader.h"
#include "scenarios/world_builder.h"

namespace utm::policy {
namespace {

// The file bytes of a shipped checkpoint, as `utm shield --opponent-model` embeds them.
std::string shippedBytes(const std::string& name) {
  return serializeCheckpoint(loadCheckpoint(std::string(UTM_SOURCE_DIR) + "/policy/" + name));
}

World stockWorld(const std::string& name) {
  const std::string file = std::string(UTM_SOURCE_DIR) + "/scenarios/stock/" + name + ".pbtxt";
  return scenario::buildWorld(scenario::loadScenario(file), file);
}

// Flies drone `self` on `policy` through the shield (the policy's own action as `own`).
class Shielded final : public Controller {
 public:
  Shielded(const PredictiveShieldParams& params, Controller& policy)
      : policy_(policy), shield_(params, policy) {}
  int act(const World& world, const SimState& state, int self, Rng& rng) override {
    ++decisions;
    const int own = policy_.act(world, state, self, rng);
    const int flown = shield_.act(world, state, self, own, rng);
    overruled += flown != own ? 1 : 0;
    return flown;
  }
  int decisions = 0;
  int overruled = 0;

 private:
  Controller& policy_;
  PredictiveShield shield_;
};

TEST(PredictiveShieldTest, RejectsParametersOutOfRange) {
  RouteFollower f;
  const auto leads = [&](std::vector<double> l) {
    return PredictiveShield(PredictiveShieldParams{.pursuit_leads_s = std::move(l)}, f);
  };
  EXPECT_THROW(leads({}), std::invalid_argument);
  EXPECT_THROW(leads(std::vector<double>(9, 0.5)), std::invalid_argument);
  EXPECT_THROW(leads({-0.1}), std::invalid_argument);
  EXPECT_THROW(leads({5.5}), std::invalid_argument);
  EXPECT_THROW(leads({std::numeric_limits<double>::quiet_NaN()}), std::invalid_argument);
  EXPECT_THROW(PredictiveShield({.macro_steps = 0}, f), std::invalid_argument);
  EXPECT_THROW(PredictiveShield({.macro_steps = 51}, f), std::invalid_argument);
  EXPECT_THROW(PredictiveShield({.min_fit = -0.1}, f), std::invalid_argument);
  EXPECT_THROW(PredictiveShield({.min_fit = 1.5}, f), std::invalid_argument);
  EXPECT_THROW(PredictiveShield({.fit_window = 0}, f), std::invalid_argument);
  EXPECT_THROW(PredictiveShield({.fit_window = 1001}, f), std::invalid_argument);
  EXPECT_THROW(PredictiveShield({.belief_sharpness = -0.5}, f), std::invalid_argument);
  EXPECT_THROW(PredictiveShield({.belief_sharpness = 20.5}, f), std::invalid_argument);
  EXPECT_THROW(PredictiveShield({.belief_sharpness = std::numeric_limits<double>::quiet_NaN()}, f),
               std::invalid_argument);
  EXPECT_NO_THROW(leads(std::vector<double>(8, 5.0)));
  // Learned models count towards the 8 and must be unshielded Adversary policies.
  const std::string adversary = shippedBytes("adversary_phase2.ckpt");
  const auto learned = [&](std::vector<double> l, std::vector<std::string> ck) {
    return PredictiveShield(
        PredictiveShieldParams{.pursuit_leads_s = std::move(l), .opponent_checkpoints = ck}, f);
  };
  EXPECT_NO_THROW(learned({}, {adversary}));
  EXPECT_THROW(learned(std::vector<double>(8, 0.5), {adversary}), std::invalid_argument);
  EXPECT_THROW(learned({}, {shippedBytes("hero_robust.ckpt")}), std::invalid_argument);
  EXPECT_THROW(learned({}, {"not a checkpoint"}), std::runtime_error);
}

// The paper's learned Adversary catches the route follower in Scenario 1; a shield that carries
// that policy as its one opponent model (no pursuit models) reaches the goal in at least 3 of 4
// episodes, ungated and behind a fit gate the model passes (it predicts every move).
TEST(PredictiveShieldTest, EscapesTheLearnedAdversaryItCarries) {
  const World w = stockWorld("scenario1");
  const std::string bytes = shippedBytes("adversary_phase2.ckpt");
  PolicyController adversary(parseCheckpoint(bytes), true);
  RouteFollower follower;
  for (const double min_fit : {0.0, 1.0}) {
    int base_goals = 0;
    int shielded_goals = 0;
    const int episodes = 4;
    for (int k = 0; k < episodes; ++k) {
      std::vector<Controller*> c(w.size(), &follower);
      c[w.adversary] = &adversary;
      base_goals += runEpisode(w, c, 60 + k).outcome == EpisodeStatus::kGoalReached ? 1 : 0;
      Shielded hero({.pursuit_leads_s = {}, .opponent_checkpoints = {bytes}, .min_fit = min_fit},
                    follower);
      c[w.hero] = &hero;
      shielded_goals += runEpisode(w, c, 60 + k).outcome == EpisodeStatus::kGoalReached ? 1 : 0;
      EXPECT_GT(hero.overruled, 0) << "min_fit " << min_fit;
    }
    EXPECT_EQ(base_goals, 0);
    EXPECT_GE(4 * shielded_goals, 3 * episodes) << "min_fit " << min_fit << ": " << shielded_goals;
  }
}

// Without an Adversary the shield never searches: the drone flies its policy action for action.
TEST(PredictiveShieldTest, PassesThePolicyThroughWithoutAnAdversary) {
  const World w = stockWorld("phase1");
  ASSERT_LT(w.adversary, 0);
  RouteFollower follower;
  Shielded hero({}, follower);
  std::vector<Controller*> c(w.size(), &follower);
  c[w.hero] = &hero;
  const EpisodeSummary shielded = runEpisode(w, c, 5);
  const EpisodeSummary plain = runEpisode(w, std::vector<Controller*>(w.size(), &follower), 5);
  EXPECT_GT(hero.decisions, 0);
  EXPECT_EQ(hero.overruled, 0);
  EXPECT_EQ(shielded.outcome, plain.outcome);
  EXPECT_EQ(shielded.steps, plain.steps);
}

// In the paper's Scenario 1 the route follower collides with every pursuer; shielded by the
// pursuit models it reaches the goal in at least 3 of 4 episodes, against a pursuit lead it
// models (0.5 s), one it does not (0.75 s), and the modelled one with the fit gate on (the
// pursuit fits its model); the Friend flying the same policy is not shielded.
TEST(PredictiveShieldTest, EscapesPursuersItModelsAndOneItDoesNot) {
  const World w = stockWorld("scenario1");
  ASSERT_GE(w.adversary, 0);
  RouteFollower follower;
  // (lead of the real pursuit, the shield's settings): ungated, ungated with a belief over the
  // models, gated.
  const PredictiveShieldParams ungated, belief{.belief_sharpness = 2.0}, gated{.min_fit = 0.8};
  for (const auto& [lead, params] :
       {std::pair{0.5, ungated}, {0.75, ungated}, {0.75, belief}, {0.5, gated}}) {
    PursuitInterceptor pursuit(lead);
    int base_goals = 0;
    int shielded_goals = 0;
    const int episodes = 8;
    for (int k = 0; k < episodes; ++k) {
      std::vector<Controller*> c(w.size(), &follower);
      c[w.adversary] = &pursuit;
      base_goals += runEpisode(w, c, 40 + k).outcome == EpisodeStatus::kGoalReached ? 1 : 0;
      Shielded hero(params, follower);
      Shielded friend_flyer({}, follower);
      c[w.hero] = &hero;
      c[w.friend_] = &friend_flyer;
      shielded_goals += runEpisode(w, c, 40 + k).outcome == EpisodeStatus::kGoalReached ? 1 : 0;
      EXPECT_GT(hero.overruled, 0) << "lead " << lead;
      EXPECT_EQ(friend_flyer.overruled, 0) << "lead " << lead;
    }
    EXPECT_EQ(base_goals, 0) << "lead " << lead;
    EXPECT_GE(4 * shielded_goals, 3 * episodes) << "lead " << lead << ": " << shielded_goals;
  }
}

// An Adversary no model explains (it flies one fixed action) never passes the fit gate, so the
// gated shield flies its policy action for action; the ungated one overrules it.
TEST(PredictiveShieldTest, DefersToThePolicyWhereNoModelFits) {
  const World w = stockWorld("scenario1");
  class Fixed final : public Controller {
   public:
    int act(const World&, const SimState&, int, Rng&) override { return 4; }
  } fixed;
  RouteFollower follower;
  std::vector<Controller*> c(w.size(), &follower);
  c[w.adversary] = &fixed;
  const EpisodeSummary plain = runEpisode(w, c, 9);
  Shielded gated({.min_fit = 0.5}, follower);
  c[w.hero] = &gated;
  const EpisodeSummary flown = runEpisode(w, c, 9);
  EXPECT_GT(gated.decisions, 0);
  EXPECT_EQ(gated.overruled, 0);
  EXPECT_EQ(flown.steps, plain.steps);
  EXPECT_EQ(flown.hero_flown, plain.hero_flown);
}

}  // namespace
}  // namespace utm::policy
