// Collisions inside a step for replays read from FCD: the swept test of utm::step (the closest
// approach of the two drones' movement segments, utm/closest_approach.h) between consecutive
// frames, so a pair that passes through each other within a step is a collision even when its
// recorded positions are apart. Re-flown sweep runs carry the engine's own contacts instead.
#pragma once

#include "tools/viewer/replay.h"

namespace utm::viewer {

/// Adds to every frame f >= 1 of `r` a ReplayContact for each pair of drones recorded in both
/// frames f - 1 and f whose straight, constant-speed moves between them come closer than
/// r.zones.collision_radius_m (strictly, as utm::step). Exact for `utm run` FCD, which records
/// every step; an approximation for FCD sampled more coarsely. Pairs already in a frame's
/// contacts are not added twice. Candidate pairs come from a sweep over the moves' x extents,
/// so a frame costs O(n log n) plus the pairs whose x extents come within the radius.
void addSweptContacts(Replay& r);

}  // namespace utm::viewer
