#include "policy/mvp_controller.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

#include "policy/scripted_controllers.h"
#include "utm/actions.h"
#include "utm/step.h"

namespace utm::policy {

Vec3 mvpResolution(const ConflictParams& params, const MvpOptions& o, const Vec3& d, const Vec3& v,
                   int tie_sense) {
  const double rpz = params.protected_radius_m * o.resolution_factor;
  const double hpz = params.protected_half_height_m * o.resolution_factor;
  const double v2 = v.x() * v.x() + v.y() * v.y();
  double t = v2 > 1e-12 ? -(d.x() * v.x() + d.y() * v.y()) / v2 : 0.0;
  t = std::max(t, o.min_tcpa_s);
  const Vec3 c = d + v * t;
  const double dist = std::hypot(d.x(), d.y());
  double cx = c.x(), cy = c.y();
  double ch = std::hypot(cx, cy);
  if (ch < 1e-3 * rpz) {  // head-on: sidestep perpendicular to the line of sight
    if (dist < 1e-9) {
      cx = 0.0;
      cy = -1e-3 * rpz;
    } else {
      cx = d.y() / dist * 1e-3 * rpz;
      cy = -d.x() / dist * 1e-3 * rpz;
    }
    ch = 1e-3 * rpz;
  }
  double push = rpz - ch;
  if (rpz < dist && ch < dist) {
    const double erratum = std::cos(std::asin(rpz / dist) - std::asin(ch / dist));
    push = rpz / erratum - ch;
  }
  Vec3 dv = Vec3::Zero();
  if (push > 0.0) {
    dv.x() = -push * cx / (t * ch);
    dv.y() = -push * cy / (t * ch);
  }
  if (o.vertical) {
    // Away from the intruder's altitude; level pairs: away from where it is heading; level
    // pairs without relative climb: the given tie-break (opposite for the two drones).
    const double sense = std::abs(d.z()) > 1e-9   ? (d.z() > 0 ? -1.0 : 1.0)
                         : std::abs(v.z()) > 1e-9 ? (v.z() > 0 ? -1.0 : 1.0)
                                                  : (tie_sense >= 0 ? 1.0 : -1.0);
    const double iv = hpz - std::abs(d.z());
    if (iv > 0.0) dv.z() = sense * iv / t;
  }
  return dv;
}

int routeFollowAction(const World& world, const SimState& state, int self) {
  const AgentSpec& a = world.agents[self];
  const Vec3 target = a.route.empty() ? a.goal : a.route[state.waypoint[self]];
  return closestAction(world, state, self, target);
}

Vec3 routeFollowVelocity(const World& world, const SimState& state, int self) {
  const AgentSpec& a = world.agents[self];
  const Vec3 to_wp = (a.route.empty() ? a.goal : a.route[state.waypoint[self]]) - state.pos[self];
  const double d = to_wp.norm();
  if (d < 1e-9) return Vec3::Zero();
  return to_wp * (std::min(world.sim.velocity.max_speed, d / world.sim.dt) / d);
}

void routeFollowAll(const World& world, const SimState& state, std::span<const std::uint8_t> apply,
                    std::span<int> actions) {
  for (int i = 0; i < world.size(); ++i) {
    if (apply[i] && state.flying(i)) actions[i] = routeFollowAction(world, state, i);
  }
}

MvpController::MvpController(const ConflictParams& params, const MvpOptions& options)
    : params_(params), options_(options) {
  params_.Validate();
}

void MvpController::decide(const World& world, const SimState& state,
                           std::span<const PairEncounter> encounters,
                           std::span<const std::uint8_t> apply, std::span<const int> partner,
                           std::span<int> actions, std::span<Vec3> velocities) {
  const int n = world.size();
  if (static_cast<int>(dv_.size()) < n) {
    dv_.resize(n, Vec3::Zero());
    error_.resize(n, Vec3::Zero());
    in_conflict_.resize(n, 0);
    holding_.resize(n, 0);
    held_.resize(n, Vec3::Zero());
  }
  std::fill(dv_.begin(), dv_.begin() + n, Vec3::Zero());
  std::fill(in_conflict_.begin(), in_conflict_.begin() + n, 0);
  std::fill(holding_.begin(), holding_.begin() + n, 0);
  current_.clear();
  for (const PairEncounter& e : encounters) {
    if (!e.conflict()) continue;
    if (!partner.empty() && partner[e.i] == e.j) continue;
    const Vec3 d = state.pos[e.j] - state.pos[e.i];
    const Vec3 v = state.vel[e.j] - state.vel[e.i];
    // Vertical tie-break of a level pair without relative climb: the lower index climbs.
    if (apply[e.i]) {
      dv_[e.i] += mvpResolution(params_, options_, d, v, +1);
      in_conflict_[e.i] = 1;
    }
    if (apply[e.j]) {
      dv_[e.j] += mvpResolution(params_, options_, -d, -v, -1);
      in_conflict_[e.j] = 1;
    }
    if (apply[e.i] || apply[e.j]) current_.push_back({e.i, e.j});
  }
  // Pairs under resolution: this step's conflicts, and earlier ones until they are past their
  // closest point of approach (horizontally diverging) and out of LoS.
  merged_.clear();
  std::set_union(resolving_.begin(), resolving_.end(), current_.begin(), current_.end(),
                 std::back_inserter(merged_), [](const IndexPair& a, const IndexPair& b) {
                   return a.i != b.i ? a.i < b.i : a.j < b.j;
                 });
  resolving_.clear();
  std::size_t c = 0;
  for (const IndexPair& q : merged_) {
    while (c < current_.size() &&
           (current_[c].i < q.i || (current_[c].i == q.i && current_[c].j < q.j)))
      ++c;
    const bool now = c < current_.size() && current_[c] == q;
    if (q.j >= n || !state.flying(q.i) || !state.flying(q.j)) continue;
    if (!now) {
      const Vec3 d = state.pos[q.j] - state.pos[q.i];
      const Vec3 v = state.vel[q.j] - state.vel[q.i];
      const bool converging = d.x() * v.x() + d.y() * v.y() < 0.0;
      const bool los = std::hypot(d.x(), d.y()) < params_.protected_radius_m &&
                       std::abs(d.z()) < params_.protected_half_height_m;
      if (!converging && !los) continue;
    }
    resolving_.push_back(q);
    holding_[q.i] = apply[q.i];
    holding_[q.j] = apply[q.j];
  }
  // A formation pair resolves as one: both partners take the mean of their in-conflict
  // resolutions and both hold while either does, so a manoeuvre never pushes one into the
  // other.
  for (int i = 0; i < n && !partner.empty(); ++i) {
    const int p = partner[i];
    if (p <= i || !apply[i] || !apply[p] || !state.flying(i) || !state.flying(p)) continue;
    holding_[i] = holding_[p] = holding_[i] || holding_[p];
    const int count = in_conflict_[i] + in_conflict_[p];
    if (count == 0) continue;
    const Vec3 shared = (dv_[i] + dv_[p]) / count;
    dv_[i] = dv_[p] = shared;
    in_conflict_[i] = in_conflict_[p] = 1;
  }
  const double delta = world.sim.move_delta;
  const double speed = delta / world.sim.dt;
  for (int i = 0; i < n; ++i) {
    if (!apply[i] || !state.flying(i)) continue;
    if (world.agents[i].action_mode == ActionMode::kVelocity) {
      const Vec3 route = routeFollowVelocity(world, state, i);
      if (in_conflict_[i]) {
        held_[i] = Vec3(dv_[i].x(), dv_[i].y(), 0.0);
        velocities[i] = route + dv_[i];
      } else if (holding_[i]) {
        velocities[i] = route + held_[i];
      } else {
        held_[i] = Vec3::Zero();
        velocities[i] = route;
      }
      continue;
    }
    if (!in_conflict_[i]) {
      error_[i] = Vec3::Zero();
      actions[i] = routeFollowAction(world, state, i);
      continue;
    }
    const AgentSpec& a = world.agents[i];
    const Vec3 to_wp = (a.route.empty() ? a.goal : a.route[state.waypoint[i]]) - state.pos[i];
    const Vec3 v_route = to_wp.norm() > 1e-9 ? Vec3(to_wp.normalized() * speed) : Vec3::Zero();
    Vec3 step = (v_route + dv_[i]) * world.sim.dt;
    if (step.norm() > delta) step *= delta / step.norm();
    const Vec3 want = error_[i] + step;
    const ActionFrame frame =
        makeActionFrame(referenceDirection(world, state, i), state.heading[i]);
    const auto moves = actionDisplacements(frame, delta);
    int best = 0;
    double best_d = std::numeric_limits<double>::infinity();
    for (int k = 0; k < kNumActions; ++k) {
      const double dd = (want - moves[k]).squaredNorm();
      if (dd < best_d - 1e-12) {
        best_d = dd;
        best = k;
      }
    }
    actions[i] = best;
    Vec3 e = want - moves[best];
    if (e.norm() > delta) e *= delta / e.norm();
    error_[i] = e;
  }
}

}  // namespace utm::policy
