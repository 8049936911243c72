#include "xai/consistency.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/xai/test_models.h"
#include "xai/saliency.h"

namespace utm::xai {
namespace {

TEST(ConsistencyTest, IdenticalSplitsGivePerfectConsistency) {
  const testing::LinearModel m(4, 1, {1.0, -3.0, 0.5, 2.0});
  const auto decisions = testing::syntheticDecisions(m, 10, 7, 3);
  const auto sal = saliencyMatrix(m, decisions, AttributionTarget::kChosenLogit);
  const auto c = attributionConsistency(sal, decisions);
  EXPECT_EQ(c.num_splits, 5);
  EXPECT_EQ(c.pairs.size(), 10u);
  EXPECT_EQ(c.split_episodes, (std::vector<int>{2, 2, 2, 2, 2}));
  EXPECT_EQ(c.split_decisions, (std::vector<int>{14, 14, 14, 14, 14}));
  EXPECT_DOUBLE_EQ(c.mean, 1.0);
  EXPECT_DOUBLE_EQ(c.std, 0.0);
}

TEST(ConsistencyTest, HandMadeSplits) {
  // Three episodes, three splits, 3 features. Split means: {1,2,3}, {1,2,3}, {3,2,1}.
  AttributionMatrix m(3, 3);
  const double rows[3][3] = {{1, 2, 3}, {1, 2, 3}, {3, 2, 1}};
  std::vector<Decision> d(3);
  for (int i = 0; i < 3; ++i) {
    d[i].episode = 10 * i;  // ids need not be contiguous
    for (int j = 0; j < 3; ++j) m.row(i)[j] = rows[i][j];
  }
  const auto c = attributionConsistency(m, d, 3);
  ASSERT_EQ(c.pairs.size(), 3u);
  EXPECT_DOUBLE_EQ(c.pairs[0].spearman, 1.0);   // (0,1)
  EXPECT_DOUBLE_EQ(c.pairs[1].spearman, -1.0);  // (0,2)
  EXPECT_DOUBLE_EQ(c.pairs[2].spearman, -1.0);  // (1,2)
  EXPECT_NEAR(c.mean, -1.0 / 3.0, 1e-12);
  EXPECT_NEAR(c.std, std::sqrt((std::pow(4.0 / 3, 2) + 2 * std::pow(2.0 / 3, 2)) / 2), 1e-12);
}

TEST(ConsistencyTest, RejectsTooFewEpisodes) {
  AttributionMatrix m(4, 2);
  std::vector<Decision> d(4);
  for (int i = 0; i < 4; ++i) d[i].episode = i;
  EXPECT_THROW(attributionConsistency(m, d, 5), std::invalid_argument);
  EXPECT_THROW(attributionConsistency(m, d, 1), std::invalid_argument);
  EXPECT_THROW(attributionConsistency(AttributionMatrix(3, 2), d, 2), std::invalid_argument);
}

}  // namespace
}  // namespace utm::xai
