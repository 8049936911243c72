#include "xai/permutation_importance.h"

#include <gtest/gtest.h>

#include "tests/xai/test_models.h"
#include "xai/saliency.h"

namespace utm::xai {
namespace {

TEST(PermutationImportanceTest, FindsTheOnlyUsedFeature) {
  const int d = 6;
  const auto m = testing::oneFeatureModel(d, 3, 4, 2.0);
  const auto decisions = testing::syntheticDecisions(m, 10, 20, 12);
  const auto sal = summariseSaliency(saliencyMatrix(m, decisions, AttributionTarget::kChosenLogit));
  const auto r = permutationImportance(m, decisions, sal.mean_abs);
  EXPECT_EQ(r.decisions, 200);
  for (int j = 0; j < d; ++j) {
    if (j == 4) {
      EXPECT_GT(r.kl_mean[j], 0.1);
      EXPECT_GT(r.flip_mean[j], 0.2);
    } else {
      EXPECT_DOUBLE_EQ(r.kl_mean[j], 0.0) << j;
      EXPECT_DOUBLE_EQ(r.flip_mean[j], 0.0) << j;
    }
  }
  // Both vectors are "one feature > all tied others": perfect agreement.
  EXPECT_NEAR(r.kendall_vs_saliency, 1.0, 1e-12);
  EXPECT_NEAR(r.spearman_vs_saliency, 1.0, 1e-12);
}

TEST(PermutationImportanceTest, AgreesWithSaliencyRankingOfLinearModel) {
  // Weights grow with the feature index, inputs have unit variance: importance ranks by index.
  const int d = 5;
  std::vector<double> w;
  for (int a = 0; a < 2; ++a) {
    for (int j = 0; j < d; ++j) w.push_back((a == 0 ? 1.0 : -1.0) * 0.3 * (j + 1));
  }
  const testing::LinearModel m(d, 2, w);
  const auto decisions = testing::syntheticDecisions(m, 20, 40, 5);
  const auto sal = summariseSaliency(saliencyMatrix(m, decisions, AttributionTarget::kChosenLogit));
  PermutationOptions opt;
  opt.repeats = 3;
  const auto r = permutationImportance(m, decisions, sal.mean_abs, opt);
  for (int j = 1; j < d; ++j) EXPECT_GT(r.kl_mean[j], r.kl_mean[j - 1]);
  EXPECT_NEAR(r.kendall_vs_saliency, 1.0, 1e-12);
  const auto again = permutationImportance(m, decisions, sal.mean_abs, opt);
  EXPECT_EQ(r.kl_mean, again.kl_mean);  // deterministic for the seed
}

}  // namespace
}  // namespace utm::xai
