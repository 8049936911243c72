#include "xai/action_distance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace utm::xai {
namespace {

Decision at(double dist, int action, std::vector<double> probs) {
  Decision d;
  d.adversary_distance = dist;
  d.action = action;
  d.probs = std::move(probs);
  return d;
}

TEST(ActionDistanceTest, BinsCountsAndNormalisesPerBin) {
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<Decision> d{
      at(1.0, 0, {0.8, 0.2}),  at(4.9, 1, {0.4, 0.6}),
      at(4.0, 1, {0.0, 1.0}),  at(5.0, 0, {1.0, 0.0}),
      at(70.0, 1, {0.5, 0.5}), at(std::numeric_limits<double>::quiet_NaN(), 0, {1.0, 0.0}),
      at(-1.0, 0, {1.0, 0.0})};
  const std::vector<double> edges{0.0, 5.0, 10.0, inf};
  const auto r = actionVsDistance(d, 2, edges);
  ASSERT_EQ(r.bins.size(), 3u);
  EXPECT_EQ(r.excluded, 2);
  EXPECT_EQ(r.bins[0].count, 3);
  EXPECT_NEAR(r.bins[0].action_freq[0], 1.0 / 3, 1e-12);
  EXPECT_NEAR(r.bins[0].action_freq[1], 2.0 / 3, 1e-12);
  EXPECT_NEAR(r.bins[0].mean_prob[0], 0.4, 1e-12);
  EXPECT_EQ(r.bins[1].count, 1);  // 5.0 falls in [5, 10)
  EXPECT_DOUBLE_EQ(r.bins[1].action_freq[0], 1.0);
  EXPECT_EQ(r.bins[2].count, 1);
  EXPECT_TRUE(std::isinf(r.bins[2].hi));
}

TEST(ActionDistanceTest, DefaultEdgesAndValidation) {
  const auto e = defaultDistanceEdges();
  EXPECT_EQ(e.front(), 0.0);
  EXPECT_EQ(e[e.size() - 2], 50.0);
  EXPECT_TRUE(std::isinf(e.back()));
  EXPECT_THROW(actionVsDistance({}, 2, std::vector<double>{1.0}), std::invalid_argument);
  EXPECT_THROW(actionVsDistance({}, 2, std::vector<double>{1.0, 1.0}), std::invalid_argument);
  EXPECT_EQ(binIndex(e, 51.0), static_cast<int>(e.size()) - 2);
}

}  // namespace
}  // namespace utm::xai
