#include "policy/set_net_inference.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <span>
#include <stdexcept>
#include <vector>

namespace utm::policy {
namespace {

using Net = IntruderSetNet<float>;

// The fleet policy's widths at a smaller K: own 25, 17 per slot, K 5, embed 64, attention 32,
// trunk {256, 128}, 6 logits (every dense-kernel block shape and tail occurs).
const SetNetShape kShape{25, 17, 5, 64, 32, {256, 128}, 6};

Net randomNet(std::uint64_t seed) {
  Net net = Net::orthogonal(kShape, 1.3, 0.8, seed);
  std::mt19937_64 gen(seed);
  std::normal_distribution<float> normal(0.0f, 0.3f);
  // Non-zero biases everywhere, so a bias dropped by the split attention layer would show.
  const auto randomiseBiases = [&](const Mlp<float>& part, std::span<float> slice) {
    for (int l = 0; l < part.numLayers(); ++l) {
      auto bias = part.biasIn(slice.data(), l);
      for (Eigen::Index i = 0; i < bias.size(); ++i) bias(i) = normal(gen);
    }
  };
  randomiseBiases(net.encoder(), net.encoderIn(net.params()));
  randomiseBiases(net.attentionNet(), net.attentionIn(net.params()));
  randomiseBiases(net.trunk(), net.trunkIn(net.params()));
  return net;
}

struct Batch {
  Eigen::MatrixXf in, mask;
};

// Random features; masks cycle through every pattern, so there are empty, full and gappy sets.
Batch randomBatch(int n, std::uint64_t seed) {
  std::mt19937_64 gen(seed);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  Batch b{Eigen::MatrixXf(kShape.inputDim(), n), Eigen::MatrixXf(kShape.max_intruders, n)};
  for (Eigen::Index i = 0; i < b.in.size(); ++i) b.in.data()[i] = normal(gen);
  for (int j = 0; j < n; ++j) {
    for (int k = 0; k < kShape.max_intruders; ++k) b.mask(k, j) = ((j >> k) & 1) ? 1.0f : 0.0f;
  }
  return b;
}

std::vector<DenseKernel> availableKernels() {
  std::vector<DenseKernel> k{DenseKernel::kPortable};
  if (denseKernelAvailable(DenseKernel::kAvx2)) k.push_back(DenseKernel::kAvx2);
  return k;
}

TEST(SetNetInferenceTest, MatchesForwardBatchToFloatRounding) {
  const Net net = randomNet(4);
  const Batch b = randomBatch(70, 9);
  Net::BatchCache cache;
  const Eigen::MatrixXf expected = net.forwardBatch(b.in, b.mask, cache);
  for (const DenseKernel kernel : availableKernels()) {
    SetNetWorkspace ws;
    Eigen::MatrixXf logits(6, 70), attention(5, 70);
    setNetInfer(net, b.in, b.mask, logits, attention, ws, kernel);
    EXPECT_LT((logits - expected).cwiseAbs().maxCoeff(), 2e-5f) << denseKernelName(kernel);
    EXPECT_LT((attention - net.attention(cache)).cwiseAbs().maxCoeff(), 1e-5f);
    for (int j = 0; j < 70; ++j) {
      const float sum = attention.col(j).sum();
      if (b.mask.col(j).sum() == 0.0f) {
        EXPECT_EQ(sum, 0.0f) << "sample " << j;
      } else {
        EXPECT_NEAR(sum, 1.0f, 1e-5f) << "sample " << j;
      }
      for (int k = 0; k < 5; ++k) {
        if (b.mask(k, j) == 0.0f) EXPECT_EQ(attention(k, j), 0.0f);
      }
    }
  }
}

TEST(SetNetInferenceTest, NeverReadsPaddedSlots) {
  const Net net = randomNet(5);
  Batch b = randomBatch(32, 10);
  SetNetWorkspace ws;
  Eigen::MatrixXf clean(6, 32), dirty(6, 32), att(5, 32);
  setNetInfer(net, b.in, b.mask, clean, att, ws);
  for (int j = 0; j < 32; ++j) {
    for (int k = 0; k < 5; ++k) {
      if (b.mask(k, j) > 0.5f) continue;
      b.in.col(j).segment(25 + 17 * k, 17).setConstant(std::numeric_limits<float>::quiet_NaN());
    }
  }
  setNetInfer(net, b.in, b.mask, dirty, att, ws);
  EXPECT_EQ(dirty, clean);
}

// With the AVX2 kernel every column is computed alone: a sample's output does not depend on the
// batch around it, nor on what the workspace computed before.
TEST(SetNetInferenceTest, AColumnsOutputDoesNotDependOnItsBatch) {
  if (!denseKernelAvailable(DenseKernel::kAvx2)) GTEST_SKIP() << "no AVX2 + FMA";
  const Net net = randomNet(6);
  const Batch b = randomBatch(45, 11);
  SetNetWorkspace ws;
  Eigen::MatrixXf all(6, 45), att(5, 45);
  setNetInfer(net, b.in, b.mask, all, att, ws, DenseKernel::kAvx2);
  for (const int start : {0, 7, 44}) {
    for (const int n : {1, 6}) {
      if (start + n > 45) continue;
      Eigen::MatrixXf part(6, n), part_att(5, n);
      setNetInfer(net, b.in.middleCols(start, n), b.mask.middleCols(start, n), part, part_att, ws,
                  DenseKernel::kAvx2);
      EXPECT_EQ(part, all.middleCols(start, n)) << start << "+" << n;
      EXPECT_EQ(part_att, att.middleCols(start, n));
    }
  }
}

TEST(SetNetInferenceTest, RejectsMismatchedSizes) {
  const Net net = randomNet(7);
  SetNetWorkspace ws;
  const Batch b = randomBatch(3, 12);
  Eigen::MatrixXf logits(6, 3), att(5, 3), bad_logits(5, 3), bad_att(5, 2);
  EXPECT_THROW(setNetInfer(net, b.in.topRows(20), b.mask, logits, att, ws), std::invalid_argument);
  EXPECT_THROW(setNetInfer(net, b.in, b.mask.topRows(4), logits, att, ws), std::invalid_argument);
  EXPECT_THROW(setNetInfer(net, b.in, b.mask, bad_logits, att, ws), std::invalid_argument);
  EXPECT_THROW(setNetInfer(net, b.in, b.mask, logits, bad_att, ws), std::invalid_argument);
  EXPECT_THROW(setNetInfer(Net(), b.in, b.mask, logits, att, ws), std::invalid_argument);
}

}  // namespace
}  // namespace utm::policy
