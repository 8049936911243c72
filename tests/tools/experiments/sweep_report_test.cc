#include "tools/experiments/sweep_report.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>

namespace utm::experiments {
namespace {

using policy::AvoidanceMode;

// A result with one metric value per row: every headline metric gets the same interval.
SweepRow row(int density, AvoidanceMode mode, double mean, double lo, double hi) {
  SweepRow r;
  r.density = density;
  r.mode = mode;
  for (const std::string& name : sweepMetricNames()) {
    r.metrics.emplace_back(name, MeanInterval{mean, lo, hi, 3});
  }
  return r;
}

SweepResult twoDensities() {
  SweepResult res;
  res.config.corridor = "c.pbtxt";
  res.config.densities = {10, 20};
  res.config.seeds = 3;
  res.config.modes = {AvoidanceMode::kNone, AvoidanceMode::kMvp, AvoidanceMode::kOrca};
  res.dep_reference = true;
  // Density 10: mvp's interval is disjoint from the others'.
  res.rows.push_back(row(10, AvoidanceMode::kNone, 5.0, 4.5, 5.5));
  res.rows.push_back(row(10, AvoidanceMode::kMvp, 1.0, 0.5, 1.5));
  res.rows.push_back(row(10, AvoidanceMode::kOrca, 3.0, 2.0, 4.0));
  // Density 20: orca best, overlapping mvp, disjoint from none.
  res.rows.push_back(row(20, AvoidanceMode::kNone, 9.0, 8.0, 10.0));
  res.rows.push_back(row(20, AvoidanceMode::kMvp, 2.5, 1.5, 3.5));
  res.rows.push_back(row(20, AvoidanceMode::kOrca, 2.0, 1.0, 3.0));
  return res;
}

const HeadlineMetric kCollisions{"collisions_per_flight", "collisions / flight", true};
const HeadlineMetric kGoal{"goal_rate", "goal rate", false};

TEST(SweepReportTest, BestWinsOnlyWithDisjointIntervals) {
  const SweepResult res = twoDensities();
  const Verdict a = verdict(res, 10, kCollisions);
  EXPECT_TRUE(a.defined);
  EXPECT_TRUE(a.intervals);
  EXPECT_EQ(a.best, AvoidanceMode::kMvp);
  EXPECT_TRUE(a.tied.empty());
  const Verdict b = verdict(res, 20, kCollisions);
  EXPECT_EQ(b.best, AvoidanceMode::kOrca);
  ASSERT_EQ(b.tied.size(), 1u);
  EXPECT_EQ(b.tied[0], AvoidanceMode::kMvp);
  // Higher is better: none has the largest value, but it is the reference, not a contender;
  // orca is best among the resolvers.
  EXPECT_EQ(verdict(res, 10, kGoal).best, AvoidanceMode::kOrca);
  EXPECT_TRUE(verdict(res, 10, kGoal).tied.empty());
}

TEST(SweepReportTest, NoneIsRankedWhenItIsTheOnlyController) {
  SweepResult res;
  res.config.densities = {10};
  res.config.seeds = 3;
  res.config.modes = {AvoidanceMode::kNone};
  res.rows.push_back(row(10, AvoidanceMode::kNone, 5.0, 4.5, 5.5));
  EXPECT_EQ(verdict(res, 10, kGoal).best, AvoidanceMode::kNone);
  EXPECT_TRUE(verdict(res, 10, kGoal).defined);
}

TEST(SweepReportTest, OneSeedHasNoVerdictOnIntervals) {
  SweepResult res = twoDensities();
  for (SweepRow& r : res.rows) {
    for (auto& [k, m] : r.metrics) m.lo = m.hi = NAN;
  }
  const Verdict v = verdict(res, 20, kCollisions);
  EXPECT_EQ(v.best, AvoidanceMode::kOrca);
  EXPECT_FALSE(v.intervals);
  EXPECT_TRUE(v.tied.empty());
  std::ostringstream out;
  writeSweepReport(res, out);
  EXPECT_NE(out.str().find("**orca** (no interval)"), std::string::npos);
}

TEST(SweepReportTest, ReportHasARowPerDensity) {
  std::ostringstream out;
  writeSweepReport(twoDensities(), out);
  const std::string md = out.str();
  EXPECT_NE(md.find("| 10 | "), std::string::npos);
  EXPECT_NE(md.find("| 20 | "), std::string::npos);
  EXPECT_NE(md.find("**mvp** wins"), std::string::npos);
  EXPECT_NE(md.find("**orca** tied with mvp"), std::string::npos);
  EXPECT_NE(md.find("## 10 flights"), std::string::npos);
  EXPECT_NE(md.find("## 20 flights"), std::string::npos);
  EXPECT_NE(md.find("1 [0.5, 1.5]"), std::string::npos);
  EXPECT_EQ(md.find("DEP) is undefined"), std::string::npos);
}

TEST(SweepReportTest, HostileCorridorPathIsShownLiterally) {
  SweepResult res = twoDensities();
  res.config.corridor = "a`b``|*<&>\nc.pbtxt";
  std::ostringstream out;
  writeSweepReport(res, out);
  EXPECT_NE(out.str().find("Corridor ```a`b``\\|*<&>\\nc.pbtxt```, 3 seed(s)"), std::string::npos)
      << out.str();
}

}  // namespace
}  // namespace utm::experiments
