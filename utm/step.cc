#include "utm/step.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>

#include "utm/actions.h"
#include "utm/closest_approach.h"
#include "utm/rng.h"
#include "utm/route_progress.h"
#include "utm/velocity_command.h"

namespace utm {

namespace {

// Below this many drones the swept pair test runs over all pairs; above it a spatial grid
// finds the candidates (both give the same contacts).
constexpr int kBruteForcePairs = 64;

// Salt of the gust stream within each drone's noise key (utm/sim_state.h).
constexpr std::uint64_t kGustSalt = 0x6a57'0000'0000'0001ull;

// Phase 1: every flying drone's displacement from the pre-step state, then all moves at once.
void moveAll(const World& world, SimState& s, std::span<const int> actions,
             std::span<const Vec3> velocities, StepEvents& ev) {
  const int n = world.size();
  const SimParams& sim = world.sim;
  s.planned.resize(n);
  s.moving.assign(n, 0);
  for (int i = 0; i < n; ++i) {
    if (!s.flying(i)) continue;
    s.moving[i] = 1;
    if (world.agents[i].action_mode == ActionMode::kVelocity) {
      const Vec3 command = i < static_cast<int>(velocities.size()) ? velocities[i] : Vec3::Zero();
      s.planned[i] = s.pos[i] + boundedVelocity(sim.velocity, s.vel[i], command, sim.dt) * sim.dt;
      continue;
    }
    const int raw = i < static_cast<int>(actions.size()) ? actions[i] : -1;
    const Action a =
        (raw >= 0 && raw < kNumActions) ? static_cast<Action>(raw) : Action::kForwardLevel;
    const ActionFrame frame = makeActionFrame(referenceDirection(world, s, i), s.heading[i]);
    s.planned[i] = s.pos[i] + actionDisplacement(a, frame, sim.move_delta);
  }
  if (sim.gust_sigma > 0.0) {
    const auto base = 3 * static_cast<std::uint64_t>(s.step);
    for (int i = 0; i < n; ++i) {
      if (!s.moving[i]) continue;
      for (int k = 0; k < 3; ++k) {
        s.planned[i][k] += sim.gust_sigma * counterNormal(s.noise_key[i] ^ kGustSalt,
                                                          base + static_cast<std::uint64_t>(k));
      }
    }
  }
  s.prev_pos = s.pos;
  for (int i = 0; i < n; ++i) {
    if (!s.moving[i]) continue;
    const Vec3& target = s.planned[i];
    const Vec3 clamped = target.cwiseMax(world.airspace.lo).cwiseMin(world.airspace.hi);
    if (clamped != target) {
      ++s.geofence_hits[i];
      ++ev.geofence_hits;
    }
    const Vec3 moved = clamped - s.pos[i];
    s.vel[i] = moved / sim.dt;
    s.flown[i] += moved.norm();
    const double horizontal = std::hypot(moved.x(), moved.y());
    if (horizontal > 1e-9) {
      s.heading[i] = Vec3(moved.x() / horizontal, moved.y() / horizontal, 0.0);
    }
    s.pos[i] = clamped;
  }
}

void testPair(const World& world, SimState& s, int i, int j) {
  const Approach a = closestApproach(s.prev_pos[i], s.pos[i], s.prev_pos[j], s.pos[j]);
  if (a.distance_m < world.sim.collision_radius) {
    s.contacts.push_back({std::min(i, j), std::max(i, j), a.distance_m, a.fraction});
  }
}

// Phase 2: swept obstacle and pair collisions of the drones that moved this step.
void sweptCollisions(const World& world, SimState& s) {
  const int n = world.size();
  s.contacts.clear();
  for (int i = 0; i < n; ++i) {
    if (s.moving[i] && segmentHitsObstacle(world, s.prev_pos[i], s.pos[i])) {
      s.status[i] = AgentStatus::kCrashed;
    }
  }
  if (world.sim.collision_scope == CollisionScope::kHeroPairs) {
    for (int h = 0; h < n; ++h) {
      if (!s.moving[h] || world.agents[h].role != Role::kHero) continue;
      for (int j = 0; j < n; ++j) {
        if (j == h || !s.moving[j]) continue;
        // A pair of two Heroes is tested once, from its smaller index.
        if (world.agents[j].role == Role::kHero && j < h) continue;
        testPair(world, s, h, j);
      }
    }
    std::sort(s.contacts.begin(), s.contacts.end(), [](const Contact& a, const Contact& b) {
      return std::tie(a.i, a.j) < std::tie(b.i, b.j);
    });
  } else if (n <= kBruteForcePairs) {
    for (int i = 0; i < n; ++i) {
      if (!s.moving[i]) continue;
      for (int j = i + 1; j < n; ++j) {
        if (s.moving[j]) testPair(world, s, i, j);
      }
    }
  } else {
    // Two drones can only meet within the step when their start positions lie within the
    // collision radius plus both moves.
    double longest = 0.0;
    for (int i = 0; i < n; ++i) {
      if (s.moving[i]) longest = std::max(longest, (s.pos[i] - s.prev_pos[i]).norm());
    }
    const double reach = (world.sim.collision_radius + 2.0 * longest) * (1.0 + 1e-9) + 1e-9;
    s.grid.Build(s.prev_pos, s.moving, reach * (1.0 + 1e-6));
    s.grid.FindPairs(reach, &s.candidates);
    for (const IndexPair& c : s.candidates) testPair(world, s, c.i, c.j);
  }
  for (const Contact& c : s.contacts) {
    s.status[c.i] = AgentStatus::kCrashed;
    s.status[c.j] = AgentStatus::kCrashed;
  }
}

// The Hero's closest approaches to Adversaries and Friends within the step.
void heroSeparations(const World& world, SimState& s) {
  const int h = world.hero;
  if (h < 0 || !s.moving[h]) return;
  for (int j = 0; j < world.size(); ++j) {
    if (j == h || !s.moving[j]) continue;
    const Role role = world.agents[j].role;
    if (role == Role::kHero) continue;
    const double d = closestApproach(s.prev_pos[h], s.pos[h], s.prev_pos[j], s.pos[j]).distance_m;
    double& min_sep = role == Role::kAdversary ? s.min_sep_adversary : s.min_sep_friend;
    min_sep = std::min(min_sep, d);
  }
}

// Phase 3: waypoints and landings of the drones still flying.
void advanceRoutes(const World& world, SimState& s) {
  const double tolerance = 0.5 * world.sim.move_delta;
  for (int i = 0; i < world.size(); ++i) {
    const AgentSpec& a = world.agents[i];
    if (!s.flying(i) || a.role == Role::kAdversary) continue;
    if (!a.route.empty()) s.waypoint[i] = advanceWaypoint(a, s.waypoint[i], s.pos[i], tolerance);
    const bool last_leg = a.route.empty() || s.waypoint[i] + 1 == static_cast<int>(a.route.size());
    if (last_leg && (s.pos[i] - a.goal).norm() <= world.sim.goal_radius) {
      s.status[i] = AgentStatus::kLanded;
      s.vel[i] = Vec3::Zero();
    }
  }
}

void deactivate(SimState& s, int i, StepEvents& ev) {
  s.status[i] = AgentStatus::kInactive;
  s.vel[i] = Vec3::Zero();
  ev.adversary_deactivated = true;
}

// Phase 4: one adversary's pass bookkeeping against its target.
void updateAdversary(const World& world, SimState& s, int i, StepEvents& ev) {
  const int h = world.adversaryTarget(i);
  if (h < 0) return;
  const int expire = world.agents[i].expire_step;
  if (!s.flying(h) || (expire >= 0 && s.step + 1 >= expire)) {
    deactivate(s, i, ev);
    return;
  }
  const AdversaryParams& rules = world.rules;
  const double d = (s.pos[i] - s.pos[h]).norm();
  if (h == world.hero && d <= world.sim.evasion_range) s.engaged = true;
  if (d < rules.pass_radius) {
    s.in_pass[i] = 1;
    return;
  }
  if (!s.in_pass[i]) return;
  s.in_pass[i] = 0;
  ++s.passes[i];
  ev.pass_completed = true;
  if (rules.mode == AdversaryMode::kUnlimited) return;
  const AgentSpec& target = world.agents[h];
  Vec3 reposition = Vec3::Zero();
  if (rules.mode == AdversaryMode::kPersistent) {
    reposition =
        pointAlongRemainingRoute(target, s.waypoint[h], s.pos[h], rules.reposition_fraction);
  }
  // A reposition point inside the pass radius (the Hero is about to land) leaves no room for
  // another pass: the adversary deactivates instead of appearing on top of the Hero.
  const bool no_room = rules.mode == AdversaryMode::kPersistent &&
                       (reposition - s.pos[h]).norm() < rules.pass_radius;
  const bool used_up =
      rules.mode == AdversaryMode::kSingleAttack || no_room || s.passes[i] >= rules.max_passes;
  if (used_up) {
    deactivate(s, i, ev);
    return;
  }
  s.pos[i] = reposition;
  s.vel[i] = Vec3::Zero();
  const Vec3 to_hero = s.pos[h] - s.pos[i];
  const double n = std::hypot(to_hero.x(), to_hero.y());
  if (n > 1e-9) s.heading[i] = Vec3(to_hero.x() / n, to_hero.y() / n, 0.0);
  ev.adversary_repositioned = true;
}

// Phase 5: the Hero's outcome.
void heroOutcome(const World& world, SimState& s) {
  const int h = world.hero;
  if (h < 0 || !s.moving[h]) return;
  if (s.status[h] == AgentStatus::kCrashed) {
    s.outcome = EpisodeStatus::kCollision;
    s.collision_step = s.step + 1;
    if (segmentHitsObstacle(world, s.prev_pos[h], s.pos[h])) {
      s.collision = CollisionKind::kObstacle;
      return;
    }
    // The closest colliding drone names the collision (ties: adversary first, then by id).
    const auto other = [h](const Contact& c) { return c.i == h ? c.j : c.i; };
    const auto key = [&](const Contact& c) {
      const AgentSpec& o = world.agents[other(c)];
      return std::tuple<double, bool, const std::string&>(c.distance_m, o.role != Role::kAdversary,
                                                          o.id);
    };
    const Contact* best = nullptr;
    for (const Contact& c : s.contacts) {
      if ((c.i == h || c.j == h) && (best == nullptr || key(c) < key(*best))) best = &c;
    }
    const bool adversary = best != nullptr && world.agents[other(*best)].role == Role::kAdversary;
    s.collision = adversary ? CollisionKind::kAdversary : CollisionKind::kFriend;
    return;
  }
  if (s.status[h] == AgentStatus::kLanded) s.outcome = EpisodeStatus::kGoalReached;
}

}  // namespace

bool segmentHitsObstacle(const World& world, const Vec3& a, const Vec3& b) {
  for (const Obstacle& o : world.obstacles) {
    if (o.intersectsSegment(a, b)) return true;
  }
  if (!world.octomap_obstacles) return false;
  const double spacing = 0.5 * world.clearance->resolution();
  const int samples = std::max(1, static_cast<int>(std::ceil((b - a).norm() / spacing)));
  for (int k = 0; k <= samples; ++k) {
    if (world.clearance->occupied(a + (b - a) * (static_cast<double>(k) / samples))) return true;
  }
  return false;
}

std::array<Vec3, kNumActions> moveDisplacements(const World& world, const SimState& state, int i) {
  return actionDisplacements(makeActionFrame(referenceDirection(world, state, i), state.heading[i]),
                             world.sim.move_delta);
}

Vec3 referenceDirection(const World& world, const SimState& state, int i) {
  const AgentSpec& a = world.agents[i];
  if (a.role == Role::kAdversary) {
    const int t = world.adversaryTarget(i);
    if (t >= 0 && state.flying(t)) return state.pos[t] - state.pos[i];
    if (!a.route.empty()) return a.route[state.waypoint[i]] - state.pos[i];  // fleet interceptor
    return world.rules.target_zone - state.pos[i];
  }
  if (a.route.empty()) return a.goal - state.pos[i];
  return a.route[state.waypoint[i]] - state.pos[i];
}

StepEvents step(const World& world, SimState& s, std::span<const int> actions,
                std::span<const Vec3> velocities) noexcept {
  StepEvents ev;
  if (s.outcome != EpisodeStatus::kRunning) return ev;
  const int n = world.size();
  moveAll(world, s, actions, velocities, ev);
  sweptCollisions(world, s);
  ev.collisions = static_cast<int>(s.contacts.size());
  heroSeparations(world, s);
  advanceRoutes(world, s);
  for (int i = 0; i < n; ++i) {
    if (s.flying(i) && world.agents[i].role == Role::kAdversary) updateAdversary(world, s, i, ev);
  }
  heroOutcome(world, s);

  ++s.step;
  s.time = s.step * world.sim.dt;
  if (world.hero >= 0 && s.outcome == EpisodeStatus::kRunning && s.step >= world.sim.max_steps) {
    s.outcome = EpisodeStatus::kTimeout;
  }
  for (int i = 0; i < n; ++i) {
    const int depart = world.agents[i].depart_step;
    if (s.status[i] == AgentStatus::kScheduled && depart > 0 && depart <= s.step) {
      s.status[i] = AgentStatus::kFlying;
    }
  }
  drawGpsErrors(world, s);
  return ev;
}

}  // namespace utm
