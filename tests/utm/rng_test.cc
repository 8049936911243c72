#include "utm/rng.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <vector>

namespace utm {
namespace {

TEST(RngTest, EngineIsTheStandardMt19937_64) {
  // The C++ standard fixes the 10000th output of a default-seeded (5489) mt19937_64.
  Rng rng(5489);
  std::uint64_t x = 0;
  for (int k = 0; k < 10000; ++k) x = rng.next();
  EXPECT_EQ(x, 9981545732273789042ULL);
}

TEST(RngTest, UniformUsesTheTop53Bits) {
  Rng a(42), b(42);
  for (int k = 0; k < 100; ++k) {
    const double want = static_cast<double>(b.next() >> 11) / 9007199254740992.0;  // 2^53
    EXPECT_EQ(a.uniform(), want);
  }
}

TEST(RngTest, RangesAndMoments) {
  Rng rng(3);
  double sum = 0, sum2 = 0;
  constexpr int kN = 200000;
  for (int k = 0; k < kN; ++k) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    const double w = rng.uniform(-2.0, 5.0);
    ASSERT_GE(w, -2.0);
    ASSERT_LT(w, 5.0);
    ASSERT_LT(rng.below(7), 7u);
    const double z = rng.normal();
    sum += z;
    sum2 += z * z;
  }
  // Standard normal: mean 0 (s.e. 0.0022), variance 1 (s.e. 0.0032) for this fixed seed.
  EXPECT_NEAR(sum / kN, 0.0, 0.01);
  EXPECT_NEAR(sum2 / kN, 1.0, 0.015);
  EXPECT_EQ(rng.below(1), 0u);
}

TEST(RngTest, NormalIsThePolarMethodWithASpare) {
  // Reproduce the documented Marsaglia polar method from the raw uniform stream.
  Rng rng(11), ref(11);
  for (int pair = 0; pair < 50; ++pair) {
    double u, v, s;
    do {
      u = 2.0 * ref.uniform() - 1.0;
      v = 2.0 * ref.uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    EXPECT_EQ(rng.normal(), u * f);
    EXPECT_EQ(rng.normal(), v * f);
  }
}

TEST(RngTest, NormalWithMeanAndSigma) {
  Rng a(5), b(5);
  for (int k = 0; k < 10; ++k) EXPECT_DOUBLE_EQ(a.normal(3.0, 0.5), 3.0 + 0.5 * b.normal());
  Rng c(5);
  EXPECT_EQ(c.normal(2.0, 0.0), 2.0);
}

TEST(RngTest, SameSeedSameStreamOtherSeedOtherStream) {
  Rng a(123), b(123), c(124);
  std::vector<double> xa, xb, xc;
  for (int k = 0; k < 64; ++k) {
    xa.push_back(a.normal());
    xb.push_back(b.normal());
    xc.push_back(c.normal());
  }
  EXPECT_EQ(xa, xb);
  EXPECT_NE(xa, xc);
}

TEST(RngTest, DeriveSeedIsSplitMix64) {
  // SplitMix64 reference outputs for state 0: the first two values of the generator.
  EXPECT_EQ(deriveSeed(0, 0), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(deriveSeed(0, 1), 0x6E789E6AA1B965F4ULL);
  // mix(42 + 8 * golden), computed independently.
  EXPECT_EQ(deriveSeed(42, 7), 14769051326987775908ULL);
}

TEST(RngTest, DerivedSeedsAreDistinct) {
  std::set<std::uint64_t> seen;
  for (std::uint64_t base : {0ULL, 1ULL, 2ULL, 1000ULL}) {
    for (std::uint64_t k = 0; k < 256; ++k) seen.insert(deriveSeed(base, k));
  }
  EXPECT_EQ(seen.size(), 4u * 256u);
  EXPECT_EQ(deriveSeed(9, 3), deriveSeed(9, 3));
}

TEST(RngTest, CounterNormalStaysWithinItsBound) {
  // The bound is the Box-Muller radius at the smallest non-zero uniform, 2^-53.
  EXPECT_GE(kCounterNormalMax, std::sqrt(-2.0 * std::log(std::ldexp(1.0, -53))));
  EXPECT_LT(kCounterNormalMax, 8.5717 + 1e-4);
  double largest = 0.0;
  for (std::uint64_t c = 0; c < 1'000'000; ++c) {
    largest = std::max(largest, std::abs(counterNormal(12345, c)));
  }
  EXPECT_LE(largest, kCounterNormalMax);
  EXPECT_GT(largest, 4.0);  // a million draws reach the tails
}

}  // namespace
}  // namespace utm
