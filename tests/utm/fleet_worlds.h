// Test helper for fleet tests: hand-built Fleets of drones on straight routes (no planner).
// Header-only; include as "tests/utm/fleet_worlds.h".
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "utm/fleet_step.h"

namespace utm::testing {

/// A fleet in the airspace box `space` with no obstacles; add drones with addDrone().
inline Fleet emptyFleet(const Aabb& space = Aabb{Vec3(-200, -200, 0), Vec3(200, 200, 60)},
                        int max_steps = 400) {
  Fleet f;
  f.world.name = "test-fleet";
  f.world.airspace = space;
  f.world.clearance = std::make_shared<const ClearanceMap>(space, f.world.obstacles, 1.0);
  f.world.hero = f.world.friend_ = f.world.adversary = -1;
  f.world.sim.collision_scope = CollisionScope::kAllPairs;
  f.world.rules.mode = AdversaryMode::kSingleAttack;
  f.max_steps = max_steps;
  return f;
}

/// Adds a drone flying the straight route start -> waypoints -> goal (route = waypoints then
/// goal); returns its slot. Interceptors get Role::kAdversary; set their target with
/// f.world.agents[slot].target before the fleet is validated.
inline int addDrone(Fleet& f, const std::string& id, FlightKind kind, const Vec3& start,
                    const std::vector<Vec3>& waypoints, const Vec3& goal, int depart = 0) {
  AgentSpec a;
  a.id = id;
  a.role = kind == FlightKind::kCooperative   ? Role::kHero
           : kind == FlightKind::kInterceptor ? Role::kAdversary
                                              : Role::kFriend;
  a.start = start;
  a.goal = goal;
  a.route = waypoints;
  a.route.push_back(goal);
  a.depart_step = depart;
  Vec3 prev = start;
  for (const Vec3& w : a.route) {
    a.nominal_length += (w - prev).norm();
    prev = w;
  }
  f.world.agents.push_back(a);
  f.kind.push_back(kind);
  f.partner.push_back(-1);
  return f.world.size() - 1;
}

/// Adds a level cruise drone already in the air: start at `start`, flying to `end` (same z),
/// landing point = end (it "lands" when it reaches `end`).
inline int addCruiser(Fleet& f, const std::string& id, FlightKind kind, const Vec3& start,
                      const Vec3& end, int depart = 0) {
  return addDrone(f, id, kind, start, {}, end, depart);
}

/// Adds an interceptor (Role::kAdversary) at `start` chasing slot `target`; its one-point route
/// is `encounter` (its action frame faces it only while the target is not flying).
inline int addInterceptor(Fleet& f, const std::string& id, const Vec3& start, int target,
                          const Vec3& encounter, int depart = 0) {
  const int i = addDrone(f, id, FlightKind::kInterceptor, start, {}, encounter, depart);
  f.world.agents[i].target = target;
  return i;
}

/// A Hero + Friend formation (slots 0 and 1, 3 m apart, partners) flying east at 20 m and a
/// non-cooperative drone (slot 2) meeting it head-on, 120 m ahead.
inline Fleet formationMeetsIntruder() {
  Fleet f = emptyFleet();
  addCruiser(f, "lead", FlightKind::kCooperative, Vec3(-60, 0, 20), Vec3(100, 0, 20));
  addCruiser(f, "friend", FlightKind::kCooperative, Vec3(-60, 3, 20), Vec3(100, 3, 20));
  addCruiser(f, "intruder", FlightKind::kNonCooperative, Vec3(60, 0, 20), Vec3(-100, 0, 20));
  f.partner[0] = 1;
  f.partner[1] = 0;
  return f;
}

}  // namespace utm::testing
