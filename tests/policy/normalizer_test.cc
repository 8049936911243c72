#include "policy/normalizer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace utm::policy {
namespace {

std::vector<std::vector<float>> randomData(int n, int dim, std::uint64_t seed) {
  std::mt19937_64 gen(seed);
  std::vector<std::vector<float>> data(n, std::vector<float>(dim));
  for (auto& row : data) {
    for (int i = 0; i < dim; ++i) {
      const double u = static_cast<double>(gen() >> 11) * 0x1.0p-53;
      row[i] = static_cast<float>(100.0 * i + (i + 1) * 3.0 * (u - 0.5));
    }
  }
  return data;
}

TEST(NormalizerTest, MatchesTwoPassMeanAndVariance) {
  const int dim = 5;
  const auto data = randomData(1000, dim, 1);
  Normalizer norm(dim);
  for (const auto& row : data) norm.update(row);
  std::vector<double> mean(dim, 0.0), var(dim, 0.0);
  for (const auto& row : data)
    for (int i = 0; i < dim; ++i) mean[i] += row[i];
  for (int i = 0; i < dim; ++i) mean[i] /= data.size();
  for (const auto& row : data)
    for (int i = 0; i < dim; ++i) var[i] += (row[i] - mean[i]) * (row[i] - mean[i]);
  for (int i = 0; i < dim; ++i) var[i] /= data.size();
  EXPECT_EQ(norm.count(), 1000.0);
  const auto v = norm.variance();
  for (int i = 0; i < dim; ++i) {
    EXPECT_NEAR(norm.mean()[i], mean[i], 1e-9 * (1 + std::abs(mean[i])));
    EXPECT_NEAR(v[i], var[i], 1e-9 * (1 + var[i]));
  }
  // Normalised data has ~zero mean, unit variance.
  std::vector<float> out(dim);
  std::vector<double> m2(dim, 0.0), s(dim, 0.0);
  for (const auto& row : data) {
    norm.normalize(row, out);
    for (int i = 0; i < dim; ++i) {
      s[i] += out[i];
      m2[i] += out[i] * out[i];
    }
  }
  for (int i = 0; i < dim; ++i) {
    EXPECT_NEAR(s[i] / 1000, 0.0, 1e-3);
    EXPECT_NEAR(m2[i] / 1000, 1.0, 1e-3);
  }
}

TEST(NormalizerTest, ParallelMergeEqualsSequential) {
  const auto data = randomData(300, 3, 2);
  Normalizer seq(3), a(3), b(3);
  for (int k = 0; k < 300; ++k) {
    seq.update(data[k]);
    (k < 120 ? a : b).update(data[k]);
  }
  a.merge(b.count(), b.mean(), b.m2());
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(a.mean()[i], seq.mean()[i], 1e-9);
    EXPECT_NEAR(a.variance()[i], seq.variance()[i], 1e-7);
  }
}

TEST(NormalizerTest, ClipsAndFreezes) {
  Normalizer norm(1, 10.0);
  for (float x : {-1.0f, 1.0f, -1.0f, 1.0f}) norm.update(std::vector<float>{x});
  std::vector<float> out(1);
  norm.normalize(std::vector<float>{1000.0f}, out);
  EXPECT_FLOAT_EQ(out[0], 10.0f);
  norm.normalize(std::vector<float>{-1000.0f}, out);
  EXPECT_FLOAT_EQ(out[0], -10.0f);
  norm.normalize(std::vector<float>{0.5f}, out);
  EXPECT_NEAR(out[0], 0.5f, 1e-6f);
  norm.freeze();
  norm.update(std::vector<float>{1e6f});
  EXPECT_EQ(norm.count(), 4.0);
  EXPECT_NEAR(norm.mean()[0], 0.0, 1e-12);
}

TEST(NormalizerTest, IdentityBeforeData) {
  Normalizer norm(2);
  std::vector<float> out(2);
  norm.normalize(std::vector<float>{0.25f, -3.0f}, out);
  EXPECT_NEAR(out[0], 0.25f, 1e-6f);
  EXPECT_NEAR(out[1], -3.0f, 1e-6f);
}

TEST(NormalizerTest, ChainGradientScalesAndZeroesClipped) {
  Normalizer norm(2, 2.0);
  for (float x : {0.0f, 2.0f, 4.0f}) norm.update(std::vector<float>{x, x});
  const double sd = std::sqrt(norm.variance()[0] + 1e-8);
  std::vector<float> g(2);
  norm.chainGradient(std::vector<float>{2.5f, 100.0f}, std::vector<float>{1.0f, 1.0f}, g);
  EXPECT_NEAR(g[0], 1.0 / sd, 1e-5);
  EXPECT_EQ(g[1], 0.0f);
}

TEST(NormalizerTest, RejectsInvalidState) {
  EXPECT_THROW(Normalizer(0), std::invalid_argument);
  Normalizer norm(2);
  EXPECT_THROW(norm.setState(1, {0.0}, {0.0, 0.0}, 10, 1e-8, false), std::invalid_argument);
  EXPECT_THROW(norm.setState(1, {0.0, NAN}, {0.0, 0.0}, 10, 1e-8, false), std::invalid_argument);
  EXPECT_THROW(norm.setState(1, {0.0, 0.0}, {0.0, -1.0}, 10, 1e-8, false), std::invalid_argument);
}

}  // namespace
}  // namespace utm::policy
