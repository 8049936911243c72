#include "policy/actor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "policy/categorical.h"
#include "utm/rng.h"

namespace utm::policy {
namespace {

Actor makeActor() {
  auto net = Mlp<float>::orthogonal({5, 16, 8, 6}, std::sqrt(2.0), 1.0, 3);
  Normalizer norm(5);
  utm::Rng rng(4);
  for (int k = 0; k < 50; ++k) {
    std::vector<float> x(5);
    for (float& v : x) v = static_cast<float>(rng.uniform(-5.0, 5.0));
    norm.update(x);
  }
  norm.freeze();
  return Actor(net, norm);
}

TEST(ActorTest, RejectsMismatchedNormalizer) {
  auto net = Mlp<float>::orthogonal({5, 4, 2}, 1.0, 1.0, 1);
  EXPECT_THROW(Actor(net, Normalizer(4)), std::invalid_argument);
}

TEST(ActorTest, GreedyIsArgmaxOfNormalisedForward) {
  Actor actor = makeActor();
  const std::vector<float> raw{1.0f, -2.0f, 3.0f, 0.5f, -4.0f};
  std::vector<float> norm(5), logits(6);
  actor.normalizer().normalize(raw, norm);
  Mlp<float>::Workspace ws;
  actor.policy().forward(norm, logits, ws);
  EXPECT_EQ(actor.greedy(raw), argmax<float>(logits));
  std::vector<float> probs(6);
  actor.probabilities(raw, probs);
  double sum = 0;
  for (float p : probs) sum += p;
  EXPECT_NEAR(sum, 1.0, 1e-6);
}

// Single decisions on every available kernel against the reference (normalise + Mlp::forward)
// on the paper's 36-256-128-6 shape.
TEST(ActorTest, SingleDecisionLogitsAgreeWithMlpForwardOnEveryKernel) {
  auto net = Mlp<float>::orthogonal(paperSizes(36, 6), std::sqrt(2.0), 1.0, 8);
  utm::Rng rng(10);
  for (float& p : net.params()) p += static_cast<float>(rng.uniform(-0.01, 0.01));  // biases too
  Normalizer norm(36);
  for (int k = 0; k < 100; ++k) {
    std::vector<float> x(36);
    for (float& v : x) v = static_cast<float>(rng.uniform(-20.0, 20.0));
    norm.update(x);
  }
  norm.freeze();
  for (const DenseKernel kernel : {DenseKernel::kPortable, DenseKernel::kAvx2}) {
    if (!denseKernelAvailable(kernel)) continue;
    Actor actor(net, norm, kernel);
    EXPECT_EQ(actor.kernel(), kernel);
    Mlp<float>::Workspace ws;
    std::vector<float> raw(36), normalised(36), want(6);
    for (int trial = 0; trial < 200; ++trial) {
      for (float& v : raw) v = static_cast<float>(rng.uniform(-40.0, 40.0));
      norm.normalize(raw, normalised);
      net.forward(normalised, want, ws);
      const std::span<const float> got = actor.logits(raw);
      for (int k = 0; k < 6; ++k) {
        EXPECT_NEAR(got[k], want[k], 1e-5 * (1.0f + std::abs(want[k])))
            << denseKernelName(kernel) << " trial " << trial << " logit " << k;
      }
      EXPECT_EQ(actor.greedy(raw), argmax<float>(want)) << denseKernelName(kernel) << trial;
    }
  }
}

TEST(ActorTest, BatchGreedyMatchesSingleDecisions) {
  Actor actor = makeActor();
  utm::Rng rng(9);
  Eigen::MatrixXf obs(5, 40);
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 5; ++i) obs(i, j) = static_cast<float>(rng.uniform(-6.0, 6.0));
  for (const DenseKernel kernel : {DenseKernel::kPortable, DenseKernel::kAvx2}) {
    if (!denseKernelAvailable(kernel)) continue;
    std::vector<int> batch(40);
    actor.greedyBatch(obs, batch, kernel);
    for (int j = 0; j < 40; ++j) {
      EXPECT_EQ(batch[j], actor.greedy({obs.col(j).data(), 5})) << denseKernelName(kernel) << j;
    }
  }
  std::vector<int> none;
  actor.greedyBatch(obs.leftCols(0), none);  // an empty batch is a no-op
}

TEST(ActorTest, SamplingIsSeededAndFollowsProbabilities) {
  Actor a = makeActor(), b = makeActor();
  const std::vector<float> raw{0.0f, 0.0f, 0.0f, 0.0f, 0.0f};
  utm::Rng ra(5), rb(5);
  std::vector<int> counts(6, 0);
  for (int k = 0; k < 20000; ++k) {
    const int x = a.sample(raw, ra);
    EXPECT_EQ(x, b.sample(raw, rb));
    ++counts[x];
  }
  std::vector<float> probs(6);
  a.probabilities(raw, probs);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(counts[k] / 20000.0, probs[k], 0.015);
}

}  // namespace
}  // namespace utm::policy
