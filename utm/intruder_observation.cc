#include "utm/intruder_observation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>

#include "utm/actions.h"
#include "utm/route_progress.h"
#include "utm/step.h"

namespace utm {

namespace {

/// Components of world vector `v` in frame (forward, left, up).
struct FrameView {
  Vec3 f, l;
  Vec3 operator()(const Vec3& v) const { return Vec3(v.dot(f), v.dot(l), v.z()); }
};

void put(std::span<float> out, int at, const Vec3& v) {
  out[at] = static_cast<float>(v.x());
  out[at + 1] = static_cast<float>(v.y());
  out[at + 2] = static_cast<float>(v.z());
}

Vec3 capLength(const Vec3& v, double cap) {
  const double n = v.norm();
  return n > cap ? Vec3(v * (cap / n)) : v;
}

/// Distance [m] to the boundary of the cylinder of radius r and half-height h around the
/// drone, with vertical distances scaled by r / h: < 0 inside, 0 on the boundary.
double zoneMargin(double horizontal, double vertical, double r, double h) {
  return std::max(horizontal - r, (vertical - h) * (r / h));
}

/// Largest zoneMargin of an intruder within `range` [m] (horizontal and vertical <= range): the
/// vertical term is scaled by r / h, so it can exceed the range when the zone is flat.
double zoneMarginMax(double range, double r, double h) {
  return std::max(range - r, (range - h) * (r / h));
}

/// Closest point of the current leg (previous waypoint, or the start, to the next waypoint).
Vec3 closestOnLeg(const AgentSpec& spec, int next, const Vec3& p) {
  if (spec.route.empty()) return p;
  const Vec3& b = spec.route[next];
  const Vec3& a = next > 0 ? spec.route[next - 1] : spec.start;
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 < 1e-12) return b;
  const double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  return a + t * ab;
}

struct Ranked {
  double time_to_loss;
  double distance;
  std::int32_t index;
  bool loss;  // in LoS (not part of the key: implied by time_to_loss == 0)
  bool operator<(const Ranked& o) const {
    return std::tie(time_to_loss, distance, index) < std::tie(o.time_to_loss, o.distance, o.index);
  }
};

/// Geometry of intruder b seen from drone a (b minus a).
struct PairGeometry {
  double distance = 0, horizontal = 0, vertical = 0;
  double t_cpa = 0, dcpa_h = 0, dcpa_v = 0;
};

/// Time to loss of separation of the pair [s] in [0, horizon] (0 in LoS), from the detector's
/// LoS interval looking ahead as far as the horizon; `loss` is set when in LoS.
double timeToLoss(const IntruderObservationParams& p, const Vec3& pa, const Vec3& va,
                  const Vec3& pb, const Vec3& vb, bool& loss) {
  ConflictParams zones = p.zones;
  zones.lookahead_s = p.horizon_s;
  const PairEncounter e = EvaluatePair(zones, pa, va, pb, vb);
  loss = e.loss();
  return loss ? 0.0 : e.conflict() ? std::clamp(e.t_in_s, 0.0, p.horizon_s) : p.horizon_s;
}

/// The pair's geometry; time_to_loss and loss are the caller's (timeToLoss, from the ranking).
PairGeometry measure(const Vec3& pa, const Vec3& va, const Vec3& pb, const Vec3& vb) {
  PairGeometry g;
  const Vec3 d = pb - pa, v = vb - va;
  g.horizontal = std::hypot(d.x(), d.y());
  g.vertical = std::abs(d.z());
  g.distance = d.norm();
  const double vh2 = v.x() * v.x() + v.y() * v.y();
  g.t_cpa = vh2 >= 1e-18 ? -(d.x() * v.x() + d.y() * v.y()) / vh2 : 0.0;
  g.dcpa_h = std::hypot(d.x() + v.x() * g.t_cpa, d.y() + v.y() * g.t_cpa);
  g.dcpa_v = std::abs(d.z() + v.z() * g.t_cpa);
  return g;
}

void addVec(std::vector<Feature>& out, const std::string& prefix, const std::string& group,
            const std::string& unit, double lo, double hi) {
  for (const char* axis : {"fwd", "left", "up"})
    out.push_back({prefix + "_" + axis, group, unit, lo, hi});
}

}  // namespace

void IntruderObservationParams::validate() const {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("IntruderObservationParams: " + what);
  };
  if (max_intruders < 1 || max_intruders > 64) {
    fail("max_intruders = " + std::to_string(max_intruders) + ": must be in [1, 64]");
  }
  if (!(sensing_range_m > 0)) fail("sensing_range_m must be > 0");
  if (!(horizon_s > 0)) fail("horizon_s must be > 0");
  if (!(waypoint_cap_m > 0)) fail("waypoint_cap_m must be > 0");
  if (!(route_cap_m > 0)) fail("route_cap_m must be > 0");
  if (neighbour_cap < 1) fail("neighbour_cap must be >= 1");
  zones.Validate();
}

