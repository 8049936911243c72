#include "policy/fleet_actor.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace utm::policy {
namespace {

// own 4 + 3 slots x 2, 5 actions.
const SetNetShape kShape{4, 2, 3, 8, 6, {16}, 5};

Normalizer fittedNormalizer() {
  Normalizer n(kShape.inputDim());
  for (int k = 0; k < 4; ++k) {
    std::vector<float> x(kShape.inputDim());
    for (int i = 0; i < kShape.inputDim(); ++i) x[i] = static_cast<float>((k + 1) * (i % 3)) - 1;
    n.update(x);
  }
  n.freeze();
  return n;
}

TEST(FleetActorTest, NormalisesThenRunsTheSetNetwork) {
  const auto net = IntruderSetNet<float>::orthogonal(kShape, 1.4, 1.0, 8);
  const Normalizer norm = fittedNormalizer();
  FleetActor actor(net, norm);
  EXPECT_EQ(actor.obsDim(), 10);
  EXPECT_EQ(actor.maxIntruders(), 3);
  EXPECT_EQ(actor.numActions(), 5);

  const Eigen::MatrixXf raw = 3.0f * Eigen::MatrixXf::Random(10, 6);
  Eigen::MatrixXf mask(3, 6);
  mask << 1, 0, 1, 0, 1, 1,  //
      1, 0, 0, 1, 0, 1,      //
      0, 0, 1, 0, 1, 1;
  Eigen::MatrixXf logits;
  actor.logitsBatch(raw, mask, logits);
  ASSERT_EQ(logits.rows(), 5);
  ASSERT_EQ(logits.cols(), 6);

  // Reference: normalise column by column, then the network itself.
  Eigen::MatrixXf normalized(10, 6);
  for (int j = 0; j < 6; ++j) {
    norm.normalize({raw.col(j).data(), 10}, {normalized.col(j).data(), 10});
  }
  IntruderSetNet<float>::BatchCache cache;
  const Eigen::MatrixXf expected = net.forwardBatch(normalized, mask, cache);
  EXPECT_LT((logits - expected).cwiseAbs().maxCoeff(), 1e-5f);
  EXPECT_LT((actor.attention() - net.attention(cache)).cwiseAbs().maxCoeff(), 1e-6f);
  EXPECT_EQ(actor.attention()(0, 1) + actor.attention()(1, 1) + actor.attention()(2, 1), 0.0f);

  std::vector<int> actions(6);
  actor.greedyBatch(raw, mask, actions);
  for (int j = 0; j < 6; ++j) {
    Eigen::Index best = 0;
    logits.col(j).maxCoeff(&best);
    EXPECT_EQ(actions[j], best) << "drone " << j;
  }
  // Batch of one = the same decision.
  std::vector<int> one(1);
  actor.greedyBatch(raw.col(4), mask.col(4), one);
  EXPECT_EQ(one[0], actions[4]);
}

TEST(FleetActorTest, GivesIdenticalOutputsAtAnyThreadCount) {
  const auto net = IntruderSetNet<float>::orthogonal(kShape, 1.4, 1.0, 3);
  const Normalizer norm = fittedNormalizer();
  // Several chunks, the last one short, and a mix of full, partial and empty masks.
  const int n = 3 * FleetActor::kChunk + 17;
  const Eigen::MatrixXf raw = 3.0f * Eigen::MatrixXf::Random(10, n);
  Eigen::MatrixXf mask(3, n);
  for (int j = 0; j < n; ++j) {
    for (int k = 0; k < 3; ++k) mask(k, j) = ((j >> k) & 1) != 0 ? 1.0f : 0.0f;
  }
  FleetActor one(net, norm);
  Eigen::MatrixXf reference;
  one.logitsBatch(raw, mask, reference);
  const Eigen::MatrixXf reference_attention = one.attention();
  for (const int threads : {2, 3, 8}) {
    FleetActor actor(net, norm);
    actor.setThreads(threads);
    EXPECT_EQ(actor.threads(), threads);
    Eigen::MatrixXf logits;
    actor.logitsBatch(raw, mask, logits);
    EXPECT_EQ(logits, reference) << threads << " threads";
    EXPECT_EQ(Eigen::MatrixXf(actor.attention()), reference_attention) << threads << " threads";
  }
  EXPECT_THROW(one.setThreads(0), std::invalid_argument);
}

TEST(FleetActorTest, RejectsMismatchedSizes) {
  const auto net = IntruderSetNet<float>::orthogonal(kShape, 1.4, 1.0, 8);
  EXPECT_THROW(FleetActor(net, Normalizer(9)), std::invalid_argument);
  EXPECT_THROW(FleetActor(IntruderSetNet<float>(), Normalizer(9)), std::invalid_argument);
  FleetActor actor(net, Normalizer(10));
  std::vector<int> actions(2);
  EXPECT_THROW(actor.greedyBatch(Eigen::MatrixXf::Zero(9, 2), Eigen::MatrixXf::Ones(3, 2), actions),
               std::invalid_argument);
  EXPECT_THROW(
      actor.greedyBatch(Eigen::MatrixXf::Zero(10, 2), Eigen::MatrixXf::Ones(2, 2), actions),
      std::invalid_argument);
  std::vector<int> wrong(3);
  EXPECT_THROW(actor.greedyBatch(Eigen::MatrixXf::Zero(10, 2), Eigen::MatrixXf::Ones(3, 2), wrong),
               std::invalid_argument);
}

}  // namespace
}  // namespace utm::policy
