// Observation builders: pure functions of (World, SimState, drone index) that fill the 36-D
// Hero and 18-D Adversary vectors laid out by utm/feature_schema.h.
//
// Sensor models (parameters in World::sensors). Own position is GPS, so it can read up to a
// few sigma outside the schema's airspace bounds.
// - own position is GPS: true position + SimState::gps_error (seeded normal noise);
// - the intruder (adversary slot / Hero for the adversary) is seen by the 360 deg camera up to
//   camera_range; beyond it, or when there is none, its relative position/velocity are 0, its
//   distance reads camera_range, its bearing sin and cos are both 0 (the "unseen" marker),
//   TTC reads ttc_cap and risk 0; risk uses sim.separation_shaping (10 m) as its range
//   (utm/encounter.h);
// - the friend is known by V2V (exact); without V2V or a flying friend its slots are 0;
// - clearances are LiDAR rays from the true position, capped at lidar_range; they count both
//   obstacles and the airspace boundary (ClearanceMap::sectors order: forward, back, left,
//   right, up, down relative to the heading).
#pragma once

#include <span>

#include "utm/feature_schema.h"
#include "utm/sim_state.h"
#include "utm/world.h"

namespace utm {

/// Fills `out` (size kHeroObsDim) for drone `self` with `intruder` in the adversary slot and
/// `partner` in the friend slot (-1: none). Never throws.
void buildHeroObservation(const World& world, const SimState& state, int self, int intruder,
                          int partner, std::span<float> out) noexcept;

/// Template convenience: adversary slot = World::adversary, friend slot = World::friend_.
void buildHeroObservation(const World& world, const SimState& state, int self,
                          std::span<float> out) noexcept;

/// Fills `out` (size kAdversaryObsDim) for adversary `self` chasing `target` (-1: none).
void buildAdversaryObservation(const World& world, const SimState& state, int self, int target,
                               std::span<float> out) noexcept;

/// True when the intruder at `q` lies on the remaining route of drone `self`: within the
/// adversary pass radius of the polyline from the drone through its remaining waypoints.
bool onRemainingRoute(const World& world, const SimState& state, int self, const Vec3& q);

}  // namespace utm
