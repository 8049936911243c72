#include "policy/evasion_search.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "utm/closest_approach.h"
#include "utm/route_progress.h"
#include "utm/step.h"

namespace utm::policy {

namespace {

// Magnitude of a terminal value; leaf values (metres of route, penalties) stay far below it.
constexpr double kTerminal = 1e6;
constexpr double kInf = std::numeric_limits<double>::infinity();

// Heading after a move, as utm::step updates it (unchanged by a vertical move).
Vec3 headingAfter(const Vec3& heading, const Vec3& moved) {
  const double horizontal = std::hypot(moved.x(), moved.y());
  if (horizontal <= 1e-9) return heading;
  return Vec3(moved.x() / horizontal, moved.y() / horizontal, 0.0);
}

double loss(int ply) { return -kTerminal + ply; }
double win(int ply) { return kTerminal - ply; }

}  // namespace

void checkEvasionParams(const ReferenceEvaderParams& params) {
  if (params.depth < 1 || params.depth > ReferenceEvaderParams::kMaxDepth) {
    throw std::invalid_argument(fmt::format("reference evader depth = {}: must be in [1, {}]",
                                            params.depth, ReferenceEvaderParams::kMaxDepth));
  }
  if (!(params.safety_margin_m > 0.0) || !std::isfinite(params.safety_margin_m)) {
    throw std::invalid_argument(fmt::format(
        "reference evader safety_margin_m = {}: must be > 0 and finite", params.safety_margin_m));
  }
  if (!(params.separation_weight >= 0.0) || !std::isfinite(params.separation_weight)) {
    throw std::invalid_argument(
        fmt::format("reference evader separation_weight = {}: must be >= 0 and finite",
                    params.separation_weight));
  }
}

int nearestThreat(const World& world, const SimState& state, int self) {
  const bool can_collide = world.sim.collision_scope == CollisionScope::kAllPairs ||
                           world.agents[self].role == Role::kHero;
  if (!can_collide) return -1;
  int best = -1;
  double best_d = kInf;
  for (int j = 0; j < world.size(); ++j) {
    if (j == self || !state.flying(j) || world.agents[j].role != Role::kAdversary) continue;
    const double d = (state.pos[j] - state.pos[self]).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = j;
    }
  }
  return best;
}

EvasionSearch::EvasionSearch(const World& world, const SimState& state, int self, int adversary,
                             const ReferenceEvaderParams& params)
    : world_(world), spec_(world.agents[self]), params_(params) {
  const SimParams& sim = world.sim;
  root_ = {state.pos[self], state.heading[self], state.waypoint[self], state.pos[adversary],
           state.heading[adversary]};
  // Cooperative drones that could reach the evader within the horizon.
  const bool all_pairs = sim.collision_scope == CollisionScope::kAllPairs;
  for (int j = 0; j < world.size(); ++j) {
    if (j == self || !state.flying(j) || world.agents[j].role == Role::kAdversary) continue;
    if (!all_pairs && spec_.role != Role::kHero && world.agents[j].role != Role::kHero) continue;
    const Vec3 move = state.vel[j] * sim.dt;
    const double reach = sim.collision_radius + params.depth * (sim.move_delta + move.norm());
    if ((state.pos[j] - state.pos[self]).norm() < reach) traffic_.push_back({state.pos[j], move});
  }
}

int EvasionSearch::bestAction() {
  int best = 0;
  maxValue(root_, 0, -kInf, kInf, &best);
  return best;
}

std::array<bool, kNumActions> EvasionSearch::nearBest(double slack) {
  int best = 0;
  const double top = maxValue(root_, 0, -kInf, kInf, &best);
  // Values at or above the bar come back exact from a search with alpha just below it.
  const double bar = top - slack;
  const double alpha = std::nextafter(bar, -kInf);
  std::array<bool, kNumActions> keep{};
  for (int a = 0; a < kNumActions; ++a) keep[a] = a == best || rootActionValue(a, alpha) >= bar;
  return keep;
}

double EvasionSearch::rootActionValue(int a, double alpha) {
  const MoveSets m = moveSets(root_);
  const Vec3 end = clamp(root_.pos + m.moves[a]);
  return evaderCrashes(root_.pos, end, 0) ? loss(0)
                                          : minValue(root_, end, m.replies, 0, alpha, kInf);
}

