#include "policy/dense_kernel.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "utm/rng.h"

namespace utm::policy {
namespace {

// Reference y = W x + b in double.
Eigen::MatrixXd reference(const Eigen::MatrixXf& w, const Eigen::VectorXf& b,
                          const Eigen::MatrixXf& x) {
  Eigen::MatrixXd y = w.cast<double>() * x.cast<double>();
  y.colwise() += b.cast<double>();
  return y;
}

Eigen::MatrixXf random(int rows, int cols, Rng& rng) {
  Eigen::MatrixXf m(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) m(i, j) = static_cast<float>(rng.uniform(-1.0, 1.0));
  return m;
}

std::vector<DenseKernel> availableKernels() {
  std::vector<DenseKernel> k{DenseKernel::kPortable};
  if (denseKernelAvailable(DenseKernel::kAvx2)) k.push_back(DenseKernel::kAvx2);
  return k;
}

// Every row tail (full 16-row blocks, 8-row masked pieces, 1-7 leftover rows) and every column
// tail (1-6 columns) against the double reference.
TEST(DenseKernelTest, MatchesTheDoubleReferenceAtEveryBlockShape) {
  Rng rng(21);
  for (const DenseKernel kernel : availableKernels()) {
    for (const int out : {1, 6, 7, 8, 9, 15, 16, 17, 24, 33, 128, 256}) {
      for (const int in : {1, 5, 18, 36, 256}) {
        for (const int batch : {1, 2, 5, 6, 7, 13}) {
          const Eigen::MatrixXf w = random(out, in, rng), x = random(in, batch, rng);
          const Eigen::VectorXf b = random(out, 1, rng);
          Eigen::MatrixXf y = Eigen::MatrixXf::Constant(out, batch, 99.0f);
          denseAffine(w.data(), b.data(), out, in, x.data(), batch, y.data(), kernel);
          const double err = (y.cast<double>() - reference(w, b, x)).cwiseAbs().maxCoeff();
          ASSERT_LT(err, 1e-5 * in)
              << denseKernelName(kernel) << " " << out << "x" << in << " batch " << batch;
        }
      }
    }
  }
}

TEST(DenseKernelTest, TanhVariantIsTheTanhOfTheAffineLayer) {
  Rng rng(22);
  for (const DenseKernel kernel : availableKernels()) {
    for (const int out : {1, 7, 8, 16, 17, 64}) {
      for (const int batch : {1, 5, 6, 13}) {
        const int in = 18;
        const Eigen::MatrixXf w = 3.0f * random(out, in, rng), x = random(in, batch, rng);
        const Eigen::VectorXf b = random(out, 1, rng);
        Eigen::MatrixXf y(out, batch);
        denseAffineTanh(w.data(), b.data(), out, in, x.data(), batch, y.data(), kernel);
        const Eigen::MatrixXd want = reference(w, b, x).array().tanh();
        ASSERT_LT((y.cast<double>() - want).cwiseAbs().maxCoeff(), 1e-5)
            << denseKernelName(kernel) << " " << out << "x" << in << " batch " << batch;
      }
    }
  }
  // Saturation, the clamp and the tiny-argument identity.
  const Eigen::VectorXf bias =
      (Eigen::VectorXf(8) << -50, -8, -1, -1e-5f, 0, 3e-4f, 9, 50).finished();
  const Eigen::MatrixXf w = Eigen::MatrixXf::Zero(8, 1), x = Eigen::MatrixXf::Ones(1, 1);
  for (const DenseKernel kernel : availableKernels()) {
    Eigen::VectorXf y(8);
    denseAffineTanh(w.data(), bias.data(), 8, 1, x.data(), 1, y.data(), kernel);
    for (int r = 0; r < 8; ++r) EXPECT_NEAR(y(r), std::tanh(bias(r)), 1e-6f) << bias(r);
  }
}

// The masked tail must not write past the output: a guard row below y stays untouched.
TEST(DenseKernelTest, WritesOnlyTheOutputMatrix) {
  Rng rng(5);
  for (const DenseKernel kernel : availableKernels()) {
    const int out = 6, in = 36, batch = 7;
    const Eigen::MatrixXf w = random(out, in, rng), x = random(in, batch, rng);
    const Eigen::VectorXf b = random(out, 1, rng);
    std::vector<float> buffer(out * batch + 8, -7.0f);
    denseAffine(w.data(), b.data(), out, in, x.data(), batch, buffer.data(), kernel);
    for (int k = out * batch; k < out * batch + 8; ++k) EXPECT_EQ(buffer[k], -7.0f);
  }
}

TEST(DenseKernelTest, DeterministicAndRejectsBadInput) {
  Rng rng(8);
  const Eigen::MatrixXf w = random(40, 36, rng), x = random(36, 9, rng);
  const Eigen::VectorXf b = random(40, 1, rng);
  Eigen::MatrixXf y1(40, 9), y2(40, 9);
  denseAffine(w.data(), b.data(), 40, 36, x.data(), 9, y1.data());
  denseAffine(w.data(), b.data(), 40, 36, x.data(), 9, y2.data());
  EXPECT_EQ(y1, y2);
  EXPECT_THROW(denseAffine(w.data(), b.data(), 40, 36, x.data(), 0, y1.data()),
               std::invalid_argument);
  EXPECT_TRUE(denseKernelAvailable(DenseKernel::kPortable));
  EXPECT_TRUE(denseKernelAvailable(bestDenseKernel()));
}

}  // namespace
}  // namespace utm::policy
