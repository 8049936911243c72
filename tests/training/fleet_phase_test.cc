#include "training/fleet_phase.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "policy/checkpoint.h"

namespace utm::training {
namespace {

const std::string kSrc = UTM_SOURCE_DIR;

// A small version of `utm train --phase fleet`: one stock-like corridor and one generated shape.
FleetPhasePlan smallPlan() {
  FleetPhasePlan p;
  p.corridors = {kSrc + "/scenarios/regression/corridor_07_f16.corridor.pbtxt"};
  p.generated = 1;
  p.densities = {6, 10};
  p.pool = 4;
  p.clone_episodes = 2;
  p.updates = 2;
  p.checkpoint_every = 1;
  p.output = ::testing::TempDir() + "/fleet_phase_test.ckpt";
  p.log_csv = ::testing::TempDir() + "/fleet_phase_test.csv";
  p.ppo.observation.max_intruders = 2;
  p.ppo.embed = 8;
  p.ppo.attention_hidden = 4;
  p.ppo.trunk = {16};
  p.ppo.episode_steps = 80;
  p.ppo.minibatch_size = 256;
  p.ppo.clone_epochs = 2;
  return p;
}

TEST(FleetPhaseTest, PoolCyclesShapesThenDensities) {
  const std::vector<Fleet> pool = buildFleetPool(smallPlan());
  ASSERT_EQ(pool.size(), 4u);
  // Fleets 0 and 2 share the corridor file and fly 6 and 10 flights (plus partners etc.).
  EXPECT_LT(pool[0].size(), pool[2].size());
  EXPECT_NE(pool[0].world.airspace.hi, pool[1].world.airspace.hi);  // the generated shape
  FleetPhasePlan bad = smallPlan();
  bad.densities = {0};
  EXPECT_THROW(buildFleetPool(bad), std::invalid_argument);
}

TEST(FleetPhaseTest, TrainsAndWritesAFleetCheckpointWithProvenance) {
  const FleetPhasePlan plan = smallPlan();
  int ppo_reports = 0;
  const FleetPhaseResult r = trainFleetPhase(plan, 5, "utm train --phase fleet (test)", "abc123",
                                             [&](const FleetPhaseProgress& p) {
                                               if (p.stage == "ppo") ++ppo_reports;
                                             });
  EXPECT_EQ(r.pool_fleets, 4);
  EXPECT_EQ(r.updates, 2u);
  EXPECT_EQ(ppo_reports, 2);
  EXPECT_GT(r.clone_samples, 0);
  const policy::Checkpoint ck = policy::loadCheckpoint(plan.output);
  ASSERT_TRUE(ck.isSetNetwork());
  EXPECT_EQ(ck.set_policy->maxIntruders(), 2);
  EXPECT_EQ(ck.provenance.phase, "fleet");
  EXPECT_EQ(ck.provenance.seed, 5u);
  EXPECT_EQ(ck.provenance.git_commit, "abc123");
  ASSERT_EQ(ck.provenance.rounds.size(), 2u);  // clone, then the PPO updates
  EXPECT_EQ(ck.provenance.rounds[0].rfind("clone mvp-moves", 0), 0u);
  EXPECT_EQ(static_cast<int>(ck.features.size()), ck.obsDim());
  std::ifstream log(plan.log_csv);
  std::string line;
  int lines = 0;
  while (std::getline(log, line)) ++lines;
  EXPECT_EQ(lines, 3);  // header + one line per update
}

}  // namespace
}  // namespace utm::training
