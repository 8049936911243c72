#include "tools/experiments/sweep.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>

#include "policy/checkpoint.h"
#include "scenarios/scenario_error.h"
#include "utm/intruder_observation.h"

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
  EXPECT_EQ(sweepJson(one)["format_version"], kSweepFormatVersion);
}

TEST(SweepTest, DefaultControllersAreTheFleetPolicyMvpAndNone) {
  SweepConfig c = smallSweep(1);
  c.densities = {2};
  c.seeds = 1;
  c.modes.clear();
  c.fleet_policy = kSrc + "/policy/hero_fleet.ckpt";
  const SweepResult r = runSweep(c);
  ASSERT_EQ(r.rows.size(), 3u);
  EXPECT_EQ(r.rows[0].mode, policy::AvoidanceMode::kFleet);
  EXPECT_EQ(r.rows[1].mode, policy::AvoidanceMode::kMvp);
  EXPECT_EQ(r.rows[2].mode, policy::AvoidanceMode::kNone);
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
  // Two billion seeds: refused before any work (it used to end in std::bad_alloc).
  SweepConfig huge = c;
  huge.seeds = 2'000'000'000;
  try {
    runSweep(huge);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("runs, more than"), std::string::npos) << e.what();
  }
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

namespace utm::experiments {
namespace {

// 2 densities x 3 seeds x {none, mvp} on a small regression corridor.
SweepConfig intervalSweep(int threads) {
  SweepConfig c = smallSweep(threads);
  c.densities = {6, 12};
  c.seeds = 3;
  c.modes = {policy::AvoidanceMode::kNone, policy::AvoidanceMode::kMvp};
  return c;
}

TEST(SweepTest, IntervalsSummariseThePerSeedRuns) {
  const SweepResult r = runSweep(intervalSweep(1));
  ASSERT_EQ(r.rows.size(), 4u);
  ASSERT_EQ(r.runs.size(), 12u);
  EXPECT_TRUE(r.dep_reference);
  const nlohmann::json j = sweepJson(r);
  ASSERT_EQ(j["runs"].size(), 12u);
  for (const SweepRow& row : r.rows) {
    for (const auto& [name, m] : row.metrics) {
      if (!std::isfinite(m.mean)) continue;
      SCOPED_TRACE(name);
      // The row's mean and interval are those of its three runs.
      std::vector<double> v;
      for (const SweepRun& run : r.runs) {
        if (run.density != row.density || run.mode != row.mode) continue;
        for (const auto& [k, x] : run.metrics) {
          if (k == name) v.push_back(x);
        }
      }
      ASSERT_EQ(v.size(), 3u);
      const MeanInterval expect = meanInterval(v);
      EXPECT_DOUBLE_EQ(m.mean, expect.mean);
      EXPECT_DOUBLE_EQ(m.lo, expect.lo);
      EXPECT_DOUBLE_EQ(m.hi, expect.hi);
      EXPECT_LE(m.lo, m.mean);
      EXPECT_LE(m.mean, m.hi);
    }
    const std::string controller = policy::avoidanceModeName(row.mode);
    const nlohmann::json* jrow = nullptr;
    for (const auto& x : j["rows"]) {
      if (x["density"] == row.density && x["controller"] == controller) jrow = &x;
    }
    ASSERT_NE(jrow, nullptr);
    EXPECT_DOUBLE_EQ((*jrow)["collisions"].get<double>(), row.metric("collisions").mean);
    EXPECT_DOUBLE_EQ((*jrow)["conflicts_ci"][0].get<double>(), row.metric("conflicts").lo);
    EXPECT_DOUBLE_EQ((*jrow)["conflicts_ci"][1].get<double>(), row.metric("conflicts").hi);
    // Flight hours and the window.
    EXPECT_GT(row.metric("flight_hours").mean, 0.0);
    EXPECT_GT(row.metric("steady_flight_hours").mean, 0.0);
    EXPECT_LE(row.metric("steady_flight_hours").mean, row.metric("flight_hours").mean);
  }
  for (const SweepRun& run : r.runs) {
    std::map<std::string, double> m(run.metrics.begin(), run.metrics.end());
    EXPECT_LE(m["steady_conflicts"], m["conflicts"]);
    EXPECT_LE(m["steady_loss_events"], m["loss_events"]);
    EXPECT_LE(m["steady_nmac_events"], m["nmac_events"]);
    EXPECT_LE(m["steady_collisions"], m["collisions"]);
    EXPECT_LE(m["steady_los_pair_time_s"], m["los_pair_time_s"] + 1e-9);
    EXPECT_LE(m["steady_flights_ended"], m["flights_ended"]);
    EXPECT_GT(m["flight_hours"], 0.0);
    EXPECT_NEAR(m["collisions_per_flight_hour"] * m["flight_hours"], m["collisions"], 1e-9);
    EXPECT_GE(m["multi_conflict_share"], 0.0);
    EXPECT_LE(m["multi_conflict_share"], 1.0);
    // The cooperative flights' rates: a subset of the flights, a pair event counted for each
    // cooperative flight in it.
    EXPECT_GT(m["coop_flights_ended"], 0.0);
    EXPECT_LE(m["coop_flights_ended"], m["flights_ended"]);
    EXPECT_LE(m["coop_collisions_per_flight"] * m["coop_flights_ended"],
              2.0 * m["collisions"] + 1e-9);
    EXPECT_LE(m["coop_los_per_flight"] * m["coop_flights_ended"], 2.0 * m["loss_events"] + 1e-9);
    EXPECT_GE(m["coop_goal_rate"], 0.0);
    EXPECT_LE(m["coop_goal_rate"], 1.0);
    if (run.mode == policy::AvoidanceMode::kNone) {
      EXPECT_GT(m["coop_los_per_flight"], 0.0)
          << "no avoidance: cooperative flights lose separation";
    }
    if (run.mode == policy::AvoidanceMode::kNone) {
      ASSERT_GT(m["conflicts"], 0.0);
      EXPECT_EQ(m["dep"], 0.0);
    }
  }
  // DEP of mvp: against the none run of the same density and seed (runs: density, seed, mode).
  for (std::size_t k = 0; k < r.runs.size(); k += 2) {
    std::map<std::string, double> none(r.runs[k].metrics.begin(), r.runs[k].metrics.end());
    std::map<std::string, double> mvp(r.runs[k + 1].metrics.begin(), r.runs[k + 1].metrics.end());
    ASSERT_EQ(r.runs[k].seed, r.runs[k + 1].seed);
    EXPECT_DOUBLE_EQ(mvp["dep"], (mvp["conflicts"] - none["conflicts"]) / none["conflicts"]);
  }
}

TEST(SweepTest, IntervalOutputsAreIdenticalAtOneAndTwoThreads) {
  const SweepResult one = runSweep(intervalSweep(1));
  const SweepResult two = runSweep(intervalSweep(2));
  EXPECT_EQ(csvOf(one), csvOf(two));
  EXPECT_EQ(sweepJson(one).dump(), sweepJson(two).dump());
  std::ostringstream a, b;
  writeSweepRunsCsv(one, a);
  writeSweepRunsCsv(two, b);
  const std::string runs = a.str();
  EXPECT_EQ(runs, b.str());
  EXPECT_EQ(std::count(runs.begin(), runs.end(), '\n'), 13);  // header + 12 runs
  const std::string csv = csvOf(one);
  EXPECT_NE(csv.find(",collisions_per_flight,collisions_per_flight_lo,collisions_per_flight_hi,"),
            std::string::npos);
}

TEST(SweepTest, WithoutNoneTheDominoEffectIsUndefinedAndOneSeedHasNoInterval) {
  SweepConfig c = intervalSweep(1);
  c.densities = {6};
  c.seeds = 1;
  c.modes = {policy::AvoidanceMode::kMvp};
  const SweepResult r = runSweep(c);
  EXPECT_FALSE(r.dep_reference);
  EXPECT_TRUE(std::isnan(r.rows[0].metric("dep").mean));
  EXPECT_TRUE(std::isnan(r.rows[0].metric("collisions").lo));
  EXPECT_TRUE(std::isfinite(r.rows[0].metric("collisions").mean));
  const nlohmann::json j = sweepJson(r);
  EXPECT_TRUE(j["dep_reference"].is_null());
  EXPECT_TRUE(j["rows"][0]["collisions_ci"].is_null());
  EXPECT_NE(csvOf(r).find(",,"), std::string::npos);  // empty interval cells
  SweepConfig bad = c;
  bad.steady_fraction = 0.0;
  EXPECT_THROW(runSweep(bad), std::invalid_argument);
  bad.steady_fraction = 1.5;
  EXPECT_THROW(runSweep(bad), std::invalid_argument);
}

TEST(SweepTest, StandardProtocolPassesAThousandFlights) {
  const SweepConfig p = standardProtocol("x.pbtxt");
  EXPECT_GE(p.densities.size(), 6u);
  EXPECT_GE(p.densities.back(), 1000);
  EXPECT_GE(p.seeds, 10);
  EXPECT_EQ(p.modes.size(), 6u);
  EXPECT_EQ(p.modes.front(), policy::AvoidanceMode::kNone);
  EXPECT_NE(std::find(p.modes.begin(), p.modes.end(), policy::AvoidanceMode::kFleet),
            p.modes.end());
}

}  // namespace
}  // namespace utm::experiments

