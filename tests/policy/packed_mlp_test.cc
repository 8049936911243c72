#include "policy/packed_mlp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <stdexcept>
#include <vector>

#include "policy/dense_kernel.h"
#include "utm/rng.h"

namespace utm::policy {
namespace {

// Network with uniform(-scale, scale) weights and biases.
Mlp<float> randomNet(std::vector<int> sizes, std::uint64_t seed, double scale) {
  Mlp<float> net(std::move(sizes));
  Rng rng(seed);
  for (float& p : net.params()) p = static_cast<float>(rng.uniform(-scale, scale));
  return net;
}

std::vector<float> randomVector(int n, Rng& rng, double scale) {
  std::vector<float> v(static_cast<std::size_t>(n));
  for (float& x : v) x = static_cast<float>(rng.uniform(-scale, scale));
  return v;
}

// Reference forward in double with std::tanh.
std::vector<double> reference(const Mlp<float>& net, const std::vector<float>& in) {
  const Mlp<double> d = net.cast<double>();
  std::vector<double> x(in.begin(), in.end()), out(static_cast<std::size_t>(net.outputDim()));
  Mlp<double>::Workspace ws;
  d.forward(x, out, ws);
  return out;
}

class PackedMlpTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!denseKernelAvailable(DenseKernel::kAvx2)) GTEST_SKIP() << "no AVX2 + FMA on this CPU";
  }
};

// Every panel shape (full 64-row panels, 1-7 register tails, rows not a multiple of 8), one to
// three layers, against the double reference.
TEST_F(PackedMlpTest, MatchesTheDoubleReferenceAtEveryPanelShape) {
  Rng rng(31);
  const std::vector<std::vector<int>> shapes = {{3, 1},           {5, 7},           {9, 8, 6},
                                                {13, 63, 65, 2},  {36, 64, 9},      {36, 129, 17},
                                                {7, 200, 57, 33}, {36, 256, 128, 6}};
  std::uint64_t seed = 1;
  for (const auto& sizes : shapes) {
    const Mlp<float> net = randomNet(sizes, ++seed, 0.3);
    PackedMlp packed(net);
    ASSERT_EQ(packed.inputDim(), sizes.front());
    ASSERT_EQ(packed.outputDim(), sizes.back());
    std::vector<float> out(static_cast<std::size_t>(sizes.back()));
    for (int trial = 0; trial < 5; ++trial) {
      const std::vector<float> x = randomVector(sizes.front(), rng, 3.0);
      packed.forward(x, out);
      const std::vector<double> want = reference(net, x);
      for (std::size_t k = 0; k < out.size(); ++k) {
        EXPECT_NEAR(out[k], want[k], 1e-5 * (1.0 + std::abs(want[k])))
            << "sizes[1] " << sizes[1] << " output " << k;
      }
    }
  }
}

// Hidden pre-activations from deep saturation through the |z| < 4e-4 identity branch of tanh.
TEST_F(PackedMlpTest, TanhIsAccurateOverTheWholeRange) {
  constexpr int kHidden = 64;
  Mlp<float> net({1, kHidden, kHidden});
  for (int r = 0; r < kHidden; ++r) {
    net.weight(0)(r, 0) = 1.0f;
    net.bias(0)(r) = static_cast<float>(std::ldexp(1.0, r / 4 - 12)) * (r % 2 == 0 ? 1 : -1);
    net.weight(1)(r, r) = 1.0f;  // the output layer copies the hidden layer
  }
  PackedMlp packed(net);
  std::vector<float> out(kHidden);
  for (const float x : {0.0f, 1e-5f, -3e-4f, 0.01f, -0.5f, 2.0f, -7.9f, 8.5f, 40.0f}) {
    packed.forward(std::vector<float>{x}, out);
    for (int r = 0; r < kHidden; ++r) {
      const double z = static_cast<double>(x) + net.bias(0)(r);
      EXPECT_NEAR(out[r], std::tanh(z), 2e-7 + 4e-7 * std::abs(std::tanh(z))) << "z = " << z;
    }
  }
}

TEST_F(PackedMlpTest, CopiesAreIndependentOfTheSourceNetwork) {
  const std::vector<float> x(36, 0.25f);
  std::vector<float> a(6), b(6);
  std::optional<PackedMlp> copy;
  {
    Mlp<float> net = randomNet({36, 256, 128, 6}, 7, 0.2);
    PackedMlp packed(net);
    packed.forward(x, a);
    copy.emplace(packed);
    net.params()[0] += 1.0f;  // the packed copies do not see later changes
  }
  copy->forward(x, b);
  EXPECT_EQ(a, b);
}

TEST(PackedMlpSetupTest, RejectsAnEmptyNetworkOrACpuWithoutAvx2) {
  EXPECT_THROW(PackedMlp(Mlp<float>{}), std::invalid_argument);
  if (!denseKernelAvailable(DenseKernel::kAvx2)) {
    EXPECT_THROW(PackedMlp(Mlp<float>({2, 2})), std::invalid_argument);
  }
}

}  // namespace
}  // namespace utm::policy
