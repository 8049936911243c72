#include "xai/model_dependence.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include "tests/xai/test_models.h"
#include "xai/data_attribution.h"
#include "xai/saliency.h"

namespace utm::xai {
namespace {

AttributionMatrix gradientSaliency(const PolicyModel& m, std::span<const Decision> d) {
  return saliencyMatrix(m, d, AttributionTarget::kChosenLogit);
}

AttributionMatrix dataOnly(const PolicyModel& m, std::span<const Decision> d) {
  return dataDeviationAttribution(d, m.obsDim());
}

/// A structured linear policy: feature importance grows with the index.
testing::LinearModel structuredModel(int d) {
  std::vector<double> w;
  for (int a = 0; a < 6; ++a) {
    for (int j = 0; j < d; ++j) w.push_back(((a + j) % 2 == 0 ? 1.0 : -1.0) * 0.1 * (j + 1));
  }
  return testing::LinearModel(d, 6, w);
}

TEST(SignTestPValueTest, MatchesTheBinomialTailByHand) {
  // P(Bin(20, 1/2) <= 0) = 2^-20; <= 5: (1 + 20 + 190 + 1140 + 4845 + 15504) / 2^20.
  EXPECT_DOUBLE_EQ(signTestPValue(0, 20), std::ldexp(1.0, -20));
  EXPECT_DOUBLE_EQ(signTestPValue(5, 20), 21700.0 / 1048576.0);
  EXPECT_DOUBLE_EQ(signTestPValue(20, 20), 1.0);
  EXPECT_DOUBLE_EQ(signTestPValue(1, 2), 0.75);
  EXPECT_DOUBLE_EQ(signTestPValue(10, 20), 616666.0 / 1048576.0);
  EXPECT_GT(signTestPValue(0, 1000), 0.0);
  EXPECT_THROW(signTestPValue(3, 2), std::invalid_argument);
  EXPECT_THROW(signTestPValue(-1, 2), std::invalid_argument);
  EXPECT_THROW(signTestPValue(0, 0), std::invalid_argument);
  EXPECT_THROW(signTestPValue(0, 1001), std::invalid_argument);
}

TEST(ModelDependenceTest, CountsDrawsAtOrAboveTheThreshold) {
  // Hand-built "method": every model's attribution is a fixed row chosen by the model's address,
  // so the similarities against the trained model are known: 1, -1 and 1.
  const testing::LinearModel trained(4, 2, std::vector<double>(8, 0.0));
  const testing::LinearModel same(4, 2, std::vector<double>(8, 0.0));
  const testing::LinearModel reversed(4, 2, std::vector<double>(8, 0.0));
  const AttributionMethod method = [&](const PolicyModel& m, std::span<const Decision> d) {
    AttributionMatrix a(static_cast<int>(d.size()), 4);
    for (int i = 0; i < a.rows; ++i) {
      for (int j = 0; j < 4; ++j) a.row(i)[j] = &m == &reversed ? 4 - j : j;
    }
    return a;
  };
  const auto decisions = testing::syntheticDecisions(trained, 2, 3, 1);
  const std::vector<const PolicyModel*> draws{&same, &reversed, &same};
  const ModelDependenceTest t = modelDependenceTest(method, trained, draws, decisions);
  ASSERT_EQ(t.similarity.size(), 3u);
  EXPECT_DOUBLE_EQ(t.similarity[0], 1.0);
  EXPECT_DOUBLE_EQ(t.similarity[1], -1.0);
  EXPECT_EQ(t.agreeing, 2);
  EXPECT_DOUBLE_EQ(t.p_value, signTestPValue(2, 3));
  EXPECT_FALSE(t.pass);
  EXPECT_DOUBLE_EQ(t.similarity_max, 1.0);
  EXPECT_NEAR(t.similarity_mean, 1.0 / 3.0, 1e-12);
  // Pairs of draws: (same, reversed) -1, (same, same) 1, (reversed, same) -1.
  EXPECT_EQ(t.random_pairs.n, 3);
  EXPECT_NEAR(t.random_pairs.mean, -1.0 / 3.0, 1e-12);
}

TEST(ModelDependenceTest, GradientSaliencyOfAStructuredModelPassesAgainstRandomNetworks) {
  const int d = 30;
  const testing::LinearModel trained = structuredModel(d);
  std::vector<std::unique_ptr<testing::TanhMlp>> owned;
  std::vector<const PolicyModel*> draws;
  for (int k = 0; k < 20; ++k) {
    owned.push_back(std::make_unique<testing::TanhMlp>(d, 32, 6, 1000 + k));
    draws.push_back(owned.back().get());
  }
  const auto decisions = testing::syntheticDecisions(trained, 5, 20, 4);
  const ModelDependenceTest t = modelDependenceTest(gradientSaliency, trained, draws, decisions);
  EXPECT_EQ(t.draws, 20);
  EXPECT_EQ(t.decisions, 100);
  EXPECT_LE(t.agreeing, 5);
  EXPECT_LT(t.p_value, 0.05);
  EXPECT_TRUE(t.pass);
  EXPECT_LT(std::abs(t.random_pairs.mean), 0.3);
}

TEST(ModelDependenceTest, DataOnlyAttributionFailsAsThePositiveControl) {
  const int d = 30;
  const testing::LinearModel trained = structuredModel(d);
  std::vector<std::unique_ptr<testing::TanhMlp>> owned;
  std::vector<const PolicyModel*> draws;
  for (int k = 0; k < 20; ++k) {
    owned.push_back(std::make_unique<testing::TanhMlp>(d, 32, 6, 1000 + k));
    draws.push_back(owned.back().get());
  }
  const auto decisions = testing::syntheticDecisions(trained, 5, 20, 4);
  const ModelDependenceTest t = modelDependenceTest(dataOnly, trained, draws, decisions);
  EXPECT_EQ(t.agreeing, 20);
  for (const double rho : t.similarity) EXPECT_DOUBLE_EQ(rho, 1.0);
  EXPECT_DOUBLE_EQ(t.p_value, 1.0);
  EXPECT_FALSE(t.pass);
}

TEST(ModelDependenceTest, RejectsBadInput) {
  const testing::LinearModel m(3, 2, std::vector<double>(6, 1.0));
  const testing::LinearModel other(4, 2, std::vector<double>(8, 1.0));
  const auto decisions = testing::syntheticDecisions(m, 1, 3, 1);
  const std::vector<const PolicyModel*> none;
  const std::vector<const PolicyModel*> wrong{&other};
  const std::vector<const PolicyModel*> null_draw{nullptr};
  const std::vector<const PolicyModel*> ok{&m};
  EXPECT_THROW(modelDependenceTest(gradientSaliency, m, none, decisions), std::invalid_argument);
  EXPECT_THROW(modelDependenceTest(gradientSaliency, m, wrong, decisions), std::invalid_argument);
  EXPECT_THROW(modelDependenceTest(gradientSaliency, m, null_draw, decisions),
               std::invalid_argument);
  EXPECT_THROW(modelDependenceTest(gradientSaliency, m, ok, decisions, {.threshold = 1.5}),
               std::invalid_argument);
  EXPECT_THROW(modelDependenceTest(gradientSaliency, m, ok, decisions, {.alpha = 0.0}),
               std::invalid_argument);
  const AttributionMethod short_rows = [](const PolicyModel&, std::span<const Decision>) {
    return AttributionMatrix(1, 3);
  };
  EXPECT_THROW(modelDependenceTest(short_rows, m, ok, decisions), std::invalid_argument);
}

}  // namespace
}  // namespace utm::xai
