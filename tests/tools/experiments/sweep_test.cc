#include "tools/experiments/sweep.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <string>

#include "scenarios/scenario_error.h"

namespace utm::experiments {
namespace {

const std::string kSrc = UTM_SOURCE_DIR;

SweepConfig smallSweep(int threads) {
  SweepConfig c;
  c.corridor = kSrc + "/scenarios/regression/corridor_07_f16.corridor.pbtxt";
  c.densities = {4, 8, 12};
  c.seeds = 2;
  c.modes = {policy::AvoidanceMode::kMvp, policy::AvoidanceMode::kNone};
  c.interceptors = policy::InterceptorMode::kPursuit;
  c.threads = threads;
  return c;
}

std::string csvOf(const SweepResult& r) {
  std::ostringstream s;
  writeSweepCsv(r, s);
  return s.str();
}

TEST(SweepTest, ResultsAreIdenticalAtOneAndTwoThreads) {
  int reports = 0;
  const SweepResult one = runSweep(smallSweep(1), [&](const SweepJobReport& j) {
    ++reports;
    EXPECT_EQ(j.total, 12u);  // 3 densities x 2 seeds x 2 controllers
    EXPECT_GE(j.result->drones, 1);
  });
  EXPECT_EQ(reports, 12);
  const SweepResult two = runSweep(smallSweep(2));
  const std::string a = csvOf(one), b = csvOf(two);
  EXPECT_EQ(a, b);
  // 3 densities x 2 controllers + header.
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 7);
  EXPECT_NE(a.find("intrusion_prevention_rate"), std::string::npos);
  EXPECT_EQ(sweepJson(one).dump(), sweepJson(two).dump());
  ASSERT_EQ(one.rows.size(), 6u);
  EXPECT_EQ(one.rows[0].density, 4);
  EXPECT_EQ(one.rows[1].mode, policy::AvoidanceMode::kNone);
  EXPECT_EQ(sweepJson(one)["policy"], "");  // no Hero flown
}

TEST(SweepTest, DefaultControllersAreHeroMvpAndNone) {
  SweepConfig c = smallSweep(1);
  c.densities = {2};
  c.seeds = 1;
  c.modes.clear();
  c.policy = kSrc + "/policy/hero_corridor.ckpt";
  const SweepResult r = runSweep(c);
  ASSERT_EQ(r.rows.size(), 3u);
  EXPECT_EQ(r.rows[0].mode, policy::AvoidanceMode::kHero);
  EXPECT_GT(r.rows[0].xai.decisions, 0);
  EXPECT_GE(r.rows[0].xai.transparency, 0.0);
  EXPECT_LE(r.rows[0].xai.transparency, 1.0);
}

TEST(SweepTest, RejectsBadInput) {
  SweepConfig c = smallSweep(1);
  c.densities = {4};
  SweepConfig missing = c;
  missing.corridor = "/nonexistent.pbtxt";
  EXPECT_THROW(runSweep(missing), scenario::ScenarioError);
  SweepConfig zero = c;
  zero.densities = {4, 0};
  EXPECT_THROW(runSweep(zero), std::invalid_argument);
  SweepConfig no_adversary = c;
  no_adversary.interceptors = policy::InterceptorMode::kPolicy;
  no_adversary.adversary_policy = "/nonexistent.ckpt";
  EXPECT_THROW(runSweep(no_adversary), std::invalid_argument);
  // A Hero checkpoint is not an Adversary policy.
  SweepConfig wrong_role = no_adversary;
  wrong_role.adversary_policy = kSrc + "/policy/paper/hero_scenario2.ckpt";
  EXPECT_THROW(runSweep(wrong_role), std::invalid_argument);
  SweepConfig no_hero = c;
  no_hero.modes = {policy::AvoidanceMode::kHero};
  no_hero.policy = "/nonexistent.ckpt";
  EXPECT_THROW(runSweep(no_hero), std::invalid_argument);
}

}  // namespace
}  // namespace utm::experiments

namespace utm::experiments {
namespace {

TEST(SweepTest, OrcaRunsAndEveryControllerPublishesItsParameters) {
  SweepConfig c = smallSweep(1);
  c.densities = {6};
  c.seeds = 1;
  c.modes = {policy::AvoidanceMode::kOrca, policy::AvoidanceMode::kMvp,
             policy::AvoidanceMode::kMvpMoves};
  const SweepResult r = runSweep(c);
  ASSERT_EQ(r.rows.size(), 3u);
  EXPECT_EQ(r.rows[0].mode, policy::AvoidanceMode::kOrca);
  const nlohmann::json j = sweepJson(r);
  const nlohmann::json& orca = j["parameters"]["orca"];
  EXPECT_DOUBLE_EQ(orca["time_horizon_s"].get<double>(), j["parameters"]["mvp"]["lookahead_s"]);
  EXPECT_DOUBLE_EQ(orca["sensing_range_m"].get<double>(),
                   j["parameters"]["mvp"]["sensing_range_m"].get<double>());
  EXPECT_GE(orca["max_neighbors"].get<int>(), 10);
  EXPECT_EQ(j["parameters"]["mvp"]["velocity_commands"], 1.0);
  EXPECT_EQ(j["parameters"]["mvp-moves"]["velocity_commands"], 0.0);
  EXPECT_TRUE(j["parameters"]["mvp-moves"].contains("move_delta_m"));
  std::ostringstream csv;
  writeSweepParametersCsv(r, csv);
  EXPECT_EQ(csv.str().rfind("controller,parameter,value\n", 0), 0u);
  EXPECT_NE(csv.str().find("orca,zone_radius_m,11\n"), std::string::npos);
}

}  // namespace
}  // namespace utm::experiments
