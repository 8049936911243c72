// Test helper: builds the paper's three-agent template World in code (no scenario file, no
// route planner), so core tests control every number. Header-only; include as
// "tests/utm/test_worlds.h".
//
// Template (paper / DESIGN.md): airspace x, y in [-10, 30], z in [0, 20] m; Hero (0, 0, 0) ->
// (20.3, 20.3, 0) over the straight route (0, 0, 10.5), (20.3, 20.3, 10.5), goal; Friend the
// same route offset +3 m in y; Adversary at (20, 0, 10). Every constant is the paper default
// (utm::SimParams / SensorParams / AdversaryParams).
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "utm/clearance_map.h"
#include "utm/geometry.h"
#include "utm/sim_state.h"
#include "utm/world.h"

namespace utm::testing {

/// The template airspace [m].
inline Aabb templateAirspace() { return Aabb{Vec3(-10, -10, 0), Vec3(30, 30, 20)}; }

/// An axis-aligned box obstacle.
inline Obstacle boxObstacle(const std::string& id, const Vec3& lo, const Vec3& hi) {
  Obstacle o;
  o.id = id;
  o.shape = Obstacle::Shape::kBox;
  o.box = Aabb{lo, hi};
  return o;
}

/// A Hero/Friend spec with the straight takeoff-cruise-landing route at `cruise` [m].
inline AgentSpec straightRouteAgent(const std::string& id, Role role, const Vec3& start,
                                    const Vec3& goal, double cruise = 10.5) {
  AgentSpec a;
  a.id = id;
  a.role = role;
  a.start = start;
  a.goal = goal;
  a.route = {Vec3(start.x(), start.y(), cruise), Vec3(goal.x(), goal.y(), cruise), goal};
  Vec3 prev = start;
  for (const Vec3& w : a.route) {
    a.nominal_length += (w - prev).norm();
    prev = w;
  }
  return a;
}

/// An adversary spec (no route).
inline AgentSpec adversaryAgent(const std::string& id, const Vec3& start) {
  AgentSpec a;
  a.id = id;
  a.role = Role::kAdversary;
  a.start = start;
  a.goal = start;
  return a;
}

/// What the template World holds; chain the setters, e.g.
/// templateWorld(TemplateOptions().noFriend().obstacle(box)).
struct TemplateOptions {
  bool with_friend = true;
  bool with_adversary = true;
  std::vector<Obstacle> obstacles;  ///< also voxelised into the ClearanceMap
  double resolution = 0.25;         ///< ClearanceMap voxel edge [m] (the schema default)
  AdversaryMode mode = AdversaryMode::kUnlimited;

  TemplateOptions& noFriend() {
    with_friend = false;
    return *this;
  }
  TemplateOptions& noAdversary() {
    with_adversary = false;
    return *this;
  }
  TemplateOptions& obstacle(const Obstacle& o) {
    obstacles.push_back(o);
    return *this;
  }
  TemplateOptions& voxel(double resolution_m) {
    resolution = resolution_m;
    return *this;
  }
  TemplateOptions& adversaryMode(AdversaryMode m) {
    mode = m;
    return *this;
  }
};

/// Sets world.hero / friend_ / adversary from the agents' roles (first of each role).
inline void indexRoles(World& w) {
  w.hero = w.friend_ = w.adversary = -1;
  for (int i = 0; i < w.size(); ++i) {
    const Role r = w.agents[i].role;
    if (r == Role::kHero && w.hero < 0) w.hero = i;
    if (r == Role::kFriend && w.friend_ < 0) w.friend_ = i;
    if (r == Role::kAdversary && w.adversary < 0) w.adversary = i;
  }
}

/// (Re)builds the ClearanceMap from world.airspace and world.obstacles.
inline void rebuildClearance(World& w, double resolution = 0.25) {
  w.clearance = std::make_shared<const ClearanceMap>(w.airspace, w.obstacles, resolution);
}

/// The paper's template: Hero (index 0), Friend (1), Adversary (2, or 1 without a friend).
inline World templateWorld(const TemplateOptions& opt = {}) {
  World w;
  w.name = "template";
  w.airspace = templateAirspace();
  w.obstacles = opt.obstacles;
  w.rules.mode = opt.mode;
  w.agents.push_back(straightRouteAgent("hero", Role::kHero, Vec3(0, 0, 0), Vec3(20.3, 20.3, 0)));
  if (opt.with_friend) {
    w.agents.push_back(
        straightRouteAgent("friend", Role::kFriend, Vec3(0, 3, 0), Vec3(20.3, 23.3, 0)));
  }
  if (opt.with_adversary) w.agents.push_back(adversaryAgent("adversary", Vec3(20, 0, 10)));
  indexRoles(w);
  rebuildClearance(w, opt.resolution);
  return w;
}

/// A World with the given agents in the template airspace (no obstacles unless given).
inline World worldWith(std::vector<AgentSpec> agents, std::vector<Obstacle> obstacles = {}) {
  World w;
  w.name = "custom";
  w.airspace = templateAirspace();
  w.obstacles = std::move(obstacles);
  w.agents = std::move(agents);
  indexRoles(w);
  rebuildClearance(w);
  return w;
}

/// Sets drone i's true position (and leaves everything else as it is).
inline void place(SimState& s, int i, const Vec3& p, const Vec3& v = Vec3::Zero()) {
  s.pos[i] = p;
  s.vel[i] = v;
}

}  // namespace utm::testing
