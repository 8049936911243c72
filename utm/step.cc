#include "utm/step.h"

#include <algorithm>
#include <cmath>

#include "utm/actions.h"
#include "utm/route_progress.h"

namespace utm {

namespace {

bool insideObstacle(const World& world, const Vec3& p) {
  for (const Obstacle& o : world.obstacles) {
    if (o.contains(p)) return true;
  }
  return world.octomap_obstacles && world.clearance->occupied(p);
}

}  // namespace

void moveDrone(const World& world, SimState& s, int i, int action, StepEvents& ev) noexcept {
  const SimParams& sim = world.sim;
  const Action a =
      (action >= 0 && action < kNumActions) ? static_cast<Action>(action) : Action::kForwardLevel;
  const ActionFrame frame = makeActionFrame(referenceDirection(world, s, i), s.heading[i]);
  const Vec3 target = s.pos[i] + actionDisplacement(a, frame, sim.move_delta);
  const Vec3 clamped = target.cwiseMax(world.airspace.lo).cwiseMin(world.airspace.hi);
  if (clamped != target) {
    ++s.geofence_hits[i];
    ++ev.geofence_hits;
  }
  const Vec3 moved = clamped - s.pos[i];
  s.vel[i] = moved / sim.dt;
  s.flown[i] += moved.norm();
  const double horizontal = std::hypot(moved.x(), moved.y());
  if (horizontal > 1e-9) s.heading[i] = Vec3(moved.x() / horizontal, moved.y() / horizontal, 0.0);
  s.pos[i] = clamped;
  if (insideObstacle(world, clamped)) s.status[i] = AgentStatus::kCrashed;
}

namespace {

void updateAdversary(const World& world, SimState& s, int i, StepEvents& ev) {
  const int h = world.adversaryTarget(i);  // the Hero in the template
  if (h < 0 || !s.flying(h)) return;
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
      rules.mode == AdversaryMode::kSingleAttack || no_room ||
      (rules.mode == AdversaryMode::kPersistent && s.passes[i] >= rules.max_passes);
  if (used_up) {
    s.status[i] = AgentStatus::kInactive;
    s.vel[i] = Vec3::Zero();
    ev.adversary_deactivated = true;
  } else if (rules.mode == AdversaryMode::kPersistent) {
    s.pos[i] = reposition;
    s.vel[i] = Vec3::Zero();
    const Vec3 to_hero = s.pos[h] - s.pos[i];
    const double n = std::hypot(to_hero.x(), to_hero.y());
    if (n > 1e-9) s.heading[i] = Vec3(to_hero.x() / n, to_hero.y() / n, 0.0);
    ev.adversary_repositioned = true;
  }
}

void checkHero(const World& world, SimState& s) {
  const int h = world.hero;
  if (h < 0) return;
  if (s.status[h] == AgentStatus::kCrashed) {
    s.outcome = EpisodeStatus::kCollision;
    s.collision = CollisionKind::kObstacle;
    s.collision_step = s.step + 1;
    return;
  }
  if (!s.flying(h)) return;
  for (int j = 0; j < world.size(); ++j) {
    if (j == h || !s.flying(j)) continue;
    const Role role = world.agents[j].role;
    const double d = (s.pos[j] - s.pos[h]).norm();
    if (role == Role::kAdversary) s.min_sep_adversary = std::min(s.min_sep_adversary, d);
    if (role == Role::kFriend) s.min_sep_friend = std::min(s.min_sep_friend, d);
    if (d < world.sim.collision_radius && s.outcome == EpisodeStatus::kRunning) {
      s.outcome = EpisodeStatus::kCollision;
      s.collision = role == Role::kAdversary ? CollisionKind::kAdversary : CollisionKind::kFriend;
      s.collision_step = s.step + 1;
      s.status[h] = AgentStatus::kCrashed;
      s.status[j] = AgentStatus::kCrashed;
    }
  }
}

}  // namespace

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

StepEvents step(const World& world, SimState& s, std::span<const int> actions) noexcept {
  StepEvents ev;
  if (s.outcome != EpisodeStatus::kRunning) return ev;
  const int n = world.size();
  const double tolerance = 0.5 * world.sim.move_delta;

  for (int i = 0; i < n; ++i) {
    if (!s.flying(i)) continue;
    moveDrone(world, s, i, i < static_cast<int>(actions.size()) ? actions[i] : -1, ev);
  }
  for (int i = 0; i < n; ++i) {
    const AgentSpec& a = world.agents[i];
    if (!s.flying(i) || a.role == Role::kAdversary || a.route.empty()) continue;
    s.waypoint[i] = advanceWaypoint(a, s.waypoint[i], s.pos[i], tolerance);
    const bool at_goal = s.waypoint[i] + 1 == static_cast<int>(a.route.size()) &&
                         (s.pos[i] - a.goal).norm() <= world.sim.goal_radius;
    if (a.role == Role::kFriend && at_goal) s.status[i] = AgentStatus::kLanded;
  }
  for (int i = 0; i < n; ++i) {
    if (s.flying(i) && world.agents[i].role == Role::kAdversary) updateAdversary(world, s, i, ev);
  }
  checkHero(world, s);

  const int h = world.hero;
  if (s.outcome == EpisodeStatus::kRunning && h >= 0 && s.flying(h)) {
    const AgentSpec& hero = world.agents[h];
    const bool last_leg =
        hero.route.empty() || s.waypoint[h] + 1 == static_cast<int>(hero.route.size());
    if (last_leg && (s.pos[h] - hero.goal).norm() <= world.sim.goal_radius) {
      s.outcome = EpisodeStatus::kGoalReached;
      s.status[h] = AgentStatus::kLanded;
    }
  }
  ++s.step;
  s.time = s.step * world.sim.dt;
  if (s.outcome == EpisodeStatus::kRunning && s.step >= world.sim.max_steps) {
    s.outcome = EpisodeStatus::kTimeout;
  }
  if (world.sensors.gps_sigma > 0.0) {
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) s.gps_error[i][k] = s.rng.normal(0.0, world.sensors.gps_sigma);
    }
  }
  return ev;
}

}  // namespace utm
