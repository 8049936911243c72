#include "policy/mlp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace utm::policy {
namespace {

using MlpD = Mlp<double>;

Eigen::MatrixXd randomMatrix(int rows, int cols, std::uint64_t seed) {
  std::mt19937_64 gen(seed);
  Eigen::MatrixXd m(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) m(i, j) = static_cast<double>(gen() >> 11) * 0x1.0p-53 * 2 - 1;
  return m;
}

// Network with non-trivial biases (orthogonal init leaves them at zero).
MlpD randomNet(std::vector<int> sizes, std::uint64_t seed, double output_gain) {
  MlpD net = MlpD::orthogonal(sizes, std::sqrt(2.0), output_gain, seed);
  for (int l = 0; l < net.numLayers(); ++l) {
    net.bias(l) = 0.3 * randomMatrix(net.sizes()[l + 1], 1, seed + 10 + l);
  }
  return net;
}

// L = sum(C .* f(X)).
double weightedOutput(const MlpD& net, const Eigen::MatrixXd& x, const Eigen::MatrixXd& c) {
  MlpD::BatchCache cache;
  return (net.forwardBatch(x, cache).array() * c.array()).sum();
}

TEST(MlpTest, RejectsBadSizes) {
  EXPECT_THROW(Mlp<float>({4}), std::invalid_argument);
  EXPECT_THROW(Mlp<float>({4, 0, 2}), std::invalid_argument);
  EXPECT_THROW(Mlp<float>::orthogonal({4, 3}, 0.0, 1.0, 1), std::invalid_argument);
}

TEST(MlpTest, LayoutIsAlignedAndShaped) {
  Mlp<float> net({36, 256, 128, 6});
  EXPECT_EQ(net.numLayers(), 3);
  EXPECT_EQ(net.inputDim(), 36);
  EXPECT_EQ(net.outputDim(), 6);
  EXPECT_GE(net.numParams(), std::size_t{36 * 256 + 256 + 256 * 128 + 128 + 128 * 6 + 6});
  for (int l = 0; l < 3; ++l) {
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(net.weight(l).data()) % 16, 0u);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(net.bias(l).data()) % 16, 0u);
    EXPECT_EQ(net.weight(l).rows(), net.sizes()[l + 1]);
    EXPECT_EQ(net.weight(l).cols(), net.sizes()[l]);
  }
}

TEST(MlpTest, OrthogonalInitHasGainAndIsSeeded) {
  auto net = MlpD::orthogonal({36, 256, 128, 6}, std::sqrt(2.0), 0.01, 7);
  // 256x36: orthonormal columns scaled by sqrt(2).
  const Eigen::MatrixXd w0 = net.weight(0);
  EXPECT_TRUE((w0.transpose() * w0).isApprox(2.0 * Eigen::MatrixXd::Identity(36, 36), 1e-9));
  // 6x128: orthonormal rows scaled by 0.01.
  const Eigen::MatrixXd w2 = net.weight(2);
  EXPECT_TRUE((w2 * w2.transpose()).isApprox(1e-4 * Eigen::MatrixXd::Identity(6, 6), 1e-9));
  EXPECT_EQ(net.bias(0).norm(), 0.0);
  auto same = MlpD::orthogonal({36, 256, 128, 6}, std::sqrt(2.0), 0.01, 7);
  auto other = MlpD::orthogonal({36, 256, 128, 6}, std::sqrt(2.0), 0.01, 8);
  EXPECT_EQ(net.weight(1), same.weight(1));
  EXPECT_NE(net.weight(1), other.weight(1));
  auto f = Mlp<float>::orthogonal({36, 256, 128, 6}, std::sqrt(2.0), 0.01, 7);
  EXPECT_TRUE(f.weight(1).cast<double>().isApprox(net.weight(1), 1e-6));
}

