#include "policy/fleet_controller.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "policy/checkpoint.h"
#include "policy/mlp.h"
#include "policy/normalizer.h"
#include "scenarios/corridor_builder.h"
#include "scenarios/corridor_loader.h"
#include "tests/utm/fleet_worlds.h"
#include "utm/actions.h"
#include "utm/feature_schema.h"
#include "utm/observation.h"
#include "utm/rng.h"
#include "utm/template_frame.h"

namespace utm::policy {
namespace {

using utm::testing::addCruiser;
using utm::testing::addInterceptor;
using utm::testing::emptyFleet;

std::unique_ptr<Actor> freshHero(std::uint64_t seed) {
  return std::make_unique<Actor>(
      Mlp<float>::orthogonal(paperSizes(kHeroObsDim, kNumActions), 1.414, 1.0, seed),
      Normalizer(kHeroObsDim));
}

std::unique_ptr<Actor> freshAdversary(std::uint64_t seed) {
  return std::make_unique<Actor>(
      Mlp<float>::orthogonal(paperSizes(kAdversaryObsDim, kNumActions), 1.414, 1.0, seed),
      Normalizer(kAdversaryObsDim));
}

TEST(SelectIntruderTest, PicksSmallestTtcNotTheNearestAndSkipsThePartner) {
  Fleet f = emptyFleet();
  const int own = addCruiser(f, "own", FlightKind::kCooperative, Vec3(0, 0, 20), Vec3(100, 0, 20));
  const int near = addCruiser(f, "near", FlightKind::kNonCooperative, Vec3(0, 8, 20),
                              Vec3(100, 8, 20));  // parallel, no collision course
  const int threat = addCruiser(f, "threat", FlightKind::kNonCooperative, Vec3(30, 0, 20),
                                Vec3(-100, 0, 20));  // head-on, 30 m
  const int partner =
      addCruiser(f, "partner", FlightKind::kCooperative, Vec3(0, -3, 20), Vec3(100, -3, 20));
  addCruiser(f, "far", FlightKind::kNonCooperative, Vec3(80, 0, 20), Vec3(-100, 0, 20));
  f.partner[own] = partner;
  f.partner[partner] = own;
  FleetSim sim(f, 1);
  std::vector<int> actions(f.size(), 1);
  sim.sense();
  sim.advance(actions);  // velocities now set
  sim.sense();
  SpatialGrid grid;
  grid.Build(sim.state().pos, sim.activeMask(), 50.0);
  std::vector<std::int32_t> scratch;
  EXPECT_EQ(selectIntruder(f.world, sim.state(), grid, own, partner, scratch), threat);
  // Without the threat, every TTC is capped: the highest risk, then the nearest, wins.
  EXPECT_NE(selectIntruder(f.world, sim.state(), grid, near, -1, scratch), -1);
  // "far" (80 m) is beyond the 50 m camera range of "partner"... but "own" is not excluded
  // for it: partner's own partner is own.
  EXPECT_NE(selectIntruder(f.world, sim.state(), grid, partner, own, scratch), own);
}

TEST(FleetControllerTest, BatchedHeroDecisionsEqualSingleDecisions) {
  Fleet f = emptyFleet();
  for (int k = 0; k < 12; ++k) {
    addCruiser(f, "c" + std::to_string(k), FlightKind::kCooperative,
               Vec3(-50 + 9 * k, (k % 4) * 7.0, 20 + k % 3), Vec3(60 - 4 * k, 30 - 5 * k, 20));
  }
  addCruiser(f, "nc", FlightKind::kNonCooperative, Vec3(0, -20, 20), Vec3(0, 80, 20));
  FleetSim sim(f, 1);
  FleetController c(f, AvoidanceMode::kHero, freshHero(5));
  Actor single(Mlp<float>::orthogonal(paperSizes(kHeroObsDim, kNumActions), 1.414, 1.0, 5),
               Normalizer(kHeroObsDim));
  std::vector<int> actions(f.size(), 1);
  std::vector<float> obs(kHeroObsDim);
  for (int step = 0; step < 20; ++step) {
    sim.sense();
    c.decide(sim, actions);
    ASSERT_EQ(c.lastCooperative().size(), 12u);
    for (std::size_t k = 0; k < c.lastCooperative().size(); ++k) {
      const int i = c.lastCooperative()[k];
      buildHeroObservation(f.world, sim.state(), i, c.lastIntruder(i), -1, obs);
      toTemplateFrame(f.world, sim.state(), i, TemplateGeometry{}, obs);
      for (int d = 0; d < kHeroObsDim; ++d) {
        ASSERT_EQ(obs[d], c.lastObservations()(d, static_cast<Eigen::Index>(k)));
      }
      EXPECT_EQ(actions[i], single.greedy(obs)) << "step " << step << " drone " << i;
    }
    EXPECT_EQ(actions[12], routeFollowAction(f.world, sim.state(), 12));
    sim.advance(actions);
  }
}

// The shipped Hero policy, trained in the 40 m template, flies corridor-length routes in any
// direction through the template frame: take-off, 300 m of cruise at 30 m, landing.
TEST(FleetControllerTest, ShippedHeroFliesLongCorridorRoutesToTheirGoals) {
  const Checkpoint ck =
      loadCheckpoint(std::string(UTM_SOURCE_DIR) + "/policy/paper/hero_scenario2.ckpt");
  const Actor hero(ck.policy, ck.normalizer);
  Fleet f = emptyFleet(Aabb{Vec3(-400, -400, 0), Vec3(400, 400, 60)}, 1200);
  const Vec3 starts[] = {Vec3(-150, 0, 0), Vec3(150, 40, 0), Vec3(0, -200, 0)};
  const Vec3 goals[] = {Vec3(150, 0, 0), Vec3(-150, 40, 0), Vec3(100, 80, 0)};
  for (int k = 0; k < 3; ++k) {
    const Vec3& a = starts[k];
    const Vec3& b = goals[k];
    utm::testing::addDrone(f, "h" + std::to_string(k), FlightKind::kCooperative, a,
                           {Vec3(a.x(), a.y(), 30), Vec3(b.x(), b.y(), 30)}, b, 10 * k);
  }
  const FleetRunResult r = runFleet(f, AvoidanceMode::kHero, &hero, 1);
  EXPECT_EQ(r.metrics.flights_ended, 3);
  EXPECT_EQ(r.metrics.goals_reached, 3);
  EXPECT_EQ(r.metrics.collisions, 0);
  EXPECT_LT(r.metrics.mean_path_efficiency, 1.1);
}

// The shipped corridor-trained Hero (utm train --phase corridor, trained on corridor_high)
// separates traffic in another corridor: the 24-flight regression corridor, three seeds, as
// `utm sweep` runs it (policy interceptors). Measured: 15 collisions vs 28 without avoidance,
// mean goal rate 0.70 vs 0.48.
TEST(FleetControllerTest, ShippedCorridorHeroHalvesCollisionsOfNoAvoidance) {
  const std::string src(UTM_SOURCE_DIR);
  const std::string file = src + "/scenarios/regression/corridor_12_f24.corridor.pbtxt";
  const Checkpoint hk = loadCheckpoint(src + "/policy/hero_corridor.ckpt");
  const Checkpoint ak = loadCheckpoint(src + "/policy/adversary_phase2.ckpt");
  const Actor hero(hk.policy, hk.normalizer), adversary(ak.policy, ak.normalizer);
  const scenario::CorridorScenario c = scenario::loadCorridor(file);
  std::int64_t collisions[2] = {0, 0};
  double goal_rate[2] = {0, 0};
  for (int s = 0; s < 3; ++s) {
    scenario::CorridorOptions o;
    o.flights = 24;
    const Fleet f = scenario::buildCorridorFleet(c, c.seed() + s, o, file);
    int k = 0;
    for (const AvoidanceMode m : {AvoidanceMode::kHero, AvoidanceMode::kNone}) {
      const FleetRunResult r = runFleet(f, m, &hero, deriveSeed(c.seed(), s), {},
                                        DetectionMode::kGrid, InterceptorMode::kPolicy, &adversary);
      collisions[k] += r.metrics.collisions;
      goal_rate[k] += r.metrics.goal_rate / 3;
      ++k;
    }
  }
  EXPECT_GT(collisions[1], 0);
  EXPECT_LE(collisions[0], 0.7 * static_cast<double>(collisions[1]));
  EXPECT_GT(goal_rate[0], goal_rate[1] + 0.1);
}

// Threads change nothing: the shipped fleet policy on a dense corridor, decided and detected on
// 1 and on 3 threads in lockstep, gives the same actions at every step and the same metrics.
TEST(FleetControllerTest, FleetPolicyStepsAreIdenticalAtAnyThreadCount) {
  const std::string src(UTM_SOURCE_DIR);
  const std::string file = src + "/scenarios/corridors/corridor_high.pbtxt";
  const Checkpoint ck = loadCheckpoint(src + "/policy/hero_fleet.ckpt");
  ASSERT_TRUE(ck.isSetNetwork());
  const FleetActor prototype(*ck.set_policy, ck.normalizer);
  const scenario::CorridorScenario c = scenario::loadCorridor(file);
  scenario::CorridorOptions o;
  o.flights = 700;
  const Fleet f =
      configureFleet(scenario::buildCorridorFleet(c, c.seed(), o, file), AvoidanceMode::kFleet);
  FleetSim one(f, 5), three(f, 5);
  three.setThreads(3);
  FleetController c1(f, AvoidanceMode::kFleet, nullptr, {}, InterceptorMode::kPursuit, nullptr, {},
                     std::make_unique<FleetActor>(prototype));
  FleetController c3(f, AvoidanceMode::kFleet, nullptr, {}, InterceptorMode::kPursuit, nullptr, {},
                     std::make_unique<FleetActor>(prototype));
  c3.setThreads(3);
  EXPECT_EQ(c3.threads(), 3);
  EXPECT_EQ(c3.fleetPolicy()->threads(), 3);
  std::vector<int> a1(f.size(), 0), a3(f.size(), 0);
  std::size_t most = 0;
  for (int step = 0; step < 400 && !one.done(); ++step) {
    one.sense();
    three.sense();
    c1.decide(one, a1);
    c3.decide(three, a3);
    most = std::max(most, c1.lastCooperative().size());
    ASSERT_EQ(a1, a3) << "step " << step;
    one.advance(a1);
    three.advance(a3);
  }
  EXPECT_GT(most, 2u * FleetActor::kChunk) << "too few drones to split the work";
  one.finish();
  three.finish();
  const RunMetrics m1 = one.metrics().Summary(), m3 = three.metrics().Summary();
  EXPECT_EQ(m1.conflicts, m3.conflicts);
  EXPECT_EQ(m1.loss_events, m3.loss_events);
  EXPECT_EQ(m1.los_pair_time_s, m3.los_pair_time_s);
  EXPECT_EQ(m1.collisions, m3.collisions);
  EXPECT_EQ(m1.goals_reached, m3.goals_reached);
  EXPECT_GT(m1.conflicts, 0);
  EXPECT_THROW(c1.setThreads(0), std::invalid_argument);
}

TEST(FleetControllerTest, HeroModeNeedsAPolicyAndParsesNames) {
  Fleet f = emptyFleet();
  addCruiser(f, "a", FlightKind::kCooperative, Vec3(0, 0, 20), Vec3(50, 0, 20));
  EXPECT_THROW(FleetController(f, AvoidanceMode::kHero), std::invalid_argument);
  EXPECT_EQ(parseAvoidanceMode("mvp"), AvoidanceMode::kMvp);
  EXPECT_EQ(std::string(avoidanceModeName(parseAvoidanceMode("hero"))), "hero");
  EXPECT_EQ(parseAvoidanceMode("orca"), AvoidanceMode::kOrca);
  EXPECT_EQ(parseAvoidanceMode("guard"), AvoidanceMode::kGuard);
  EXPECT_EQ(std::string(avoidanceModeName(AvoidanceMode::kGuard)), "guard");
  EXPECT_THROW(parseAvoidanceMode("rvo"), std::invalid_argument);
}

TEST(FleetControllerTest, BatchedInterceptorDecisionsEqualSingleDecisions) {
  Fleet f = emptyFleet();
  std::vector<int> targets;
  for (int k = 0; k < 6; ++k) {
    targets.push_back(addCruiser(f, "t" + std::to_string(k), FlightKind::kNonCooperative,
                                 Vec3(-60 + 20 * k, 10 * (k % 3), 20), Vec3(90, 10 * (k % 3), 20)));
  }
  for (int k = 0; k < 8; ++k) {
    addInterceptor(f, "i" + std::to_string(k), Vec3(-40 + 13 * k, -25 + 4 * (k % 5), 18 + k % 4),
                   targets[(k * 5) % 6], Vec3(0, 0, 20));
  }
  FleetSim sim(f, 1);
  FleetController c(f, AvoidanceMode::kNone, nullptr, {}, InterceptorMode::kPolicy,
                    freshAdversary(9));
  Actor single(Mlp<float>::orthogonal(paperSizes(kAdversaryObsDim, kNumActions), 1.414, 1.0, 9),
               Normalizer(kAdversaryObsDim));
  std::vector<int> actions(f.size(), 1);
  std::vector<float> obs(kAdversaryObsDim);
  std::size_t decided = 0;
  for (int step = 0; step < 30 && !sim.done(); ++step) {
    sim.sense();
    c.decide(sim, actions);
    std::size_t flying = 0;
    for (int i = 0; i < f.size(); ++i) {
      flying += f.kind[i] == FlightKind::kInterceptor && sim.state().flying(i);
    }
    ASSERT_EQ(c.lastInterceptors().size(), flying);
    for (std::size_t k = 0; k < c.lastInterceptors().size(); ++k) {
      const int i = c.lastInterceptors()[k];
      buildAdversaryObservation(f.world, sim.state(), i, f.target(i), obs);
      for (int d = 0; d < kAdversaryObsDim; ++d) {
        ASSERT_EQ(obs[d], c.lastInterceptorObservations()(d, static_cast<Eigen::Index>(k)));
      }
      EXPECT_EQ(actions[i], single.greedy(obs)) << "step " << step << " drone " << i;
      ++decided;
    }
    sim.advance(actions);
  }
  EXPECT_GT(decided, 100u);
}

TEST(FleetControllerTest, InterceptorFlyingTheAdversaryPolicyClosesOnItsTarget) {
  const Checkpoint ck =
      loadCheckpoint(std::string(UTM_SOURCE_DIR) + "/policy/adversary_phase2.ckpt");
  ASSERT_EQ(ck.role, PolicyRole::kAdversary);
  // Template-like geometry: a target cruising east at 10.5 m, the interceptor 25 m away abeam
  // of its track at 10 m. A second, cooperative drone elsewhere must not distract it.
  Fleet f = emptyFleet();
  const int t =
      addCruiser(f, "t", FlightKind::kNonCooperative, Vec3(0, 0, 10.5), Vec3(150, 0, 10.5));
  addCruiser(f, "o", FlightKind::kCooperative, Vec3(0, 60, 10.5), Vec3(150, 60, 10.5));
  const int i = addInterceptor(f, "i", Vec3(20, -20, 10), t, Vec3(20, 0, 10));
  FleetSim sim(f, 1);
  FleetController c(f, AvoidanceMode::kNone, nullptr, {}, InterceptorMode::kPolicy,
                    std::make_unique<Actor>(ck.policy, ck.normalizer));
  std::vector<int> actions(f.size(), 1);
  const double start = (Vec3(20, -20, 10) - Vec3(0, 0, 10.5)).norm();
  double closest = start, at10 = start;
  for (int k = 0; k < 40; ++k) {
    sim.sense();
    if (!sim.state().flying(i)) break;  // pass completed (or a collision)
    c.decide(sim, actions);
    const double d = (sim.state().pos[i] - sim.state().pos[t]).norm();
    closest = std::min(closest, d);
    if (k == 10) at10 = d;
    sim.advance(actions);
  }
  EXPECT_LT(at10, start - 4.0);  // closing over the first 10 steps (28.3 -> 22.9 m)
  EXPECT_LT(closest, 6.0);       // shipped policy: 4.7 m
}

TEST(FleetControllerTest, PolicyInterceptorsNeedAnAdversaryPolicyAndParseNames) {
  Fleet f = emptyFleet();
  addCruiser(f, "a", FlightKind::kCooperative, Vec3(0, 0, 20), Vec3(50, 0, 20));
  EXPECT_THROW(FleetController(f, AvoidanceMode::kNone, nullptr, {}, InterceptorMode::kPolicy),
               std::invalid_argument);
  EXPECT_THROW(FleetController(f, AvoidanceMode::kNone, nullptr, {}, InterceptorMode::kPolicy,
                               freshHero(1)),  // 36 inputs, not 18
               std::invalid_argument);
  EXPECT_EQ(FleetController(f, AvoidanceMode::kNone).interceptorMode(), InterceptorMode::kPursuit);
  EXPECT_EQ(parseInterceptorMode("pursuit"), InterceptorMode::kPursuit);
  EXPECT_EQ(std::string(interceptorModeName(parseInterceptorMode("policy"))), "policy");
  EXPECT_THROW(parseInterceptorMode("scripted"), std::invalid_argument);
}

TEST(FleetControllerTest, InterceptorPursuesItsTarget) {
  Fleet f = emptyFleet();
  const int t = addCruiser(f, "t", FlightKind::kNonCooperative, Vec3(0, 0, 20), Vec3(100, 0, 20));
  const int i = addInterceptor(f, "i", Vec3(40, -20, 20), t, Vec3(40, 0, 20));
  FleetSim sim(f, 1);
  FleetController c(f, AvoidanceMode::kNone);
  std::vector<int> actions(f.size(), 1);
  double closest = 1e9;
  for (int k = 0; k < 80 && !sim.done(); ++k) {
    sim.sense();
    c.decide(sim, actions);
    if (sim.state().flying(i)) {
      closest = std::min(closest, (sim.state().pos[i] - sim.state().pos[t]).norm());
    }
    sim.advance(actions);
  }
  EXPECT_LT(closest, 4.0);  // came within the pass radius
}

}  // namespace
}  // namespace utm::policy
