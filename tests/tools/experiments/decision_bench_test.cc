#include "tools/experiments/decision_bench.h"

#include <gtest/gtest.h>

#include <cmath>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "policy/categorical.h"
#include "policy/checkpoint.h"
#include "utm/feature_schema.h"

namespace utm::experiments {
namespace {

DecisionBenchConfig tinyConfig() {
  DecisionBenchConfig c;
  c.trials = 5;
  c.warmup = 1;
  c.batch = 8;
  c.torch = false;
  return c;
}

TEST(DecisionBenchTest, RecordsOneHeroObservationPerFlyingStep) {
  const auto obs = recordHeroObservations("scenarios/stock/scenario1.pbtxt");
  ASSERT_GT(obs.size(), 10u);
  for (const auto& o : obs) EXPECT_EQ(o.size(), static_cast<std::size_t>(kHeroObsDim));
}

// The benchmarked single decision (Actor::greedy on the kernel the benchmark uses) against the
// reference normalise + Mlp::forward, on every recorded observation of both settings.
TEST(DecisionBenchTest, TimedDecisionsMatchTheReferenceForwardOnTheRecordedObservations) {
  for (const char* setting : {"scenario1", "scenario2"}) {
    const auto obs = recordHeroObservations(std::string("scenarios/stock/") + setting + ".pbtxt");
    const policy::Checkpoint ck =
        policy::loadCheckpoint(std::string("policy/paper/hero_") + setting + ".ckpt");
    policy::Actor actor(ck.policy, ck.normalizer);
    policy::Mlp<float>::Workspace ws;
    std::vector<float> norm(kHeroObsDim), want(static_cast<std::size_t>(actor.numActions()));
    for (std::size_t i = 0; i < obs.size(); ++i) {
      ck.normalizer.normalize(obs[i], norm);
      ck.policy.forward(norm, want, ws);
      const std::span<const float> got = actor.logits(obs[i]);
      for (std::size_t k = 0; k < want.size(); ++k) {
        ASSERT_NEAR(got[k], want[k], 1e-5 * (1.0f + std::abs(want[k])))
            << setting << " observation " << i << " logit " << k;
      }
      ASSERT_EQ(actor.greedy(obs[i]), policy::argmax<float>(want)) << setting << " " << i;
    }
  }
}

TEST(DecisionBenchTest, TinyRunGivesPositiveFiniteTimingsAndTheRightCounts) {
  const DecisionBenchResult r = runDecisionBench(tinyConfig());
  EXPECT_FALSE(r.dense_kernel.empty());
  ASSERT_EQ(r.rows.size(), 2u);
  EXPECT_EQ(r.rows[0].key, "scenario1");
  EXPECT_EQ(r.rows[1].key, "scenario2");
  EXPECT_DOUBLE_EQ(r.rows[0].paper_mean_us, 64.0);
  EXPECT_DOUBLE_EQ(r.rows[1].paper_rate_hz, 17951.0);
  for (const DecisionBenchRow& row : r.rows) {
    const xai::Latency& l = row.timing.single;
    EXPECT_EQ(l.trials, 5);
    EXPECT_EQ(l.warmup, 1);
    EXPECT_TRUE(std::isfinite(l.mean_us) && l.mean_us > 0) << row.key;
    EXPECT_TRUE(std::isfinite(l.std_us) && l.std_us >= 0) << row.key;
    EXPECT_GT(l.min_us, 0) << row.key;
    EXPECT_LE(l.min_us, l.mean_us) << row.key;
    EXPECT_NEAR(l.decision_rate_hz, 1e6 / l.mean_us, 1e-6 * l.decision_rate_hz) << row.key;
    EXPECT_TRUE(std::isfinite(row.timing.batch_decisions_per_s) &&
                row.timing.batch_decisions_per_s > 0)
        << row.key;
  }
}

TEST(DecisionBenchTest, RejectsConfigsOutsideTheRanges) {
  const auto obs = recordHeroObservations("scenarios/stock/scenario1.pbtxt");
  const policy::Checkpoint ck = policy::loadCheckpoint("policy/paper/hero_scenario1.ckpt");
  policy::Actor actor(ck.policy, ck.normalizer);
  DecisionBenchConfig few_trials = tinyConfig(), negative_warmup = tinyConfig(),
                      empty_batch = tinyConfig();
  few_trials.trials = 1;
  negative_warmup.warmup = -1;
  empty_batch.batch = 0;
  for (const DecisionBenchConfig& c : {few_trials, negative_warmup, empty_batch}) {
    EXPECT_THROW(timeDecisions(actor, obs, c), std::invalid_argument);
    EXPECT_THROW(runDecisionBench(c), std::invalid_argument);
  }
  EXPECT_THROW(timeDecisions(actor, {}, tinyConfig()), std::invalid_argument);
}

TEST(DecisionBenchTest, TorchAnchorAgreesWithTheActorOrIsSkippedCleanly) {
  const auto obs = recordHeroObservations("scenarios/stock/scenario1.pbtxt");
  const policy::Checkpoint ck = policy::loadCheckpoint("policy/paper/hero_scenario1.ckpt");
  policy::Actor actor(ck.policy, ck.normalizer);
  const TorchAnchorResult missing = runTorchAnchor(actor, obs, 1, 5, "/nonexistent/anchor.py");
  EXPECT_FALSE(missing.available);
  EXPECT_FALSE(missing.note.empty());
  const TorchAnchorResult r = runTorchAnchor(actor, obs, 1, 5, "tools/torch_anchor.py");
  if (!r.available) GTEST_SKIP() << "PyTorch anchor unavailable: " << r.note;
  EXPECT_EQ(r.single.trials, 5);
  EXPECT_GT(r.single.mean_us, 0);
  EXPECT_EQ(r.compared, static_cast<int>(obs.size()));
  EXPECT_EQ(r.agreeing, r.compared);
  EXPECT_LT(r.max_logit_diff, 1e-4);
}

TEST(DecisionBenchTest, NamesTheSettingWhoseCheckpointIsMissing) {
  DecisionBenchConfig c = tinyConfig();
  c.policy_dir = "/nonexistent";
  try {
    runDecisionBench(c);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("scenario1: ", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace utm::experiments
