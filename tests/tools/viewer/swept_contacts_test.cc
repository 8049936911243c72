// addSweptContacts: pairs that pass through each other between two FCD records become
// collisions, as utm::step's swept test makes them, and nothing else does.
#include "tools/viewer/swept_contacts.h"

#include <gtest/gtest.h>

#include "tools/viewer/replay_conflicts.h"

namespace utm::viewer {
namespace {

// Drones a and b cross head-on at 20 m/s each with 0.1 s records: their recorded positions are
// 4 m apart before and after the crossing (never within the 1.5 m collision radius), but their
// moves in the crossing step meet. Drone c flies beside a, 3 m away; drone d appears only in
// the crossing frame, on top of b's end position.
Replay crossing() {
  Replay r;
  r.drones = {{"a", "hero"}, {"b", "adversary"}, {"c", "friend"}, {"d", "cooperative"}};
  for (int k = 0; k < 4; ++k) {
    ReplayFrame f;
    f.time = 0.1 * k;
    const double x = -3.0 + 2.0 * k;  // a: -3, -1, 1, 3; b mirrored
    f.drone = {0, 1, 2};
    f.pos = {Vec3(x, 0, 10), Vec3(-x, 0, 10), Vec3(x, 3, 10)};
    if (k == 2) {
      f.drone.push_back(3);
      f.pos.push_back(Vec3(-x, 0.5, 10));
    }
    r.frames.push_back(f);
  }
  return r;
}

TEST(SweptContacts, APairCrossingWithinAStepCollides) {
  Replay r = crossing();
  const ReplayConflicts before = detectReplayConflicts(r);
  addSweptContacts(r);
  const ReplayConflicts after = detectReplayConflicts(r);
  // d sits within 0.5 m of b at frame 2: an end-of-frame collision either way.
  EXPECT_EQ(before.collisions, 1);
  EXPECT_EQ(after.collisions, 2);
  ASSERT_EQ(r.frames[2].contacts.size(), 1u);  // only a-b (d has no move into frame 2)
  EXPECT_EQ(r.frames[2].contacts[0].i, 0);
  EXPECT_EQ(r.frames[2].contacts[0].j, 1);
  EXPECT_TRUE(r.frames[1].contacts.empty());
  EXPECT_TRUE(r.frames[3].contacts.empty());
  addSweptContacts(r);  // idempotent
  EXPECT_EQ(r.frames[2].contacts.size(), 1u);
}

TEST(SweptContacts, TheRadiusIsTheScenesAndStrict) {
  Replay r = crossing();
  for (ReplayFrame& f : r.frames) f.pos[1].y() = 1.5;  // b's path 1.5 m beside a's
  addSweptContacts(r);
  for (const ReplayFrame& f : r.frames) EXPECT_TRUE(f.contacts.empty());  // 1.5 is not < 1.5
  r.zones.collision_radius_m = 1.6;
  addSweptContacts(r);
  EXPECT_EQ(r.frames[2].contacts.size(), 2u);  // b passes 1.5 m from a and from c (y = 3)
}

}  // namespace
}  // namespace utm::viewer
