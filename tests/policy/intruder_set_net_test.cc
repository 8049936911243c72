#include "policy/intruder_set_net.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace utm::policy {
namespace {

using NetD = IntruderSetNet<double>;
using MatD = NetD::Matrix;

// own 5, intruder 4, K 3, embed 6, attention 5, trunk {7}, 3 outputs.
SetNetShape smallShape() { return {5, 4, 3, 6, 5, {7}, 3}; }

NetD smallNet(std::uint64_t seed = 7) {
  NetD net = NetD::orthogonal(smallShape(), 1.3, 0.8, seed);
  // Non-zero biases so their gradients are exercised.
  std::mt19937_64 gen(seed);
  std::normal_distribution<double> normal(0.0, 0.3);
  const auto randomiseBiases = [&](const Mlp<double>& part, std::span<double> slice) {
    for (int l = 0; l < part.numLayers(); ++l) {
      auto b = part.biasIn(slice.data(), l);
      for (Eigen::Index i = 0; i < b.size(); ++i) b(i) = normal(gen);
    }
  };
  randomiseBiases(net.encoder(), net.encoderIn(net.params()));
  randomiseBiases(net.attentionNet(), net.attentionIn(net.params()));
  randomiseBiases(net.trunk(), net.trunkIn(net.params()));
  return net;
}

MatD randomInput(int rows, int cols, std::uint64_t seed) {
  std::mt19937_64 gen(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  MatD m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = normal(gen);
  return m;
}

// Four samples: all valid; slot 1 padded; only slot 2 valid; no valid slot.
MatD smallMask() {
  MatD mask(3, 4);
  mask << 1, 1, 0, 0,  //
      1, 0, 0, 0,      //
      1, 1, 1, 0;
  return mask;
}

// Loss = sum(w .* out) for a fixed w.
double loss(const NetD& net, const MatD& in, const MatD& mask, const MatD& w) {
  NetD::BatchCache cache;
  return net.forwardBatch(in, mask, cache).cwiseProduct(w).sum();
}

TEST(IntruderSetNetTest, ShapeAndValidation) {
  const NetD net(smallShape());
  EXPECT_EQ(net.inputDim(), 5 + 3 * 4);
  EXPECT_EQ(net.outputDim(), 3);
  EXPECT_EQ(net.numParams(),
            net.encoder().numParams() + net.attentionNet().numParams() + net.trunk().numParams());
  EXPECT_EQ(net.encoder().sizes(), (std::vector<int>{4, 6, 6}));
  EXPECT_EQ(net.attentionNet().sizes(), (std::vector<int>{11, 5, 1}));
  EXPECT_EQ(net.trunk().sizes(), (std::vector<int>{11, 7, 3}));
  SetNetShape bad = smallShape();
  bad.max_intruders = 0;
  EXPECT_THROW(NetD{bad}, std::invalid_argument);
  bad = smallShape();
  bad.trunk = {7, 0};
  EXPECT_THROW(NetD{bad}, std::invalid_argument);
  NetD::BatchCache cache;
  EXPECT_THROW(net.forwardBatch(MatD::Zero(16, 2), MatD::Ones(3, 2), cache), std::invalid_argument);
  EXPECT_THROW(net.forwardBatch(MatD::Zero(17, 2), MatD::Ones(3, 1), cache), std::invalid_argument);
}

TEST(IntruderSetNetTest, ParamsAreTheViewsMemory) {
  NetD net(smallShape());
  net.params()[0] = 2.5;  // encoder layer 0 weight (0, 0)
  EXPECT_EQ(net.encoder().weight(0)(0, 0), 2.5);
  net.trunkIn(net.params()).back() = 0.0;  // padding
  const NetD copy = net;                   // deep copy, rebound views
  net.params()[0] = 1.0;
  EXPECT_EQ(copy.encoder().weight(0)(0, 0), 2.5);
  EXPECT_EQ(copy.encoder().params().data(), copy.params().data());
  NetD moved = std::move(net);
  EXPECT_EQ(moved.encoder().weight(0)(0, 0), 1.0);
  EXPECT_EQ(moved.encoder().params().data(), moved.params().data());
}

TEST(IntruderSetNetTest, FiniteDifferenceGradients) {
  const NetD net = smallNet();
  const MatD in = randomInput(net.inputDim(), 4, 11);
  const MatD mask = smallMask();
  const MatD w = randomInput(3, 4, 12);

  NetD::BatchCache cache;
  net.forwardBatch(in, mask, cache);
  std::vector<double> grad(net.numParams(), 0.0);
  MatD grad_in;
  net.backward(cache, w, grad, &grad_in);

  const double h = 1e-6;
  NetD probe = net;
  for (std::size_t i = 0; i < net.numParams(); ++i) {
    const double x = probe.params()[i];
    probe.params()[i] = x + h;
    const double up = loss(probe, in, mask, w);
    probe.params()[i] = x - h;
    const double down = loss(probe, in, mask, w);
    probe.params()[i] = x;
    EXPECT_NEAR(grad[i], (up - down) / (2 * h), 1e-6) << "param " << i;
  }
  for (Eigen::Index i = 0; i < in.size(); ++i) {
    MatD p = in;
    p.data()[i] += h;
    const double up = loss(net, p, mask, w);
    p.data()[i] -= 2 * h;
    const double down = loss(net, p, mask, w);
    EXPECT_NEAR(grad_in.data()[i], (up - down) / (2 * h), 1e-6) << "input " << i;
  }
  // backward ADDS into grad.
  std::vector<double> twice = grad;
  net.forwardBatch(in, mask, cache);
  net.backward(cache, w, twice);
  for (std::size_t i = 0; i < grad.size(); ++i) EXPECT_NEAR(twice[i], 2 * grad[i], 1e-12);
}

TEST(IntruderSetNetTest, PermutingValidSlotsPermutesAttentionOnly) {
  const NetD net = smallNet();
  MatD in = randomInput(net.inputDim(), 1, 21);
  MatD mask(3, 1);
  mask << 1, 0, 1;
  NetD::BatchCache cache;
  const MatD out = net.forwardBatch(in, mask, cache);
  const MatD att = net.attention(cache);

  // Permutation slot 0 -> 1, 1 -> 2, 2 -> 0 of features and mask.
  const int perm[3] = {1, 2, 0};
  MatD pin = in;
  MatD pmask(3, 1);
  for (int k = 0; k < 3; ++k) {
    pin.block(5 + perm[k] * 4, 0, 4, 1) = in.block(5 + k * 4, 0, 4, 1);
    pmask(perm[k], 0) = mask(k, 0);
  }
  const MatD pout = net.forwardBatch(pin, pmask, cache);
  EXPECT_LT((pout - out).cwiseAbs().maxCoeff(), 1e-6);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(net.attention(cache)(perm[k], 0), att(k, 0), 1e-12);
}

TEST(IntruderSetNetTest, PaddedSlotsAreIgnored) {
  const NetD net = smallNet();
  const MatD mask = smallMask();
  const MatD in = randomInput(net.inputDim(), 4, 31);
  NetD::BatchCache cache;
  const MatD out = net.forwardBatch(in, mask, cache);
  const MatD att = net.attention(cache);
  for (int b = 0; b < 4; ++b) {
    double sum = 0;
    for (int k = 0; k < 3; ++k) {
      if (mask(k, b) == 0) {
        EXPECT_EQ(att(k, b), 0.0);
      }
      sum += att(k, b);
    }
    EXPECT_NEAR(sum, mask.col(b).sum() > 0 ? 1.0 : 0.0, 1e-12) << "sample " << b;
  }

  MatD changed = in;
  for (int b = 0; b < 4; ++b) {
    for (int k = 0; k < 3; ++k) {
      if (mask(k, b) == 0) changed.block(5 + k * 4, b, 4, 1).setConstant(b == 3 ? NAN : 1e3);
    }
  }
  EXPECT_EQ(net.forwardBatch(changed, mask, cache), out);

  std::vector<double> grad(net.numParams(), 0.0);
  MatD grad_in;
  net.backward(cache, MatD::Ones(3, 4), grad, &grad_in);
  for (int b = 0; b < 4; ++b) {
    for (int k = 0; k < 3; ++k) {
      if (mask(k, b) == 0) {
        EXPECT_TRUE((grad_in.block(5 + k * 4, b, 4, 1).array() == 0.0).all()) << b << "," << k;
      }
    }
  }
}

TEST(IntruderSetNetTest, BatchEqualsSingleSamples) {
  const NetD net = smallNet();
  const MatD mask = smallMask();
  const MatD in = randomInput(net.inputDim(), 4, 41);
  NetD::BatchCache batch_cache;
  const MatD out = net.forwardBatch(in, mask, batch_cache);
  NetD::BatchCache one;
  for (int b = 0; b < 4; ++b) {
    const MatD single = net.forwardBatch(in.col(b), mask.col(b), one);
    EXPECT_LT((single - out.col(b)).cwiseAbs().maxCoeff(), 1e-12) << "sample " << b;
    EXPECT_LT((net.attention(one) - net.attention(batch_cache).col(b)).cwiseAbs().maxCoeff(),
              1e-12);
  }
}

TEST(IntruderSetNetTest, OrthogonalIsDeterministicAndScalarIndependent) {
  const SetNetShape shape{20, 15, 8, 64, 32, {256, 128}, 6};
  const auto a = IntruderSetNet<float>::orthogonal(shape, std::sqrt(2.0), 0.01, 5);
  const auto b = IntruderSetNet<float>::orthogonal(shape, std::sqrt(2.0), 0.01, 5);
  const auto c = IntruderSetNet<float>::orthogonal(shape, std::sqrt(2.0), 0.01, 6);
  EXPECT_TRUE(std::equal(a.params().begin(), a.params().end(), b.params().begin()));
  EXPECT_FALSE(std::equal(a.params().begin(), a.params().end(), c.params().begin()));
  // Output gain only on the trunk's last layer.
  const auto& last = a.trunk().weight(a.trunk().numLayers() - 1);
  EXPECT_NEAR(last.rowwise().norm().maxCoeff(), 0.01, 1e-5);
  EXPECT_NEAR(a.encoder().weight(1).rowwise().norm().maxCoeff(), std::sqrt(2.0), 1e-4);

  const auto d = IntruderSetNet<double>::orthogonal(shape, std::sqrt(2.0), 0.01, 5);
  for (std::size_t i = 0; i < a.numParams(); ++i) {
    ASSERT_EQ(a.params()[i], static_cast<float>(d.params()[i])) << i;
  }
  const Eigen::MatrixXd in = randomInput(shape.inputDim(), 9, 51);
  Eigen::MatrixXd mask = (randomInput(8, 9, 52).array() > 0.0).cast<double>();
  mask.col(0).setZero();
  IntruderSetNet<float>::BatchCache fc;
  IntruderSetNet<double>::BatchCache dc;
  const Eigen::MatrixXf fout = a.forwardBatch(in.cast<float>(), mask.cast<float>(), fc);
  const Eigen::MatrixXd dout = d.forwardBatch(in, mask, dc);
  EXPECT_LT((fout.cast<double>() - dout).cwiseAbs().maxCoeff(), 1e-4);
  const IntruderSetNet<double> cast = a.cast<double>();
  EXPECT_TRUE(std::equal(cast.params().begin(), cast.params().end(), d.params().begin(),
                         [](double x, double y) { return static_cast<float>(y) == x; }));
}

}  // namespace
}  // namespace utm::policy
