#include "training/clairvoyant_distillation.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "policy/checkpoint.h"

namespace utm::training {
namespace {

const std::string kSrc = UTM_SOURCE_DIR;

std::vector<float> weights(const policy::Mlp<float>& net) {
  const auto p = net.params();
  return {p.begin(), p.end()};
}

DistillSpec smallSpec() {
  DistillSpec spec;
  spec.scenario_file = kSrc + "/scenarios/stock/robust.pbtxt";
  spec.hero_checkpoint = kSrc + "/policy/hero_robust.ckpt";
  spec.pursuit_leads = {0.0};
  spec.adversaries = {kSrc + "/policy/robust/adversary_r1.ckpt"};
  spec.iterations = 2;
  spec.episodes = 2;
  spec.epochs = 2;
  spec.seed = 5;
  return spec;
}

// A small version of the shipped process: labels are recorded in every iteration and kept,
// the fit changes the network, and the same seed gives the same network.
TEST(ClairvoyantDistillationTest, LabelsFitsAndIsDeterministic) {
  int calls = 0;
  const DistillResult a = distillClairvoyant(smallSpec(), [&](int i, const DistillIteration& f) {
    EXPECT_EQ(i, calls++);
    EXPECT_GT(f.decisions, 20);
    EXPECT_LE(f.relabelled, f.decisions);
    EXPECT_GT(f.accuracy, 0.5);
  });
  EXPECT_EQ(calls, 2);
  ASSERT_EQ(a.iterations.size(), 2u);
  EXPECT_EQ(a.checkpoint.provenance.phase, "distill");
  EXPECT_EQ(a.checkpoint.role, policy::PolicyRole::kHero);

  const policy::Checkpoint start = policy::loadCheckpoint(smallSpec().hero_checkpoint);
  EXPECT_NE(weights(a.checkpoint.policy), weights(start.policy));
  EXPECT_EQ(weights(a.checkpoint.value), weights(start.value));

  const DistillResult b = distillClairvoyant(smallSpec());
  EXPECT_EQ(weights(a.checkpoint.policy), weights(b.checkpoint.policy));
  EXPECT_EQ(a.iterations[1].relabelled, b.iterations[1].relabelled);
}

TEST(ClairvoyantDistillationTest, RejectsAnAdversaryCheckpointAndBadSettings) {
  DistillSpec spec = smallSpec();
  spec.hero_checkpoint = kSrc + "/policy/robust/adversary_r1.ckpt";
  EXPECT_THROW(distillClairvoyant(spec), std::invalid_argument);
  spec = smallSpec();
  spec.iterations = 0;
  EXPECT_THROW(distillClairvoyant(spec), std::invalid_argument);
  spec = smallSpec();
  spec.pursuit_leads.clear();
  spec.adversaries.clear();
  EXPECT_THROW(distillClairvoyant(spec), std::invalid_argument);
}

}  // namespace
}  // namespace utm::training
