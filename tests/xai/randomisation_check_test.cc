#include "xai/randomisation_check.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/xai/test_models.h"

namespace utm::xai {
namespace {

TEST(RandomisationCheckTest, SameModelCorrelatesPerfectlyRandomModelDoesNot) {
  const int d = 36;
  // "Trained": a structured linear policy whose feature importance grows with the index.
  std::vector<double> w;
  for (int a = 0; a < 6; ++a) {
    for (int j = 0; j < d; ++j) w.push_back(((a + j) % 2 == 0 ? 1.0 : -1.0) * 0.1 * (j + 1));
  }
  const testing::LinearModel trained(d, 6, w);
  const testing::TanhMlp random_a(d, 32, 6, 1001);
  const testing::TanhMlp random_b(d, 32, 6, 2002);
  const auto decisions = testing::syntheticDecisions(trained, 10, 30, 4);
  const std::vector<NamedModel> models{
      {"identity", &trained, false}, {"full:1001", &random_a}, {"full:2002", &random_b}};
  const auto r = randomisationCheck(trained, models, decisions, AttributionTarget::kChosenLogit);
  ASSERT_EQ(r.stages.size(), 3u);
  EXPECT_EQ(r.decisions, 300);
  EXPECT_DOUBLE_EQ(r.stages[0].spearman, 1.0);
  EXPECT_NEAR(r.stages[0].mean_per_decision, 1.0, 1e-12);
  for (int s = 1; s < 3; ++s) {
    EXPECT_LT(std::abs(r.stages[s].spearman), 0.4) << r.stages[s].name;
    EXPECT_LT(std::abs(r.stages[s].mean_per_decision), 0.3) << r.stages[s].name;
  }
  // The verdict summarises the two full draws only, not the identity stage.
  EXPECT_EQ(r.full_models, 2);
  EXPECT_DOUBLE_EQ(r.full_spearman_mean, (r.stages[1].spearman + r.stages[2].spearman) / 2.0);
  EXPECT_DOUBLE_EQ(r.full_spearman_max_abs,
                   std::max(std::abs(r.stages[1].spearman), std::abs(r.stages[2].spearman)));
}

TEST(RandomisationCheckTest, NoFullModelGivesNaNSummary) {
  const testing::LinearModel m(2, 2, {1, 0, 0, 1});
  const auto decisions = testing::syntheticDecisions(m, 2, 5, 1);
  const std::vector<NamedModel> partial{{"cascade:1", &m, false}};
  const auto r = randomisationCheck(m, partial, decisions, AttributionTarget::kChosenLogit);
  EXPECT_EQ(r.full_models, 0);
  EXPECT_TRUE(std::isnan(r.full_spearman_mean));
  EXPECT_TRUE(std::isnan(r.full_spearman_max_abs));
}

TEST(RandomisationCheckTest, RejectsBadModels) {
  const testing::LinearModel m(2, 2, {1, 0, 0, 1});
  const testing::LinearModel other(3, 2, {1, 0, 0, 1, 0, 0});
  const auto decisions = testing::syntheticDecisions(m, 2, 2, 1);
  const std::vector<NamedModel> null_model{{"null", nullptr}};
  EXPECT_THROW(randomisationCheck(m, null_model, decisions, AttributionTarget::kChosenLogit),
               std::invalid_argument);
  const std::vector<NamedModel> shape{{"shape", &other}};
  EXPECT_THROW(randomisationCheck(m, shape, decisions, AttributionTarget::kChosenLogit),
               std::invalid_argument);
}

}  // namespace
}  // namespace utm::xai