TEST(MlpTest, ForwardMatchesHandComputation) {
  MlpD net({2, 2, 1});
  net.weight(0) << 1.0, -2.0, 0.5, 0.25;
  net.bias(0) << 0.1, -0.2;
  net.weight(1) << 3.0, -1.0;
  net.bias(1) << 0.5;
  const std::vector<double> x{0.3, -0.7};
  const double h0 = std::tanh(1.0 * 0.3 - 2.0 * -0.7 + 0.1);
  const double h1 = std::tanh(0.5 * 0.3 + 0.25 * -0.7 - 0.2);
  std::vector<double> out(1);
  MlpD::Workspace ws;
  net.forward(x, out, ws);
  EXPECT_NEAR(out[0], 3.0 * h0 - h1 + 0.5, 1e-12);
}

TEST(MlpTest, BatchForwardEqualsSingleForward) {
  auto net = randomNet({36, 256, 128, 6}, 3, 0.5).cast<float>();
  const Eigen::MatrixXf x = randomMatrix(36, 9, 4).cast<float>();
  Mlp<float>::BatchCache cache;
  const Eigen::MatrixXf y = net.forwardBatch(x, cache);
  Mlp<float>::Workspace ws;
  std::vector<float> out(6);
  for (int j = 0; j < 9; ++j) {
    net.forward({x.col(j).data(), 36}, out, ws);
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(out[k], y(k, j), 1e-5);
  }
}

// Finite-difference check of backward() in double precision: every parameter of a small net,
// and a deterministic sample of parameters of the paper-sized policy and value nets.
void checkParameterGradient(std::vector<int> sizes, double output_gain, std::size_t stride) {
  MlpD net = randomNet(sizes, 11, output_gain);
  const int batch = 5;
  const Eigen::MatrixXd x = randomMatrix(sizes.front(), batch, 12);
  const Eigen::MatrixXd c = randomMatrix(sizes.back(), batch, 13);
  MlpD::BatchCache cache;
  net.forwardBatch(x, cache);
  std::vector<double> grad(net.numParams(), 0.0);
  Eigen::MatrixXd grad_in;
  net.backward(cache, c, grad, &grad_in);
  const double h = 1e-6;
  int checked = 0;
  for (std::size_t p = 0; p < net.numParams(); p += stride) {
    const double saved = net.params()[p];
    net.params()[p] = saved + h;
    const double up = weightedOutput(net, x, c);
    net.params()[p] = saved - h;
    const double down = weightedOutput(net, x, c);
    net.params()[p] = saved;
    const double fd = (up - down) / (2 * h);
    ASSERT_NEAR(grad[p], fd, 1e-7 + 1e-6 * std::abs(fd)) << "param " << p;
    ++checked;
  }
  EXPECT_GT(checked, 50);
  // Input gradient from backward().
  for (int j = 0; j < batch; ++j) {
    for (int i = 0; i < sizes.front(); ++i) {
      Eigen::MatrixXd xp = x, xm = x;
      xp(i, j) += h;
      xm(i, j) -= h;
      const double fd = (weightedOutput(net, xp, c) - weightedOutput(net, xm, c)) / (2 * h);
      ASSERT_NEAR(grad_in(i, j), fd, 1e-7 + 1e-6 * std::abs(fd));
    }
  }
}

TEST(MlpTest, BackwardMatchesFiniteDifferencesSmallNet) {
  checkParameterGradient({5, 7, 6, 3}, 1.0, 1);
}

TEST(MlpTest, BackwardMatchesFiniteDifferencesPolicyNet) {
  checkParameterGradient({36, 256, 128, 6}, 0.01, 97);
}

TEST(MlpTest, BackwardMatchesFiniteDifferencesValueNet) {
  checkParameterGradient({36, 256, 128, 1}, 1.0, 97);
}

