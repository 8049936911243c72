#include "tools/viewer/replay_conflicts.h"

#include <gtest/gtest.h>

namespace utm::viewer {
namespace {

// Two drones flying head-on along x at 5 m/s each (0.1 s frames), meeting at x = 0 in the
// middle frame, then flying apart; a third far away.
Replay headOn() {
  Replay r;
  r.drones = {{"a", "hero"}, {"b", "adversary"}, {"c", "friend"}};
  for (int k = -40; k <= 40; ++k) {
    ReplayFrame f;
    f.time = 0.1 * (k + 40);
    f.drone = {0, 1, 2};
    f.pos = {Vec3(-0.5 * k, 0, 10), Vec3(0.5 * k, 0.5, 10), Vec3(500, 500, 10)};
    r.frames.push_back(f);
  }
  return r;
}

TEST(ReplayConflicts, HeadOnPairEntersEachStateOnce) {
  const Replay r = headOn();
  const ReplayConflicts c = detectReplayConflicts(r);
  EXPECT_EQ(c.loss_events, 1);
  EXPECT_EQ(c.nmac_events, 1);
  EXPECT_EQ(c.collisions, 1);
  EXPECT_EQ(c.conflicts, 1);
  ASSERT_EQ(c.events.size(), 3u);
  EXPECT_EQ(c.events[0].kind, ReplayEvent::Kind::kLoss);
  EXPECT_EQ(c.events[1].kind, ReplayEvent::Kind::kNmac);
  EXPECT_EQ(c.events[2].kind, ReplayEvent::Kind::kCollision);
  // LoS starts when |dx| < 10 m: |k| < 10, i.e. at k = -9, frame 31.
  EXPECT_EQ(c.events[0].frame, 31);
  EXPECT_NEAR(c.events[0].time, 3.1, 1e-9);
  EXPECT_EQ(c.events[0].i, 0);
  EXPECT_EQ(c.events[0].j, 1);
  EXPECT_NEAR(c.events[0].where.y(), 0.25, 1e-12);
  // Closest pair distance: the 0.5 m lateral offset at k = 0.
  EXPECT_NEAR(c.min_distance_m, 0.5, 1e-12);
  // Pairs in LoS are listed at every frame with |k| < 10 and nowhere else.
  int los_frames = 0;
  for (const auto& frame : c.pairs) los_frames += static_cast<int>(frame.size());
  EXPECT_EQ(los_frames, 19);
  EXPECT_TRUE(c.pairs[30].empty());
  ASSERT_EQ(c.pairs[40].size(), 1u);
  EXPECT_NE(c.pairs[40][0].flags & encounter_flag::kCollision, 0);
}

TEST(ReplayConflicts, VelocitiesAreFrameDifferences) {
  const Replay r = headOn();
  const std::vector<Vec3> first = frameVelocities(r, 0);  // forward difference
  EXPECT_NEAR(first[0].x(), -5.0, 1e-9);
  EXPECT_NEAR(first[1].x(), 5.0, 1e-9);
  const std::vector<Vec3> mid = frameVelocities(r, 40);  // backward difference
  EXPECT_NEAR(mid[0].x(), -5.0, 1e-9);
  EXPECT_NEAR(mid[2].norm(), 0.0, 1e-12);
}

TEST(ReplayConflicts, DronesLeavingEndTheirEvents) {
  Replay r;
  r.drones = {{"a", "hero"}, {"b", "hero"}};
  // In LoS, then b is gone for one frame, then back in LoS: two LoS events.
  for (int k = 0; k < 3; ++k) {
    ReplayFrame f;
    f.time = k;
    f.drone = k == 1 ? std::vector<int>{0} : std::vector<int>{0, 1};
    f.pos = k == 1 ? std::vector<Vec3>{Vec3(0, 0, 10)}
                   : std::vector<Vec3>{Vec3(0, 0, 10), Vec3(5, 0, 10)};
    r.frames.push_back(f);
  }
  EXPECT_EQ(detectReplayConflicts(r).loss_events, 2);
}

}  // namespace
}  // namespace utm::viewer
