#include "policy/orca_controller.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "policy/mvp_controller.h"

namespace utm::policy {
namespace {

// Turn of the preferred velocity when a neighbour closes head-on (see the header) [rad].
constexpr double kHeadOnTurnRad = 15.0 * 3.14159265358979323846 / 180.0;

// The ORCA half-space of ownship against one neighbour, in the scaled space (see the header):
// d = neighbour - own position, w0 = own - neighbour velocity, own = own velocity, all scaled.
// `share` = 1/2 (reciprocal) or 1 (the neighbour does not take part). `lower` breaks the tie of
// a degenerate geometry (coincident drones): the lower index moves up, the other down.
OrcaPlane orcaPlane(const Vec3& d, const Vec3& w0, const Vec3& own, double share, bool lower,
                    double r, const OrcaParameters& p) {
  const double r2 = r * r;
  const double dist2 = d.squaredNorm();
  Vec3 w, n, u;
  double wl;
  // When w vanishes (exactly collinear head-on pair, or the relative velocity right at the
  // centre of the entered zone's sphere) the nearest boundary point is not unique; ORCA's
  // backward normal would make both drones brake and back off forever. Both sidestep to their
  // left instead (horizontal perpendicular of d; the lower index climbs when the neighbour is
  // straight above or below), as MVP's head-on rule: the two normals are the same in relative
  // velocity space, so the pair's half-spaces stay reciprocal.
  const double dxy = std::hypot(d.x(), d.y());
  const Vec3 sidestep =
      dxy > 1e-9 ? Vec3(-d.y() / dxy, d.x() / dxy, 0.0) : Vec3(0.0, 0.0, lower ? 1.0 : -1.0);
  const double tiny = 1e-9 * std::max(1.0, w0.norm());
  if (dist2 > r2) {
    const double inv_tau = 1.0 / p.time_horizon_s;
    w = w0 - inv_tau * d;  // from the centre of the truncating sphere
    const double w2 = w.squaredNorm();
    const double wd = w.dot(d);
    if (wd < 0.0 && wd * wd > r2 * w2) {
      // Nearest boundary point is on the truncating sphere (radius r / tau).
      wl = std::sqrt(w2);
      n = wl > tiny ? Vec3(w / wl) : sidestep;
      u = (r * inv_tau - wl) * n;
    } else {
      // Nearest boundary point is on the cone's side: w0 - t d is w0's offset from the cone
      // axis point where the perpendicular meets the cone.
      const double a = dist2;
      const double b = d.dot(w0);
      const double c = w0.squaredNorm() - d.cross(w0).squaredNorm() / (dist2 - r2);
      const double t = (b + std::sqrt(std::max(0.0, b * b - a * c))) / a;
      w = w0 - t * d;
      wl = w.norm();
      n = wl > tiny ? Vec3(w / wl) : sidestep;
      u = (r * t - wl) * n;
    }
  } else {
    // Already inside the zone: leave it within one control step.
    const double inv_dt = 1.0 / p.control_step_s;
    w = w0 - inv_dt * d;
    wl = w.norm();
    n = wl > tiny ? Vec3(w / wl) : sidestep;
    u = (r * inv_dt - wl) * n;
  }
  return {own + share * u, n};
}

// True when a neighbour closes on drone i nearly head-on: horizontally converging, with the
// horizontal closest approach of the straight-line motion inside the zone radius r.
bool headOn(const SimState& state, int i, std::span<const std::pair<double, std::int32_t>> near,
            double r) {
  for (const auto& [dist2, j] : near) {
    const Vec3 d = state.pos[j] - state.pos[i];
    const Vec3 w = state.vel[i] - state.vel[j];  // closing velocity
    const double w2 = w.x() * w.x() + w.y() * w.y();
    const double dw = d.x() * w.x() + d.y() * w.y();
    if (dw <= 0.0 || w2 < 1e-12) continue;
    const double t = dw / w2;
    const double cx = d.x() - w.x() * t, cy = d.y() - w.y() * t;
    const double cos_angle = dw / (std::hypot(d.x(), d.y()) * std::sqrt(w2));
    if (std::hypot(cx, cy) < r && cos_angle > std::cos(kHeadOnTurnRad)) return true;
  }
  return false;
}

// v turned about the vertical axis by `angle` [rad], counter-clockwise (to the left).
Vec3 turnedLeft(const Vec3& v, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z()};
}

}  // namespace

