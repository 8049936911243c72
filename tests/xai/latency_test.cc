#include "xai/latency.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "tests/xai/test_models.h"

namespace utm::xai {
namespace {

TEST(LatencyTest, CountsWarmupAndTrials) {
  int calls = 0;
  int first_timed = -1;
  const Latency l = measureLatency(
      [&](int i) {
        if (calls == 100) first_timed = i;
        ++calls;
      },
      100, 1000);
  EXPECT_EQ(calls, 1100);
  EXPECT_EQ(first_timed, 100);
  EXPECT_EQ(l.warmup, 100);
  EXPECT_EQ(l.trials, 1000);
  EXPECT_LE(l.min_us, l.median_us);
  EXPECT_LE(l.median_us, l.p99_us);
  EXPECT_LE(l.p99_us, l.max_us);
  EXPECT_THROW(measureLatency([](int) {}, -1, 10), std::invalid_argument);
  EXPECT_THROW(measureLatency([](int) {}, 0, 0), std::invalid_argument);
}

TEST(LatencyTest, MeasuresASleep) {
  const Latency l = measureLatency(
      [](int) { std::this_thread::sleep_for(std::chrono::microseconds(200)); }, 2, 20);
  EXPECT_GE(l.mean_us, 200.0);
  EXPECT_NEAR(l.decision_rate_hz, 1e6 / l.mean_us, 1e-9);
  EXPECT_TRUE(l.real_time);
}

TEST(LatencyTest, PolicyLatencyIsPositive) {
  const testing::TanhMlp m(36, 64, 6, 3);
  const auto decisions = testing::syntheticDecisions(m, 1, 10, 1);
  const Latency l = policyLatency(m, decisions);
  EXPECT_GT(l.mean_us, 0.0);
  EXPECT_GT(l.decision_rate_hz, 10.0);
  EXPECT_THROW(policyLatency(m, std::vector<Decision>{}), std::invalid_argument);
}

}  // namespace
}  // namespace utm::xai
