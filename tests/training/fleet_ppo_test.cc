#include "training/fleet_ppo.h"

#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "policy/fleet_actor.h"
#include "policy/fleet_controller.h"
#include "tests/utm/fleet_worlds.h"

namespace utm::training {
namespace {

using testing::addCruiser;
using testing::emptyFleet;

// Crossing and head-on traffic of six cooperative drones and two non-cooperative ones.
std::shared_ptr<const std::vector<Fleet>> smallPool() {
  std::vector<Fleet> pool;
  for (int v = 0; v < 2; ++v) {
    Fleet f = emptyFleet(Aabb{Vec3(-200, -200, 0), Vec3(200, 200, 60)}, 150);
    const double o = 5.0 * v;
    addCruiser(f, "a", FlightKind::kCooperative, Vec3(-60, o, 20), Vec3(80, o, 20));
    addCruiser(f, "b", FlightKind::kCooperative, Vec3(60, 0, 20), Vec3(-80, 0, 20));
    addCruiser(f, "c", FlightKind::kCooperative, Vec3(0, -60, 20), Vec3(0, 80, 20));
    addCruiser(f, "d", FlightKind::kCooperative, Vec3(o, 60, 21), Vec3(o, -80, 21));
    addCruiser(f, "e", FlightKind::kCooperative, Vec3(-50, -50, 22), Vec3(60, 60, 22), 5);
    addCruiser(f, "f", FlightKind::kCooperative, Vec3(50, -50, 19), Vec3(-60, 60, 19), 5);
    addCruiser(f, "g", FlightKind::kNonCooperative, Vec3(-40, 40, 20), Vec3(60, -60, 20));
    addCruiser(f, "h", FlightKind::kNonCooperative, Vec3(40, 40, 20), Vec3(-60, -60, 20), 3);
    pool.push_back(std::move(f));
  }
  return std::make_shared<const std::vector<Fleet>>(std::move(pool));
}

FleetPpoConfig tinyConfig(int threads) {
  FleetPpoConfig c;
  c.observation.max_intruders = 3;
  c.embed = 8;
  c.attention_hidden = 4;
  c.trunk = {16};
  c.episode_steps = 60;
  c.episodes_per_update = 2;
  c.minibatch_size = 128;
  c.clone_minibatch = 64;
  c.clone_epochs = 3;
  c.threads = threads;
  c.seed = 7;
  return c;
}

std::vector<float> weightsAfter(int threads) {
  FleetPpoTrainer t(smallPool(), tinyConfig(threads));
  t.clone(policy::AvoidanceMode::kMvpMoves, 2);
  t.train(2);
  std::vector<float> w(t.policyNet().params().begin(), t.policyNet().params().end());
  w.insert(w.end(), t.valueNet().params().begin(), t.valueNet().params().end());
  for (const double m : t.normalizer().mean()) w.push_back(static_cast<float>(m));
  return w;
}

TEST(FleetPpoTest, SameWeightsOnOneAndTwoThreads) {
  const std::vector<float> a = weightsAfter(1);
  const std::vector<float> b = weightsAfter(2);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a, b);
}

// A formation pair 3 m apart (a strafe toward the partner ends inside the guard's keep-out)
// beside the crossing traffic of smallPool.
std::shared_ptr<const std::vector<Fleet>> formationPool() {
  std::vector<Fleet> pool = *smallPool();
  for (Fleet& f : pool) {
    const int a =
        addCruiser(f, "p", FlightKind::kCooperative, Vec3(-60, -30, 25), Vec3(80, -30, 25));
    const int b =
        addCruiser(f, "q", FlightKind::kCooperative, Vec3(-60, -27, 25), Vec3(80, -27, 25));
    f.partner[a] = b;
    f.partner[b] = a;
  }
  return std::make_shared<const std::vector<Fleet>>(std::move(pool));
}

// The learners fly through the collision guard: it masks moves next to the partner, and the
// mask changes what is learned; without it nothing is ever masked.
TEST(FleetPpoTest, CollisionGuardMasksTheLearnersMoves) {
  double guarded[2] = {0, 0};
  std::vector<float> weights[2];
  for (int g = 0; g < 2; ++g) {
    FleetPpoConfig c = tinyConfig(1);
    c.guard = g == 0;
    c.value_warmup_updates = 0;
    FleetPpoTrainer t(formationPool(), c);
    t.train(2, [&](const FleetEpisodeStats& e) { guarded[g] += e.guarded_share; });
    weights[g].assign(t.policyNet().params().begin(), t.policyNet().params().end());
  }
  EXPECT_GT(guarded[0], 0.0);
  EXPECT_EQ(guarded[1], 0.0);
  EXPECT_NE(weights[0], weights[1]);
}

TEST(FleetPpoTest, UpdatesChangeThePolicyAndReportEveryEpisode) {
  FleetPpoConfig c = tinyConfig(1);
  c.value_warmup_updates = 0;
  FleetPpoTrainer t(smallPool(), c);
  const std::vector<float> before(t.policyNet().params().begin(), t.policyNet().params().end());
  std::vector<FleetEpisodeStats> episodes;
  std::vector<FleetUpdateStats> updates;
  t.train(
      2, [&](const FleetEpisodeStats& e) { episodes.push_back(e); },
      [&](const FleetUpdateStats& u) { updates.push_back(u); });
  ASSERT_EQ(episodes.size(), 4u);
  ASSERT_EQ(updates.size(), 2u);
  for (std::size_t k = 0; k < episodes.size(); ++k) {
    EXPECT_EQ(episodes[k].episode, k);
    EXPECT_EQ(episodes[k].learners, 6);  // every cooperative drone learns
    EXPECT_GT(episodes[k].samples, 6 * 20);
  }
  const std::vector<float> after(t.policyNet().params().begin(), t.policyNet().params().end());
  EXPECT_NE(before, after);
  EXPECT_GT(updates[1].entropy, 0.0);
  EXPECT_EQ(t.episodesDone(), 4u);
}

TEST(FleetPpoTest, CloningLearnsTheRouteFollower) {
  // The route follower's action is a function of the observation (waypoint direction), so a
  // clone must agree with it almost always.
  FleetPpoConfig c = tinyConfig(1);
  c.clone_epochs = 12;
  c.clone_stride = 1;
  FleetPpoTrainer t(smallPool(), c);
  double accuracy = 0.0;
  t.clone(policy::AvoidanceMode::kNone, 2,
          [&](const FleetCloneStats& s) { accuracy = s.accuracy; });
  EXPECT_GT(accuracy, 0.97);
}

TEST(FleetPpoTest, ExportedPolicyFliesAFleet) {
  FleetPpoTrainer t(smallPool(), tinyConfig(1));
  t.clone(policy::AvoidanceMode::kMvpMoves, 2);
  policy::Checkpoint ck;
  t.exportTo(ck);
  const policy::Checkpoint back = policy::parseCheckpoint(policy::serializeCheckpoint(ck));
  ASSERT_TRUE(back.isSetNetwork());
  const policy::FleetActor actor(*back.set_policy, back.normalizer);
  const policy::FleetRunResult r =
      policy::runFleet(smallPool()->front(), policy::AvoidanceMode::kFleet, nullptr, 3, {},
                       DetectionMode::kGrid, policy::InterceptorMode::kPursuit, nullptr, &actor);
  EXPECT_EQ(r.metrics.flights_ended, 8);
  EXPECT_GT(r.steps, 10);
}

TEST(FleetPpoTest, RejectsBadConfigAndPool) {
  FleetPpoConfig c = tinyConfig(1);
  c.clip_eps = 0.0;
  EXPECT_THROW(FleetPpoTrainer(smallPool(), c), std::invalid_argument);
  EXPECT_THROW(FleetPpoTrainer(std::make_shared<const std::vector<Fleet>>(), tinyConfig(1)),
               std::invalid_argument);
}

}  // namespace
}  // namespace utm::training
