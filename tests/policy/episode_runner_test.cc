#include "policy/episode_runner.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "policy/scripted_controllers.h"
#include "scenarios/loader.h"
#include "scenarios/world_builder.h"
#include "tests/utm/test_worlds.h"

namespace utm::policy {
namespace {

using utm::testing::TemplateOptions;
using utm::testing::templateWorld;

World stockWorld(const std::string& name) {
  const std::string file = std::string(UTM_SOURCE_DIR) + "/scenarios/stock/" + name + ".pbtxt";
  return scenario::buildWorld(scenario::loadScenario(file), file);
}

// Always the same action; records that it is only asked about flying drones.
class FixedAction final : public Controller {
 public:
  explicit FixedAction(int action) : action_(action) {}
  int act(const World&, const SimState& state, int self, Rng&) override {
    ++calls;
    if (!state.flying(self)) ++calls_for_grounded;
    return action_;
  }
  int calls = 0;
  int calls_for_grounded = 0;

 private:
  int action_;
};

// A route follower that also burns controller randomness.
class NoisyFollower final : public Controller {
 public:
  int act(const World& w, const SimState& s, int self, Rng& rng) override {
    for (int k = 0; k < 5; ++k) rng.next();
    rng.normal();
    return inner_.act(w, s, self, rng);
  }

 private:
  RouteFollower inner_;
};

std::vector<SimState> trajectory(const World& w, const std::vector<Controller*>& c,
                                 std::uint64_t seed) {
  std::vector<SimState> out;
  runEpisode(w, c, seed, [&](const SimState& s) { out.push_back(s); });
  return out;
}

void expectSameTrajectory(const std::vector<SimState>& a, const std::vector<SimState>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].step, b[k].step);
    ASSERT_EQ(a[k].pos, b[k].pos) << "step " << k;
    ASSERT_EQ(a[k].vel, b[k].vel) << "step " << k;
    ASSERT_EQ(a[k].heading, b[k].heading) << "step " << k;
    ASSERT_EQ(a[k].gps_error, b[k].gps_error) << "step " << k;
    ASSERT_EQ(a[k].status, b[k].status) << "step " << k;
    ASSERT_EQ(a[k].waypoint, b[k].waypoint) << "step " << k;
    ASSERT_EQ(a[k].passes, b[k].passes) << "step " << k;
    ASSERT_EQ(a[k].outcome, b[k].outcome) << "step " << k;
  }
}

TEST(EpisodeRunnerTest, CallbackSeesResetAndEveryStep) {
  const World w = templateWorld(TemplateOptions().noAdversary());
  RouteFollower f;
  std::vector<int> steps;
  const EpisodeSummary sum = runEpisode(w, std::vector<Controller*>{&f, &f}, 1,
                                        [&](const SimState& s) { steps.push_back(s.step); });
  ASSERT_EQ(static_cast<int>(steps.size()), sum.steps + 1);
  for (int k = 0; k <= sum.steps; ++k) EXPECT_EQ(steps[k], k);
  EXPECT_EQ(sum.outcome, EpisodeStatus::kGoalReached);
}

TEST(EpisodeRunnerTest, SummaryMatchesTheFinalState) {
  const World w = stockWorld("scenario2");
  RouteFollower f;
  PursuitInterceptor p;
  SimState last;
  const EpisodeSummary sum =
      runEpisode(w, std::vector<Controller*>{&f, &f, &p}, 4, [&](const SimState& s) { last = s; });
  EXPECT_EQ(sum.outcome, last.outcome);
  EXPECT_NE(sum.outcome, EpisodeStatus::kRunning);
  EXPECT_EQ(sum.collision, last.collision);
  EXPECT_EQ(sum.steps, last.step);
  EXPECT_EQ(sum.min_sep_adversary, last.min_sep_adversary);
  EXPECT_EQ(sum.min_sep_friend, last.min_sep_friend);
  EXPECT_EQ(sum.passes, last.passes[0] + last.passes[1] + last.passes[2]);
  EXPECT_EQ(sum.geofence_hits,
            last.geofence_hits[0] + last.geofence_hits[1] + last.geofence_hits[2]);
  EXPECT_EQ(sum.hero_geofence_hits, last.geofence_hits[0]);
  EXPECT_EQ(sum.hero_flown, last.flown[0]);
  EXPECT_EQ(sum.engaged, last.engaged);
}

