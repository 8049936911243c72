#include "tools/experiments/decision_recorder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "training/evaluation.h"

namespace utm::experiments {
namespace {

// Records the robust Hero through training::evaluate's hook: one decision per Hero step, the
// episode index set by the caller, the observation of the checkpoint's layout, and the same
// outcomes as the unrecorded evaluation (the recorder flies exactly the checkpoint's policy).
TEST(DecisionRecorderTest, RecordsEveryHeroStepWithoutChangingTheEpisodes) {
  const std::string root = UTM_SOURCE_DIR;
  training::EvalSpec spec;
  spec.scenario_file = root + "/scenarios/stock/robust.pbtxt";
  spec.hero_checkpoint = root + "/policy/hero_robust.ckpt";
  spec.pursuit_lead_s = 0.5;
  spec.episodes = 3;
  const policy::EpisodeStats plain = training::evaluate(spec);

  const policy::Checkpoint ck = policy::loadCheckpoint(spec.hero_checkpoint);
  std::vector<xai::Decision> decisions;
  DecisionRecorder recorder(ck, /*greedy=*/true, decisions);
  spec.hero_controller = &recorder;
  spec.on_episode = [&](int k) { recorder.setEpisode(10 + k); };
  const policy::EpisodeStats recorded = training::evaluate(spec);

  EXPECT_EQ(recorded.goals, plain.goals);
  EXPECT_EQ(recorded.collisions, plain.collisions);
  EXPECT_EQ(recorded.total_steps, plain.total_steps);
  ASSERT_FALSE(decisions.empty());
  EXPECT_EQ(decisions.front().episode, 10);
  EXPECT_EQ(decisions.back().episode, 12);
  EXPECT_EQ(decisions.front().step, 0);
  for (const xai::Decision& d : decisions) {
    ASSERT_EQ(d.obs.size(), decisions.front().obs.size());
    EXPECT_GE(d.action, 0);
    EXPECT_LT(d.action, 6);
    EXPECT_TRUE(std::isnan(d.adversary_distance) || d.adversary_distance >= 0.0);
  }
  EXPECT_EQ(decisions.front().obs.size(), 39u);  // the ego layout of the robust Hero
}

}  // namespace
}  // namespace utm::experiments
