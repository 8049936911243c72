#include "xai/partial_dependence.h"

#include <gtest/gtest.h>

#include "tests/xai/test_models.h"
#include "xai/stats.h"

namespace utm::xai {
namespace {

TEST(PartialDependenceTest, PdEqualsMeanOfIceLinesAndGridSpansPercentiles) {
  const testing::TanhMlp m(5, 10, 3, 21, 2.0);
  const auto decisions = testing::syntheticDecisions(m, 6, 25, 8);
  PartialDependenceOptions opt;
  opt.grid_points = 9;
  opt.max_samples = 40;
  const auto pd = partialDependence(m, decisions, 2, opt);
  ASSERT_EQ(pd.grid.size(), 9u);
  ASSERT_EQ(pd.ice.size(), 40u);
  std::vector<double> col;
  for (const auto& d : decisions) col.push_back(d.obs[2]);
  EXPECT_NEAR(pd.grid.front(), percentile(col, 0.05), 1e-12);
  EXPECT_NEAR(pd.grid.back(), percentile(col, 0.95), 1e-12);
  for (int g = 0; g < 9; ++g) {
    double total = 0.0;
    for (int a = 0; a < 3; ++a) {
      double mean = 0.0;
      for (const auto& line : pd.ice) mean += line[g][a];
      mean /= pd.ice.size();
      EXPECT_NEAR(pd.pd[g][a], mean, 1e-12);
      total += pd.pd[g][a];
    }
    EXPECT_NEAR(total, 1.0, 1e-9);
  }
  // ICE line of sample i at grid g is pi(. | obs_i with feature 2 := grid[g]).
  auto x = decisions[pd.sample[3]].obs;
  x[2] = static_cast<float>(pd.grid[4]);
  const auto pi = actionProbabilities(m, x);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(pd.ice[3][4][a], pi[a], 1e-12);
}

TEST(PartialDependenceTest, IndependentFeatureGivesFlatIce) {
  const auto m = testing::oneFeatureModel(4, 3, 0, 2.0);
  const auto decisions = testing::syntheticDecisions(m, 2, 30, 3);
  const auto pd = partialDependence(m, decisions, 3);
  for (const auto& line : pd.ice) {
    for (const auto& g : line) EXPECT_NEAR(g[0], line[0][0], 1e-12);
  }
  EXPECT_THROW(partialDependence(m, decisions, 4), std::invalid_argument);
  PartialDependenceOptions bad;
  bad.grid_points = 1;
  EXPECT_THROW(partialDependence(m, decisions, 0, bad), std::invalid_argument);
}

TEST(PartialDependenceTest, DeterministicForSeed) {
  const testing::TanhMlp m(3, 4, 2, 1);
  const auto decisions = testing::syntheticDecisions(m, 10, 50, 2);
  PartialDependenceOptions opt;
  opt.max_samples = 20;
  const auto a = partialDependence(m, decisions, 1, opt);
  const auto b = partialDependence(m, decisions, 1, opt);
  EXPECT_EQ(a.sample, b.sample);
  EXPECT_EQ(a.pd, b.pd);
}

}  // namespace
}  // namespace utm::xai