OrcaParameters orcaParameters(const World& world, const ConflictParams& conflict,
                              const OrcaOptions& options) {
  conflict.Validate();
  if (options.max_neighbors < 1) {
    throw std::invalid_argument(
        "OrcaOptions::max_neighbors = " + std::to_string(options.max_neighbors) + ": must be >= 1");
  }
  if (!(options.radius_factor >= 1.0) || !std::isfinite(options.radius_factor)) {
    throw std::invalid_argument(
        "OrcaOptions::radius_factor = " + std::to_string(options.radius_factor) + ": must be >= 1");
  }
  if (!(conflict.lookahead_s > 0.0)) {
    throw std::invalid_argument(
        "ConflictParams::lookahead_s = " + std::to_string(conflict.lookahead_s) +
        ": ORCA needs a positive time horizon");
  }
  OrcaParameters p;
  p.max_speed_mps = world.sim.velocity.max_speed;
  p.sensing_range_m = ConflictDetector(conflict).ReachFor(p.max_speed_mps);
  p.time_horizon_s = conflict.lookahead_s;
  p.zone_radius_m = options.radius_factor * conflict.protected_radius_m;
  p.zone_half_height_m = options.radius_factor * conflict.protected_half_height_m;
  p.partner_radius_m = options.radius_factor * conflict.collision_radius_m;
  p.control_step_s = world.sim.dt;
  p.max_neighbors = options.max_neighbors;
  return p;
}

OrcaController::OrcaController(const World& world, const ConflictParams& conflict,
                               const OrcaOptions& options)
    : params_(orcaParameters(world, conflict, options)),
      scale_(conflict.protected_radius_m / conflict.protected_half_height_m) {}

std::span<const std::int32_t> OrcaController::lastNeighbours(int i) const {
  return std::span<const std::int32_t>(neighbours_)
      .subspan(static_cast<std::size_t>(i) * params_.max_neighbors, neighbour_count_[i]);
}

void OrcaController::decide(const World& world, const SimState& state,
                            std::span<const std::uint8_t> apply, std::span<const int> partner,
                            std::span<Vec3> velocities) {
  const int n = world.size();
  const int k_max = params_.max_neighbors;
  flying_.assign(n, 0);
  for (int i = 0; i < n; ++i) flying_[i] = state.flying(i);
  neighbours_.assign(static_cast<std::size_t>(n) * k_max, -1);
  neighbour_count_.assign(n, 0);
  const double range = params_.sensing_range_m;
  // Cell a hair larger than the range: a query scans the 27 cells around the drone.
  grid_.Build(state.pos, flying_, range * (1.0 + 1e-6));
  const Vec3 s(1.0, 1.0, scale_);
  std::vector<std::pair<double, std::int32_t>> near;
  for (int i = 0; i < n; ++i) {
    if (!apply[i] || !flying_[i]) continue;
    const int own_partner = partner.empty() ? -1 : partner[i];
    grid_.FindNeighbours(state.pos[i], range, &found_);
    near.clear();
    for (const std::int32_t j : found_) {
      if (j == i || j == own_partner) continue;
      near.emplace_back((state.pos[j] - state.pos[i]).squaredNorm(), j);
    }
    const auto keep = std::min<std::size_t>(near.size(), k_max);
    std::partial_sort(near.begin(), near.begin() + keep, near.end());
    planes_.clear();
    const Vec3 own = state.vel[i].cwiseProduct(s);
    for (std::size_t k = 0; k < keep; ++k) {
      const int j = near[k].second;
      neighbours_[static_cast<std::size_t>(i) * k_max + k] = j;
      const double share = apply[j] ? 0.5 : 1.0;
      const Vec3 d = (state.pos[j] - state.pos[i]).cwiseProduct(s);
      const Vec3 w0 = (state.vel[i] - state.vel[j]).cwiseProduct(s);
      const OrcaPlane scaled = orcaPlane(d, w0, own, share, i < j, params_.zone_radius_m, params_);
      // Back to metres: n . (S v - q) >= 0  <=>  (S n) . (v - S^-1 q) >= 0.
      planes_.push_back(
          {scaled.point.cwiseQuotient(s), scaled.normal.cwiseProduct(s).normalized()});
    }
    // The formation partner (3 m away, inside the zone by design): a hard obstacle of the
    // partner radius, in metres.
    if (own_partner >= 0 && flying_[own_partner]) {
      const int j = own_partner;
      planes_.push_back(orcaPlane(state.pos[j] - state.pos[i], state.vel[i] - state.vel[j],
                                  state.vel[i], apply[j] ? 0.5 : 1.0, i < j,
                                  params_.partner_radius_m, params_));
    }
    neighbour_count_[i] = static_cast<std::int32_t>(keep);
    Vec3 preferred = routeFollowVelocity(world, state, i);
    if (headOn(state, i, std::span<const std::pair<double, std::int32_t>>(near).first(keep),
               params_.zone_radius_m)) {
      preferred = turnedLeft(preferred, kHeadOnTurnRad);
    }
    velocities[i] = solveOrcaProgram(planes_, params_.max_speed_mps, preferred).velocity;
  }
}

}  // namespace utm::policy