TEST(EpisodeRunnerTest, TimeoutAndGeofenceCounts) {
  // Always forward-climb: 14 steps up the takeoff leg, then 45 deg climbs into the ceiling,
  // where every further move is clamped; the Hero never lands: timeout at max_steps.
  World w = templateWorld(TemplateOptions().noFriend().noAdversary());
  w.sim.max_steps = 50;
  FixedAction climb(0);
  SimState last;
  const EpisodeSummary sum =
      runEpisode(w, std::vector<Controller*>{&climb}, 1, [&](const SimState& s) { last = s; });
  EXPECT_EQ(sum.outcome, EpisodeStatus::kTimeout);
  EXPECT_EQ(sum.steps, 50);
  EXPECT_EQ(climb.calls, 50);
  EXPECT_NEAR(last.pos[0].z(), 20.0, 1e-9);
  // From z = 10.5 the 45 deg climb (0.5303 m up per step) leaves the 20 m ceiling in step 18
  // of the cruise (10.5 + 18 * 0.5303 = 20.05): steps 14 + 18 = 32..50 are clamped.
  EXPECT_EQ(sum.hero_geofence_hits, 50 - 31);
  EXPECT_EQ(sum.geofence_hits, sum.hero_geofence_hits);
}

TEST(EpisodeRunnerTest, ControllersAreOnlyAskedAboutFlyingDrones) {
  const World w = stockWorld("phase2");  // the adversary hits the Hero: both crash
  RouteFollower f;
  PursuitInterceptor p;
  // Wrap the scripted controllers to count calls.
  class Counting final : public Controller {
   public:
    explicit Counting(Controller& c) : c_(c) {}
    int act(const World& w, const SimState& s, int self, Rng& rng) override {
      if (!s.flying(self)) ++grounded;
      return c_.act(w, s, self, rng);
    }
    int grounded = 0;

   private:
    Controller& c_;
  };
  Counting ch(f), cf(f), ca(p);
  const EpisodeSummary sum = runEpisode(w, std::vector<Controller*>{&ch, &cf, &ca}, 2);
  EXPECT_EQ(sum.outcome, EpisodeStatus::kCollision);
  EXPECT_EQ(ch.grounded + cf.grounded + ca.grounded, 0);
}

TEST(EpisodeRunnerTest, SameSeedSameTrajectory) {
  const World w = stockWorld("scenario1");  // GPS noise 0.05 m
  ASSERT_GT(w.sensors.gps_sigma, 0.0);
  RouteFollower f;
  PursuitInterceptor p;
  const std::vector<Controller*> c = {&f, &f, &p};
  const auto a = trajectory(w, c, 77);
  const auto b = trajectory(w, c, 77);
  expectSameTrajectory(a, b);
  // Another seed draws other GPS errors.
  const auto other = trajectory(w, c, 78);
  ASSERT_FALSE(other.empty());
  EXPECT_NE(a.front().gps_error, other.front().gps_error);
  int differing = 0;
  for (std::size_t k = 0; k < std::min(a.size(), other.size()); ++k) {
    if (a[k].gps_error != other[k].gps_error) ++differing;
  }
  EXPECT_EQ(differing, static_cast<int>(std::min(a.size(), other.size())));
}

TEST(EpisodeRunnerTest, ControllerRandomnessDoesNotShiftTheSimulationNoise) {
  const World w = stockWorld("phase1");
  RouteFollower plain;
  NoisyFollower noisy;
  const auto a = trajectory(w, {&plain, &plain}, 5);
  const auto b = trajectory(w, {&noisy, &noisy}, 5);
  expectSameTrajectory(a, b);
}

}  // namespace
}  // namespace utm::policy