EvasionSearch::MoveSets EvasionSearch::moveSets(const Node& n) const {
  const double delta = world_.sim.move_delta;
  const Vec3 ref = spec_.route.empty() ? Vec3(spec_.goal - n.pos) : spec_.route[n.waypoint] - n.pos;
  return {actionDisplacements(makeActionFrame(ref, n.heading), delta),
          actionDisplacements(makeActionFrame(n.pos - n.adv, n.adv_heading), delta)};
}

Vec3 EvasionSearch::clamp(const Vec3& p) const {
  return p.cwiseMax(world_.airspace.lo).cwiseMin(world_.airspace.hi);
}

// The evader's move [a, b] of ply `ply` hits an obstacle or a cooperative drone.
bool EvasionSearch::evaderCrashes(const Vec3& a, const Vec3& b, int ply) const {
  if (segmentHitsObstacle(world_, a, b)) return true;
  for (const Traffic& t : traffic_) {
    const Vec3 t0 = t.pos + static_cast<double>(ply) * t.move;
    if (closestApproach(a, b, t0, t0 + t.move).distance_m < world_.sim.collision_radius) {
      return true;
    }
  }
  return false;
}

// Horizon value: route progress minus the squared shortfalls of separation and of room to the
// airspace's side walls and ceiling (reference_evader.h).
double EvasionSearch::leaf(const Node& n) const {
  const Aabb& box = world_.airspace;
  const Vec3 lo = n.pos - box.lo;
  const Vec3 hi = box.hi - n.pos;
  const double room = std::min({lo.x(), lo.y(), hi.x(), hi.y(), hi.z()});
  const double margin = params_.safety_margin_m;
  const double separation = std::max(0.0, margin - (n.pos - n.adv).norm());
  const double wall = std::max(0.0, margin - room);
  return -remainingRouteLength(spec_, n.waypoint, n.pos) -
         params_.separation_weight * (separation * separation + wall * wall);
}

// Value of `n` with the evader to move at ply `ply`; the best action goes to `best` when set.
double EvasionSearch::maxValue(const Node& n, int ply, double alpha, double beta, int* best) {
  const MoveSets m = moveSets(n);
  double value = -kInf;
  for (int a = 0; a < kNumActions; ++a) {
    const Vec3 end = clamp(n.pos + m.moves[a]);
    const double v = evaderCrashes(n.pos, end, ply)
                         ? loss(ply)
                         : minValue(n, end, m.replies, ply, std::max(alpha, value), beta);
    if (v > value) {
      value = v;
      if (best != nullptr) *best = a;
    }
    if (value >= beta) break;
  }
  return value;
}

// Value of the evader's move to `end` from `n` against the Adversary's worst reply.
double EvasionSearch::minValue(const Node& n, const Vec3& end,
                               const std::array<Vec3, kNumActions>& replies, int ply, double alpha,
                               double beta) {
  const SimParams& sim = world_.sim;
  Node child = n;
  child.pos = end;
  child.heading = headingAfter(n.heading, end - n.pos);
  if (!spec_.route.empty()) {
    child.waypoint = advanceWaypoint(spec_, n.waypoint, end, 0.5 * sim.move_delta);
  }
  const bool last_leg =
      spec_.route.empty() || child.waypoint + 1 == static_cast<int>(spec_.route.size());
  const bool lands = last_leg && (end - spec_.goal).norm() <= sim.goal_radius;
  // Replies ending nearest the evader first: the likely worst ones, for earlier cut-offs.
  std::array<Vec3, kNumActions> ends;
  std::array<int, kNumActions> order;
  for (int b = 0; b < kNumActions; ++b) {
    ends[b] = clamp(n.adv + replies[b]);
    order[b] = b;
  }
  std::stable_sort(order.begin(), order.end(), [&](int x, int y) {
    return (ends[x] - end).squaredNorm() < (ends[y] - end).squaredNorm();
  });
  double value = kInf;
  for (const int b : order) {
    double v;
    if (closestApproach(n.pos, end, n.adv, ends[b]).distance_m < sim.collision_radius) {
      v = loss(ply);
    } else if (lands) {
      v = win(ply);
    } else {
      child.adv = ends[b];
      child.adv_heading = headingAfter(n.adv_heading, ends[b] - n.adv);
      v = ply + 1 == params_.depth
              ? leaf(child)
              : maxValue(child, ply + 1, alpha, std::min(beta, value), nullptr);
    }
    value = std::min(value, v);
    if (value <= alpha) break;
  }
  return value;
}

}  // namespace utm::policy