std::vector<Feature> intruderFeatureSchema(const World& w, const IntruderObservationParams& p) {
  const double speed = w.sim.move_delta / w.sim.dt;
  const double range = p.sensing_range_m;
  std::vector<Feature> f;
  f.reserve(static_cast<std::size_t>(p.dim()));
  addVec(f, "own_vel", "own", "m/s", -speed, speed);
  f.push_back({"leg_slope", "own", "1", -1, 1});
  addVec(f, "waypoint", "goal", "m", -p.waypoint_cap_m, p.waypoint_cap_m);
  f.push_back({"route_remaining", "goal", "m", 0, p.route_cap_m});
  f.push_back({"cross_track_left", "goal", "m", -range, range});
  f.push_back({"cross_track_up", "goal", "m", -range, range});
  for (const char* name : {"cl_forward", "cl_back", "cl_left", "cl_right", "cl_up", "cl_down"}) {
    f.push_back({name, "clearance", "m", 0, w.sensors.lidar_range});
  }
  f.push_back({"altitude", "own", "m", 0, w.airspace.size().z()});
  f.push_back({"neighbours", "traffic", "1", 0, double(p.neighbour_cap)});
  f.push_back({"partner_present", "friend", "1", 0, 1});
  addVec(f, "partner_rel", "friend", "m", -range, range);
  addVec(f, "partner_rel_vel", "friend", "m/s", -2 * speed, 2 * speed);
  for (int k = 0; k < p.max_intruders; ++k) {
    const std::string s = "i" + std::to_string(k) + "_";
    const std::string g = "intruder" + std::to_string(k);
    addVec(f, s + "rel", g, "m", -range, range);
    addVec(f, s + "rel_vel", g, "m/s", -2 * speed, 2 * speed);
    f.push_back({s + "distance", g, "m", 0, range});
    f.push_back(
        {s + "protected_margin", g, "m", -p.zones.protected_radius_m,
         zoneMarginMax(range, p.zones.protected_radius_m, p.zones.protected_half_height_m)});
    f.push_back({s + "nmac_margin", g, "m", -p.zones.nmac_radius_m,
                 zoneMarginMax(range, p.zones.nmac_radius_m, p.zones.nmac_half_height_m)});
    f.push_back({s + "bearing_sin", g, "1", -1, 1});
    f.push_back({s + "bearing_cos", g, "1", -1, 1});
    f.push_back({s + "tcpa", g, "s", -p.horizon_s, p.horizon_s});
    f.push_back({s + "dcpa_horizontal", g, "m", 0, range});
    f.push_back({s + "dcpa_vertical", g, "m", 0, range});
    f.push_back({s + "time_to_loss", g, "s", 0, p.horizon_s});
    f.push_back({s + "loss", g, "1", 0, 1});
    f.push_back({s + "cooperative", g, "1", 0, 1});
  }
  return f;
}

void intruderMaskOf(std::span<const float> obs, std::span<float> mask) {
  for (std::size_t k = 0; k < mask.size(); ++k) {
    mask[k] = obs[kFleetOwnDim + k * kFleetIntruderDim + kFiDistance] > 0.0f ? 1.0f : 0.0f;
  }
}

void rankIntruders(const SimState& s, const SpatialGrid& grid, int self, int partner,
                   const IntruderObservationParams& p, IntruderScratch& scratch) {
  grid.FindNeighbours(s.pos[self], p.sensing_range_m, &scratch.neighbours);
  // Insertion into a sorted list of the K best by (time to loss, distance, index); K is small.
  constexpr int kMaxSlots = 64;
  std::array<Ranked, kMaxSlots + 1> best;
  int n = 0;
  for (const std::int32_t j : scratch.neighbours) {
    if (j == self || j == partner || !s.flying(j)) continue;
    // Only the ranking key: the slots' full geometry is measured for the K kept.
    bool loss = false;
    const double t = timeToLoss(p, s.pos[self], s.vel[self], s.pos[j], s.vel[j], loss);
    const Ranked r{t, (s.pos[j] - s.pos[self]).norm(), j, loss};
    if (n == p.max_intruders && !(r < best[n - 1])) continue;
    int at = n;
    while (at > 0 && r < best[at - 1]) {
      best[at] = best[at - 1];
      --at;
    }
    best[at] = r;
    n = std::min(n + 1, p.max_intruders);
  }
  scratch.ranked.clear();
  scratch.time_to_loss.clear();
  scratch.loss.clear();
  for (int k = 0; k < n; ++k) {
    scratch.ranked.push_back(best[k].index);
    scratch.time_to_loss.push_back(best[k].time_to_loss);
    scratch.loss.push_back(best[k].loss ? 1 : 0);
  }
}