TEST(MlpTest, BackwardAccumulates) {
  MlpD net = randomNet({3, 4, 2}, 5, 1.0);
  const Eigen::MatrixXd x = randomMatrix(3, 2, 6);
  const Eigen::MatrixXd c = randomMatrix(2, 2, 7);
  MlpD::BatchCache cache;
  net.forwardBatch(x, cache);
  std::vector<double> once(net.numParams(), 0.0), twice(net.numParams(), 0.0);
  net.backward(cache, c, once);
  net.backward(cache, c, twice);
  net.backward(cache, c, twice);
  for (std::size_t p = 0; p < once.size(); ++p) EXPECT_NEAR(twice[p], 2 * once[p], 1e-12);
}

TEST(MlpTest, InputGradientMatchesFiniteDifferences) {
  MlpD net = randomNet({36, 256, 128, 6}, 21, 1.0);
  const Eigen::VectorXd x = randomMatrix(36, 1, 22);
  MlpD::Workspace ws;
  std::vector<double> grad(36), out_p(6), out_m(6);
  const double h = 1e-6;
  for (int k = 0; k < 6; ++k) {
    std::vector<double> w(6, 0.0);
    w[k] = 1.0;  // d out_k / d in
    net.inputGradient({x.data(), 36}, w, grad, ws);
    for (int i = 0; i < 36; ++i) {
      Eigen::VectorXd xp = x, xm = x;
      xp(i) += h;
      xm(i) -= h;
      net.forward({xp.data(), 36}, out_p, ws);
      net.forward({xm.data(), 36}, out_m, ws);
      const double fd = (out_p[k] - out_m[k]) / (2 * h);
      ASSERT_NEAR(grad[i], fd, 1e-8 + 1e-6 * std::abs(fd)) << "output " << k << " input " << i;
    }
  }
  // Arbitrary weighting vector.
  const Eigen::VectorXd w = randomMatrix(6, 1, 23);
  net.inputGradient({x.data(), 36}, {w.data(), 6}, grad, ws);
  for (int i = 0; i < 36; ++i) {
    Eigen::VectorXd xp = x, xm = x;
    xp(i) += h;
    xm(i) -= h;
    net.forward({xp.data(), 36}, out_p, ws);
    net.forward({xm.data(), 36}, out_m, ws);
    double fd = 0;
    for (int k = 0; k < 6; ++k) fd += w(k) * (out_p[k] - out_m[k]) / (2 * h);
    ASSERT_NEAR(grad[i], fd, 1e-8 + 1e-6 * std::abs(fd));
  }
}

TEST(MlpTest, WorkspaceCanBeSharedBetweenShapes) {
  MlpD a = randomNet({4, 8, 2}, 41, 1.0), b = randomNet({4, 5, 7, 2}, 42, 1.0);
  const std::vector<double> x{0.1, -0.2, 0.3, 0.4};
  std::vector<double> ya(2), yb(2), ya2(2);
  MlpD::Workspace shared, own;
  a.forward(x, ya, shared);
  b.forward(x, yb, shared);
  a.forward(x, ya2, shared);
  EXPECT_EQ(ya, ya2);
  b.forward(x, ya2, own);
  EXPECT_EQ(yb, ya2);
}

TEST(MlpTest, FloatInputGradientAgreesWithDouble) {
  MlpD net = randomNet({8, 16, 4}, 31, 1.0);
  auto netf = net.cast<float>();
  const Eigen::VectorXd x = randomMatrix(8, 1, 32);
  const Eigen::VectorXf xf = x.cast<float>();
  std::vector<double> w{1, 0, -1, 0.5}, g(8);
  std::vector<float> wf{1, 0, -1, 0.5}, gf(8);
  MlpD::Workspace ws;
  Mlp<float>::Workspace wsf;
  net.inputGradient({x.data(), 8}, w, g, ws);
  netf.inputGradient({xf.data(), 8}, wf, gf, wsf);
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(gf[i], g[i], 1e-5);
}

}  // namespace
}  // namespace utm::policy
