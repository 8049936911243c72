// Template frame: presents a corridor flight's situation to the Hero policy as it would look in
// the three-agent template the policy was trained in (docs/corridors.md, "Hero policy in a
// corridor").
//
// The Hero policy learnt one geometry: take off at the template start, cruise at the template
// altitude along the start-to-goal diagonal, land at the template goal, inside the template
// airspace. A corridor route is hundreds of metres long, cruises at 20-40 m and runs in any
// direction, so its raw observation lies far outside what the policy has seen (it stays on the
// pad). The template frame maps each cooperative drone, at every step, onto that geometry:
//   - horizontal: a rotation R about z takes the drone's route direction u (toward its next
//     waypoint with a horizontal offset, else its goal, else its heading) onto the template's
//     start-to-goal direction; the drone is placed on the template's start-goal line at
//     min(remaining horizontal route length, template start-goal distance) from the template
//     goal. Far from its goal a drone therefore sees itself at the template start (with the
//     goal ahead); over the last stretch it sees the template's final approach and landing.
//   - vertical: altitudes are scaled by template cruise altitude / the flight's cruise altitude
//     (route[0].z), so that take-off, cruise and descent keep their template proportions.
//   - route quantities (own position, next-waypoint offset) go through this map; the next
//     waypoint's horizontal offset is capped at the same distance as the goal.
//   - local quantities (own and relative velocities, intruder and friend offsets, heading) are
//     rotated by R only, so separation geometry keeps its true metres; distance, bearing, TTC,
//     risk and the threat flags are frame-invariant and stay as built.
//   - clearances: each sector is the smaller of the real clearance (obstacles and the corridor
//     boundary, metres) and the clearance of the mapped position to the template airspace
//     boundary along the rotated sector direction.
// The map is a pure function of (World, SimState, drone); it never throws.
#pragma once

#include <span>

#include "utm/geometry.h"
#include "utm/sim_state.h"
#include "utm/world.h"

namespace utm {

/// The training template's geometry (paper section III; DESIGN.md environment spec).
struct TemplateGeometry {
  Vec3 start = Vec3(0.0, 0.0, 0.0);                                ///< Hero take-off [m]
  Vec3 goal = Vec3(20.3, 20.3, 0.0);                               ///< Hero landing [m]
  double cruise_altitude = 10.5;                                   ///< [m], > 0
  Aabb airspace{Vec3(-10.0, -10.0, 0.0), Vec3(30.0, 30.0, 20.0)};  ///< [m]
};

/// Rewrites `obs` (kHeroObsDim values built by buildHeroObservation for drone `self`) into the
/// template frame of `geometry`. `self` must be a flying drone with a route. Never throws.
void toTemplateFrame(const World& world, const SimState& state, int self,
                     const TemplateGeometry& geometry, std::span<float> obs) noexcept;

}  // namespace utm