namespace utm::experiments {
namespace {

// A random set-network fleet policy with K = 2, saved where the sweep can load it.
std::string randomFleetPolicy() {
  policy::SetNetShape shape;
  shape.own_dim = kFleetOwnDim;
  shape.intruder_dim = kFleetIntruderDim;
  shape.max_intruders = 2;
  shape.embed = 8;
  shape.attention_hidden = 4;
  shape.trunk = {16};
  shape.outputs = 6;
  policy::Checkpoint ck;
  ck.set_policy = policy::IntruderSetNet<float>::orthogonal(shape, 1.4, 0.5, 3);
  shape.outputs = 1;
  ck.set_value = policy::IntruderSetNet<float>::orthogonal(shape, 1.4, 1.0, 4);
  ck.normalizer = policy::Normalizer(shape.inputDim());
  const std::string path = ::testing::TempDir() + "/sweep_fleet_policy.ckpt";
  policy::saveCheckpoint(path, ck);
  return path;
}

TEST(SweepTest, FleetAndHybridFlyTheSetNetworkPolicy) {
  SweepConfig c = smallSweep(1);
  c.densities = {8};
  c.seeds = 1;
  c.modes = {policy::AvoidanceMode::kFleet, policy::AvoidanceMode::kHybrid,
             policy::AvoidanceMode::kNone};
  c.fleet_policy = randomFleetPolicy();
  const SweepResult r = runSweep(c);
  ASSERT_EQ(r.rows.size(), 3u);
  const nlohmann::json j = sweepJson(r);
  EXPECT_EQ(j["fleet_policy"], c.fleet_policy);
  EXPECT_EQ(j["parameters"]["fleet"]["max_intruders"], 2.0);
  EXPECT_TRUE(j["parameters"]["hybrid"].contains("shield_time_to_loss_s"));
  EXPECT_DOUBLE_EQ(j["parameters"]["fleet"]["guard_keep_out_m"].get<double>(),
                   1.1 * j["parameters"]["fleet"]["collision_radius_m"].get<double>() +
                       j["parameters"]["fleet"]["move_delta_m"].get<double>());
  for (const auto& row : j["rows"]) EXPECT_GT(row["flights_ended"].get<double>(), 0.0);
  // The guard overrides some of the random policy's moves; none is not guarded.
  for (int k = 0; k < 2; ++k) {
    const double g = j["rows"][k]["guard_override_share"].get<double>();
    EXPECT_TRUE(g >= 0.0 && g <= 1.0) << g;
  }
  EXPECT_TRUE(j["rows"][2]["guard_override_share"].is_null());
  // The hybrid differs from the fleet policy only through its shield: both must have flown.
  EXPECT_EQ(j["rows"][0]["controller"], "fleet");
  EXPECT_EQ(j["rows"][1]["controller"], "hybrid");
  // Their decisions are explained, with the per-intruder attribution.
  for (int k = 0; k < 2; ++k) {
    const nlohmann::json& row = j["rows"][k];
    EXPECT_GT(row["xai_decisions"].get<int>(), 0);
    const double t = row["decision_transparency"].get<double>();
    EXPECT_TRUE(t >= 0.0 && t <= 1.0) << t;
    const double a = row["attention_first_intruder"].get<double>();
    EXPECT_TRUE(a > 0.0 && a <= 1.0) << a;
    const double top = row["top_attention_first_intruder"].get<double>();
    EXPECT_TRUE(top >= 0.0 && top <= 1.0) << top;
  }
  EXPECT_FALSE(j["rows"][2].contains("xai_decisions"));
}

TEST(SweepTest, FleetControllerNeedsAFleetPolicy) {
  SweepConfig c = smallSweep(1);
  c.densities = {4};
  c.seeds = 1;
  c.modes = {policy::AvoidanceMode::kFleet};
  c.fleet_policy = "/nonexistent.ckpt";
  EXPECT_THROW(runSweep(c), std::invalid_argument);
  c.fleet_policy = kSrc + "/policy/hero_corridor.ckpt";  // an MLP Hero
  try {
    runSweep(c);
    FAIL() << "an MLP checkpoint was accepted as a fleet policy";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not a fleet policy"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace utm::experiments
