#include "xai/sampling.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

namespace utm::xai {
namespace {

TEST(SamplingTest, PermutationIsDeterministicAndComplete) {
  const auto a = randomPermutation(50, 123);
  const auto b = randomPermutation(50, 123);
  const auto c = randomPermutation(50, 124);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  auto sorted = a;
  std::sort(sorted.begin(), sorted.end());
  std::vector<int> iota(50);
  std::iota(iota.begin(), iota.end(), 0);
  EXPECT_EQ(sorted, iota);
}

TEST(SamplingTest, SampleIndices) {
  EXPECT_EQ(sampleIndices(3, 10, 1), (std::vector<int>{0, 1, 2}));
  const auto s = sampleIndices(100, 10, 5);
  ASSERT_EQ(s.size(), 10u);
  EXPECT_TRUE(std::is_sorted(s.begin(), s.end()));
  EXPECT_EQ(std::adjacent_find(s.begin(), s.end()), s.end());
  EXPECT_EQ(s, sampleIndices(100, 10, 5));
}

TEST(SamplingTest, UniformIndexCoversRange) {
  std::mt19937_64 rng(9);
  std::vector<int> hits(7, 0);
  for (int i = 0; i < 7000; ++i) hits[uniformIndex(rng, 7)]++;
  for (int h : hits) EXPECT_GT(h, 800);
}

}  // namespace
}  // namespace utm::xai
