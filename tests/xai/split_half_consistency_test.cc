#include "xai/split_half_consistency.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace utm::xai {
namespace {

TEST(SplitHalfConsistencyTest, IdenticalGroupsAgreePerfectly) {
  // Four groups, each with rows of the same ranking 0 < 1 < 2.
  AttributionMatrix m(8, 3);
  std::vector<int> groups;
  for (int i = 0; i < 8; ++i) {
    for (int j = 0; j < 3; ++j) m.row(i)[j] = (j + 1) * (1.0 + 0.1 * i);
    groups.push_back(i / 2);
  }
  const SplitHalfConsistency c = splitHalfConsistency(m, groups, 10, 5);
  EXPECT_EQ(c.groups, 4);
  ASSERT_EQ(c.spearman.size(), 10u);
  for (const double rho : c.spearman) EXPECT_DOUBLE_EQ(rho, 1.0);
  EXPECT_DOUBLE_EQ(c.mean, 1.0);
  EXPECT_DOUBLE_EQ(c.std, 0.0);
}

TEST(SplitHalfConsistencyTest, HalvesNeverShareAGroup) {
  // Two groups with opposite rankings: every split puts one in each half, so rho = -1.
  AttributionMatrix m(6, 3);
  std::vector<int> groups;
  for (int i = 0; i < 6; ++i) {
    const bool first = i % 2 == 0;
    for (int j = 0; j < 3; ++j) m.row(i)[j] = first ? j : 3 - j;
    groups.push_back(first ? 7 : 9);
  }
  const SplitHalfConsistency c = splitHalfConsistency(m, groups, 4, 1);
  for (const double rho : c.spearman) EXPECT_DOUBLE_EQ(rho, -1.0);
}

TEST(SplitHalfConsistencyTest, IsDeterministicAndSeedDependent) {
  AttributionMatrix m(40, 5);
  std::vector<int> groups;
  for (int i = 0; i < 40; ++i) {
    for (int j = 0; j < 5; ++j) m.row(i)[j] = std::fmod(1.7 * i + 3.1 * j * j, 5.0);
    groups.push_back(i / 4);
  }
  const auto a = splitHalfConsistency(m, groups, 20, 3);
  const auto b = splitHalfConsistency(m, groups, 20, 3);
  const auto c = splitHalfConsistency(m, groups, 20, 4);
  EXPECT_EQ(a.spearman, b.spearman);
  EXPECT_NE(a.spearman, c.spearman);
  EXPECT_GT(a.std, 0.0);
}

TEST(SplitHalfConsistencyTest, RejectsBadInput) {
  AttributionMatrix m(4, 2);
  EXPECT_THROW(splitHalfConsistency(m, std::vector<int>{0, 1, 2}), std::invalid_argument);
  EXPECT_THROW(splitHalfConsistency(m, std::vector<int>{0, 0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(splitHalfConsistency(m, std::vector<int>{0, 1, 0, 1}, 0), std::invalid_argument);
  AttributionMatrix one(2, 1);
  EXPECT_THROW(splitHalfConsistency(one, std::vector<int>{0, 1}), std::invalid_argument);
}

}  // namespace
}  // namespace utm::xai