void buildIntruderObservation(const World& w, const SimState& s, const SpatialGrid& grid,
                              std::span<const std::uint8_t> cooperative, int self, int partner,
                              const IntruderObservationParams& p, std::span<float> out,
                              std::span<float> mask, IntruderScratch& scratch) {
  std::fill(out.begin(), out.end(), 0.0f);
  std::fill(mask.begin(), mask.end(), 0.0f);
  const Vec3& pos = s.pos[self];
  const ActionFrame frame = makeActionFrame(referenceDirection(w, s, self), s.heading[self]);
  const FrameView view{frame.forward, frame.left};
  const AgentSpec& spec = w.agents[self];
  const int next = s.waypoint[self];
  const Vec3 waypoint = spec.route.empty() ? spec.goal : spec.route[next];

  put(out, kFoVelF, view(s.vel[self]));
  out[kFoLegSlope] = static_cast<float>(std::sin(frame.elevation));
  put(out, kFoWaypointF, view(capLength(waypoint - pos, p.waypoint_cap_m)));
  out[kFoRouteRemaining] =
      static_cast<float>(std::min(remainingRouteLength(spec, next, pos), p.route_cap_m));
  const Vec3 off = view(capLength(closestOnLeg(spec, next, pos) - pos, p.sensing_range_m));
  out[kFoCrossTrackL] = static_cast<float>(off.y());
  out[kFoCrossTrackU] = static_cast<float>(off.z());
  const auto cl = w.clearance->sectors(pos, frame.forward, w.sensors.lidar_range, w.airspace);
  for (int k = 0; k < 6; ++k) out[kFoClForward + k] = static_cast<float>(cl[k]);
  out[kFoAltitude] = static_cast<float>(pos.z() - w.airspace.lo.z());
  if (partner >= 0 && partner != self && s.flying(partner)) {
    out[kFoPartnerPresent] = 1.0f;
    put(out, kFoPartnerRelF, view(s.pos[partner] - pos));
    put(out, kFoPartnerRelVelF, view(s.vel[partner] - s.vel[self]));
  }

  rankIntruders(s, grid, self, partner, p, scratch);
  const std::vector<std::int32_t>& ranked = scratch.ranked;
  int neighbours = 0;
  for (const std::int32_t j : scratch.neighbours) {
    if (j != self && j != partner && s.flying(j)) ++neighbours;
  }
  out[kFoNeighbours] = static_cast<float>(std::min(neighbours, p.neighbour_cap));

  const double range = p.sensing_range_m;
  for (std::size_t k = 0; k < ranked.size(); ++k) {
    const int j = ranked[k];
    const PairGeometry g = measure(pos, s.vel[self], s.pos[j], s.vel[j]);
    const std::span<float> slot =
        out.subspan(kFleetOwnDim + k * kFleetIntruderDim, kFleetIntruderDim);
    const Vec3 rel = view(s.pos[j] - pos);
    put(slot, kFiRelF, rel);
    put(slot, kFiRelVelF, view(s.vel[j] - s.vel[self]));
    slot[kFiDistance] = static_cast<float>(g.distance);
    slot[kFiProtectedMargin] = static_cast<float>(zoneMargin(
        g.horizontal, g.vertical, p.zones.protected_radius_m, p.zones.protected_half_height_m));
    slot[kFiNmacMargin] = static_cast<float>(
        zoneMargin(g.horizontal, g.vertical, p.zones.nmac_radius_m, p.zones.nmac_half_height_m));
    const double h = std::hypot(rel.x(), rel.y());
    slot[kFiBearingSin] = h > 1e-9 ? static_cast<float>(rel.y() / h) : 0.0f;
    slot[kFiBearingCos] = h > 1e-9 ? static_cast<float>(rel.x() / h) : 1.0f;
    slot[kFiTcpa] = static_cast<float>(std::clamp(g.t_cpa, -p.horizon_s, p.horizon_s));
    slot[kFiDcpaHorizontal] = static_cast<float>(std::min(g.dcpa_h, range));
    slot[kFiDcpaVertical] = static_cast<float>(std::min(g.dcpa_v, range));
    slot[kFiTimeToLoss] = static_cast<float>(scratch.time_to_loss[k]);
    slot[kFiLoss] = scratch.loss[k] != 0 ? 1.0f : 0.0f;
    slot[kFiCooperative] =
        (static_cast<std::size_t>(j) < cooperative.size() && cooperative[j] != 0) ? 1.0f : 0.0f;
    mask[k] = 1.0f;
  }
}

}  // namespace utm
