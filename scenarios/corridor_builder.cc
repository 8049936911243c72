#include "scenarios/corridor_builder.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>

#include "scenarios/build_helpers.h"
#include "scenarios/input_limits.h"
#include "scenarios/obstacles.h"
#include "scenarios/scenario_error.h"
#include "scenarios/text_diagnostics.h"
#include "utm/rng.h"
#include "utm/route_planner.h"

namespace utm::scenario {
namespace {

utm::Vec3 padPoint(const Vertiport& v, Rng& rng) {
  const double r = v.pad_radius_m() * std::sqrt(rng.uniform());
  const double a = rng.uniform(0.0, 2.0 * std::numbers::pi);
  return toVec3(v.position()) + utm::Vec3(r * std::cos(a), r * std::sin(a), 0.0);
}

// True when every segment of start -> route keeps `margin` from every obstacle.
bool routeClear(const utm::Vec3& start, const std::vector<utm::Vec3>& route,
                const std::vector<utm::Obstacle>& obstacles, double margin,
                PlanningBudget& budget) {
  budget.charge(static_cast<std::int64_t>(route.size() * obstacles.size()));
  utm::Vec3 prev = start;
  for (const utm::Vec3& p : route) {
    if (!segmentClear(prev, p, obstacles, margin)) return false;
    prev = p;
  }
  return true;
}

/// Parallel copy of the polyline start, route[0..] shifted `offset` [m] to the left of the
/// direction of travel (horizontally; offset < 0 shifts to the right). Each point moves along the
/// bisector of the left normals of its neighbouring horizontal legs (vertical legs take the normal
/// of the adjacent horizontal leg), by offset / cos(half the turn angle), capped at twice the
/// offset, so the copy keeps the offset from every leg and never crosses the original. Element 0 of
/// the result is the shifted start, then one point per route point.
std::vector<utm::Vec3> offsetPolyline(const utm::Vec3& start, const std::vector<utm::Vec3>& route,
                                      double offset) {
  std::vector<utm::Vec3> pts{start};
  pts.insert(pts.end(), route.begin(), route.end());
  const int n = static_cast<int>(pts.size());
  // Left normal of each horizontal leg k (pts[k] -> pts[k + 1]); zero for vertical legs.
  std::vector<utm::Vec3> normal(std::max(0, n - 1), utm::Vec3::Zero());
  for (int k = 0; k + 1 < n; ++k) {
    utm::Vec3 d = pts[k + 1] - pts[k];
    d.z() = 0.0;
    if (d.norm() > 1e-6) normal[k] = utm::Vec3(-d.y(), d.x(), 0.0).normalized();
  }
  std::vector<utm::Vec3> out(n);
  for (int k = 0; k < n; ++k) {
    utm::Vec3 in = utm::Vec3::Zero(), next = utm::Vec3::Zero();
    for (int m = k - 1; m >= 0 && in.isZero(); --m) in = normal[m];
    for (int m = k; m + 1 < n && next.isZero(); ++m) next = normal[m];
    if (in.isZero()) in = next;
    if (next.isZero()) next = in;
    utm::Vec3 shift = utm::Vec3::Zero();
    const utm::Vec3 bis = in + next;
    if (bis.norm() > 1e-9) {
      const utm::Vec3 b = bis.normalized();
      const double len = std::min(2.0, 1.0 / std::max(b.dot(in), 1e-9)) * std::abs(offset);
      shift = b * std::copysign(len, offset);
    } else if (!in.isZero()) {
      shift = in * offset;  // a U-turn: keep the incoming side
    }
    out[k] = pts[k] + shift;
  }
  return out;
}

// True when every segment of start -> route lies inside the tube (PolylineTube::containsSegment).
bool routeInside(const utm::Vec3& start, const std::vector<utm::Vec3>& route,
                 const utm::PolylineTube& tube) {
  utm::Vec3 prev = start;
  for (const utm::Vec3& p : route) {
    if (!tube.containsSegment(prev, p)) return false;
    prev = p;
  }
  return true;
}

// Moves p horizontally onto the tube wall when it lies outside the tube (z unchanged).
utm::Vec3 clampToTube(const utm::Vec3& p, const utm::PolylineTube& tube) {
  const utm::PolylineTube::Nearest n = tube.nearest(p);
  if (n.distance <= tube.halfWidth()) return p;
  const utm::Vec2 xy = n.point + (p.head<2>() - n.point) * (tube.halfWidth() / n.distance);
  return utm::Vec3(xy.x(), xy.y(), p.z());
}

// Tube corridors: the takeoff-cruise-landing route from `start` to `goal` (both inside the
// tube) that follows the centreline at altitude `alt` (docs/corridors.md, "Polyline-tube
// corridors"). Waypoints after the start, like RouteResult::waypoints: takeoff top, cruise
// points, cruise end, goal. The chain top -> nearest centreline point -> centreline vertices ->
// nearest centreline point -> cruise end lies inside the tube by construction (each link lies in
// one capsule); a greedy, deterministic shortcut then skips chain points while the straight
// segment stays inside the tube and keeps `margin` from every obstacle.
std::vector<utm::Vec3> tubeRoute(const utm::PolylineTube& tube, const utm::Vec3& start,
                                 const utm::Vec3& goal, double alt,
                                 const std::vector<utm::Obstacle>& obstacles, double margin) {
  const utm::Vec3 top(start.x(), start.y(), alt), end(goal.x(), goal.y(), alt);
  const utm::PolylineTube::Nearest a = tube.nearest(top), b = tube.nearest(end);
  const std::vector<utm::Vec2>& cl = tube.centreline();
  auto at = [alt](const utm::Vec2& xy) { return utm::Vec3(xy.x(), xy.y(), alt); };
  std::vector<utm::Vec3> chain{top, at(a.point)};
  for (int k = a.segment; k < b.segment; ++k) chain.push_back(at(cl[k + 1]));
  for (int k = a.segment; k > b.segment; --k) chain.push_back(at(cl[k]));
  chain.push_back(at(b.point));
  chain.push_back(end);
  std::vector<utm::Vec3> unique{chain.front()};
  for (const utm::Vec3& p : chain) {
    if ((p - unique.back()).norm() > 1e-9) unique.push_back(p);
  }
  auto clear = [&](const utm::Vec3& p, const utm::Vec3& q) {
    return segmentClear(p, q, obstacles, margin);
  };
  std::vector<utm::Vec3> route{unique.front()};
  for (std::size_t i = 0; i + 1 < unique.size();) {
    std::size_t j = unique.size() - 1;
    while (j > i + 1 &&
           !(tube.containsSegment(unique[i], unique[j]) && clear(unique[i], unique[j])))
      --j;
    route.push_back(unique[j]);
    i = j;
  }
  route.push_back(goal);
  return route;
}

Fleet buildUnlocated(const CorridorScenario& c, std::uint64_t seed, const CorridorOptions& options,
                     const std::string& display_name) {
  Fleet fleet;
  World& w = fleet.world;
  w.name = c.name();
  if (c.has_tube()) {
    fleet.tube.emplace(toTube(c));
    w.airspace = fleet.tube->bounds();
  } else {
    w.airspace = utm::Aabb{toVec3(c.volume().min()), toVec3(c.volume().max())};
  }
  const std::optional<utm::PolylineTube>& tube = fleet.tube;
  for (const Obstacle& o : c.obstacle()) w.obstacles.push_back(toObstacle(o));
  applySimulation(c.simulation(), c.sensors(), w);
  w.sim.cruise_altitude = 0.5 * (c.altitude_min_m() + c.altitude_max_m());
  w.rules.mode = AdversaryMode::kSingleAttack;
  w.sim.collision_scope = utm::CollisionScope::kAllPairs;
  w.seed = seed;
  try {
    w.clearance = std::make_shared<const ClearanceMap>(w.airspace, w.obstacles,
                                                       c.planning().octree_resolution_m());
  } catch (const ClearanceMapError& e) {
    const std::string field =
        e.cause() == ClearanceMapError::Cause::kObstacle ? fmt::format("obstacle[{}]", e.obstacle())
        : e.cause() == ClearanceMapError::Cause::kAirspace ? (c.has_tube() ? "tube" : "volume")
                                                           : "planning.octree_resolution_m";
    throw ScenarioError(display_name, 0, 0, field, field + ": " + e.what());
  }
  const Separation& sep = c.separation();
  fleet.conflict.collision_radius_m = sep.collision_radius_m();
  fleet.conflict.nmac_radius_m = sep.nmac_radius_m();
  fleet.conflict.nmac_half_height_m = sep.nmac_half_height_m();
  fleet.conflict.protected_radius_m = sep.protected_radius_m();
  fleet.conflict.protected_half_height_m = sep.protected_half_height_m();
  fleet.conflict.lookahead_s = sep.lookahead_s();
  try {
    fleet.conflict.Validate();
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(display_name, 0, 0, "separation", std::string("separation: ") + e.what());
  }
  const TrafficMix& mix = c.mix();
  fleet.pursuit_lead_s = mix.pursuit_lead_s();

  // Independent streams: departures, flight draws, interceptors.
  Rng rng_dep(deriveSeed(seed, 1));
  Rng rng_flight(deriveSeed(seed, 2));
  Rng rng_int(deriveSeed(seed, 3));

  // 1. Departure times.
  std::vector<double> departs;
  const Demand& d = c.demand();
  if (options.flights > 0 || d.has_concurrent()) {
    const int n = options.flights > 0 ? options.flights : d.concurrent().flights();
    const double window = d.has_concurrent() ? d.concurrent().departure_window_s() : 10.0;
    for (int k = 0; k < n; ++k) departs.push_back(rng_dep.uniform(0.0, window));
  } else {
    const double rate = d.flow().flights_per_hour() / 3600.0;
    double t = 0.0;
    while (true) {
      t += -std::log(1.0 - rng_dep.uniform()) / rate;
      if (t > d.flow().duration_s()) break;
      departs.push_back(t);
    }
  }
  std::sort(departs.begin(), departs.end());

  // 2. Flights. Cruise routes are planned once per (origin, destination, layer) between the pad
  // centres and shared by every flight of that triple (offset to the flight's own pad points).
  // Tube corridors plan every flight along the centreline instead (tubeRoute, no cache).
  const int layers = c.altitude_layers();
  PlanningBudget budget(display_name, "the corridor's routes", w.obstacles.size());
  std::map<std::tuple<int, int, int>, std::vector<utm::Vec3>> cruise_cache;
  auto cruise = [&](int o, int dst, int l) -> const std::vector<utm::Vec3>& {
    auto key = std::make_tuple(o, dst, l);
    auto it = cruise_cache.find(key);
    if (it != cruise_cache.end()) return it->second;
    RouteRequest req;
    req.start = toVec3(c.vertiport(o).position());
    req.goal = toVec3(c.vertiport(dst).position());
    req.cruise_altitude_m = layerAltitude(c, l);
    req.airspace = w.airspace;
    req.obstacles = &w.obstacles;
    req.clearance_margin_m = c.planning().clearance_margin_m();
    req.max_evaluations = c.planning().max_evaluations();
    req.seed = deriveSeed(seed, 1000 + (o * 131 + dst) * 17 + l);
    RouteResult r = budget.plan(req);
    if (r.status != RouteResult::Status::kOk) {
      throw ScenarioError(
          display_name, 0, 0, fmt::format("vertiport[{}]", o),
          fmt::format("vertiport[{}]: no route from vertiport '{}' to '{}' at {} m: {}", o,
                      c.vertiport(o).id(), c.vertiport(dst).id(), req.cruise_altitude_m,
                      r.message));
    }
    return cruise_cache.emplace(key, std::move(r.waypoints)).first->second;
  };

  const double coop_share = mix.cooperative() / (mix.cooperative() + mix.noncooperative());
  const double speed = w.sim.move_delta / w.sim.dt;
  auto steps = [&](double t) { return static_cast<int>(std::llround(t / w.sim.dt)); };
  auto push = [&](AgentSpec spec, FlightKind kind, int depart, int partner) {
    spec.nominal_length = polylineLength(spec.start, spec.route);
    spec.depart_step = depart;
    w.agents.push_back(std::move(spec));
    fleet.kind.push_back(kind);
    fleet.partner.push_back(partner);
    return static_cast<int>(w.agents.size()) - 1;
  };
  const int nv = c.vertiport_size();
  double longest = 0.0;
  std::vector<int> leaders;
  for (std::size_t k = 0; k < departs.size(); ++k) {
    const int o = static_cast<int>(rng_flight.below(nv));
    const int dst = (o + 1 + static_cast<int>(rng_flight.below(nv - 1))) % nv;
    const int l = static_cast<int>(rng_flight.below(layers));
    const bool coop = rng_flight.uniform() < coop_share;
    const utm::Vec3 start = padPoint(c.vertiport(o), rng_flight);
    const utm::Vec3 goal = padPoint(c.vertiport(dst), rng_flight);
    const double alt = layerAltitude(c, l);
    const double margin = 0.5 * c.planning().clearance_margin_m();
    AgentSpec spec;
    spec.id = fmt::format("f{}-{}-{}", k, c.vertiport(o).id(), c.vertiport(dst).id());
    spec.role = utm::Role::kHero;
    spec.start = start;
    spec.goal = goal;
    // Tube routes: along the centreline, then verified (a pad next to a building can still make
    // the takeoff column or the link to the centreline pass too close to it).
    auto planTube = [&](AgentSpec& a) {
      a.route =
          tubeRoute(*tube, a.start, a.goal, alt, w.obstacles, c.planning().clearance_margin_m());
      if (!routeClear(a.start, a.route, w.obstacles, margin, budget)) {
        throw ScenarioError(display_name, 0, 0, fmt::format("vertiport[{}]", o),
                            fmt::format("vertiport[{}]: no route for flight '{}' inside the tube: "
                                        "it passes "
                                        "within {} m of a building between its pad and the "
                                        "centreline",
                                        o, a.id, margin));
      }
    };
    if (tube) {
      planTube(spec);
    } else {
      const std::vector<utm::Vec3>& base = cruise(o, dst, l);
      spec.route.push_back(utm::Vec3(start.x(), start.y(), alt));
      for (std::size_t m = 1; m + 2 < base.size(); ++m) spec.route.push_back(base[m]);
      spec.route.push_back(utm::Vec3(goal.x(), goal.y(), alt));
      spec.route.push_back(goal);
    }
    auto planOwn = [&](AgentSpec& a, std::uint64_t stream) {
      RouteRequest req;
      req.start = a.start;
      req.goal = a.goal;
      req.cruise_altitude_m = alt;
      req.airspace = w.airspace;
      req.obstacles = &w.obstacles;
      req.clearance_margin_m = c.planning().clearance_margin_m();
      req.max_evaluations = c.planning().max_evaluations();
      req.seed = deriveSeed(seed, stream);
      RouteResult r = budget.plan(req);
      if (r.status != RouteResult::Status::kOk) {
        throw ScenarioError(
            display_name, 0, 0, fmt::format("vertiport[{}]", o),
            fmt::format("vertiport[{}]: no route for flight '{}': {}", o, a.id, r.message));
      }
      a.route = std::move(r.waypoints);
    };
    // The shared cruise was planned from the pad centres: re-plan a flight whose own pad points
    // make it pass closer than half the margin to a building.
    if (!tube && !routeClear(spec.start, spec.route, w.obstacles, margin, budget)) {
      planOwn(spec, 5000000 + 2 * k);
    }
    const int depart = steps(departs[k]);
    const int lead =
        push(spec, coop ? FlightKind::kCooperative : FlightKind::kNonCooperative, depart, -1);
    leaders.push_back(lead);
    longest = std::max(longest, w.agents[lead].nominal_length);
    if (coop) {
      // The Friend flies the leader's route shifted sideways (template: +3 m), on the left, or
      // on the right when the left copy passes too close to a building. When neither is clear
      // the leader flies alone: an independently planned Friend route would cross the leader's.
      auto inside = [&](const utm::Vec3& p) {
        const utm::Vec3 q = p.cwiseMax(w.airspace.lo).cwiseMin(w.airspace.hi);
        return tube ? clampToTube(q, *tube) : q;
      };
      AgentSpec f;
      f.id = spec.id + "-friend";
      f.role = utm::Role::kFriend;
      bool clear = false;
      for (const double side : {1.0, -1.0}) {
        const std::vector<utm::Vec3> shifted =
            offsetPolyline(spec.start, spec.route, side * mix.formation_offset_m());
        f.start = inside(shifted.front());
        f.route.clear();
        for (std::size_t m = 1; m < shifted.size(); ++m) f.route.push_back(inside(shifted[m]));
        f.goal = f.route.back();
        clear = routeClear(f.start, f.route, w.obstacles, margin, budget) &&
                (!tube || routeInside(f.start, f.route, *tube));
        if (clear) break;
      }
      if (!clear) continue;
      const int fi = push(f, FlightKind::kCooperative, depart, lead);
      fleet.partner[lead] = fi;
      longest = std::max(longest, w.agents[fi].nominal_length);
    }
  }
  int last_depart = 0;
  for (const AgentSpec& a : w.agents) last_depart = std::max(last_depart, a.depart_step);

  // 3. Interceptors (template geometry: spawn abeam of an encounter point on the target's
  // cruise leg, timed to arrive there with the target).
  if (mix.interceptor_rate() > 0.0) {
    const double deg = std::numbers::pi / 180.0;
    int count = 0;
    for (const int t : leaders) {
      if (rng_int.uniform() >= mix.interceptor_rate()) continue;
      const AgentSpec& a = w.agents[t];
      // Cruise leg: route[0] (takeoff top) .. route[size-2] (cruise end).
      const double climb = (a.route.front() - a.start).norm();
      double cruise_len = 0.0;
      for (std::size_t m = 1; m + 1 < a.route.size(); ++m) {
        cruise_len += (a.route[m] - a.route[m - 1]).norm();
      }
      const double f = rng_int.uniform(mix.encounter_fraction_min(), mix.encounter_fraction_max());
      const double dist = rng_int.uniform(mix.spawn_distance_min_m(), mix.spawn_distance_max_m());
      const double bearing =
          rng_int.uniform(mix.spawn_bearing_min_deg(), mix.spawn_bearing_max_deg()) * deg *
          (rng_int.uniform() < 0.5 ? -1.0 : 1.0);
      const double dz = rng_int.uniform(-1.0, 1.0) * mix.spawn_altitude_jitter_m();
      if (cruise_len <= 1e-6) continue;
      double along = f * cruise_len;
      utm::Vec3 enc = a.route.front(), track = utm::Vec3::UnitX();
      for (std::size_t m = 1; m + 1 < a.route.size(); ++m) {
        const utm::Vec3 seg = a.route[m] - a.route[m - 1];
        const double len = seg.norm();
        if (len <= 1e-9) continue;
        track = seg / len;
        if (along <= len) {
          enc = a.route[m - 1] + track * along;
          break;
        }
        along -= len;
        enc = a.route[m];
      }
      utm::Vec3 th(track.x(), track.y(), 0.0);
      th = th.norm() > 1e-9 ? th.normalized() : utm::Vec3::UnitX();
      const utm::Vec3 left(-th.y(), th.x(), 0.0);
      utm::Vec3 spawn = enc + dist * (std::cos(bearing) * th + std::sin(bearing) * left);
      spawn.z() += dz;
      spawn = spawn.cwiseMax(w.airspace.lo).cwiseMin(w.airspace.hi);
      if (tube) spawn = clampToTube(spawn, *tube);
      bool blocked = false;
      for (const utm::Obstacle& ob : w.obstacles) blocked = blocked || ob.contains(spawn, 0.5);
      if (blocked) continue;
      const double arrive = w.agents[t].depart_step * w.sim.dt + (climb + f * cruise_len) / speed;
      const int spawn_step = std::max(0, steps(arrive - dist / speed));
      AgentSpec spec;
      spec.id = fmt::format("i{}-{}", count++, a.id);
      spec.role = utm::Role::kAdversary;  // action frame faces spec.target (referenceDirection)
      spec.target = t;
      spec.start = spawn;
      spec.goal = enc;
      spec.route = {enc};
      spec.expire_step = spawn_step + steps(3.0 * dist / speed + 10.0);
      push(spec, FlightKind::kInterceptor, spawn_step, -1);
      last_depart = std::max(last_depart, spawn_step);
    }
  }
  w.hero = w.friend_ = w.adversary = -1;
  const double tail = d.has_tail_s() ? d.tail_s() : 2.0 * longest / speed;
  // Bounded before converting: the run's steps and its drones x steps (input_limits.h).
  const double run_steps = last_depart + std::round(tail / w.sim.dt);
  const double fleet_steps = run_steps * static_cast<double>(w.agents.size());
  if (run_steps > kMaxSteps || fleet_steps > kMaxFleetSteps) {
    const std::string field = d.has_tail_s() ? "demand.tail_s" : "demand";
    throw ScenarioError(
        display_name, 0, 0, field,
        fmt::format("{}: the run would take {} steps ({} the last departure, tail {} s{}) with {} "
                    "drones, {} drone-steps; the limits are {} steps and {} drone-steps "
                    "(input_limits.h)",
                    field, formatNumber(run_steps), last_depart, formatNumber(tail),
                    d.has_tail_s() ? "" : ": the default, 2 x the longest nominal flight time",
                    w.agents.size(), formatNumber(fleet_steps), kMaxSteps,
                    formatNumber(kMaxFleetSteps)));
  }
  fleet.max_steps = std::max(1, last_depart + steps(tail));
  w.sim.max_steps = fleet.max_steps;
  fleet.validate();
  return fleet;
}

}  // namespace

void checkFleetBudget(const CorridorScenario& c, const CorridorOptions& options,
                      const std::string& display_name) {
  const Demand& d = c.demand();
  const bool own = options.flights <= 0;
  const double flights = !own ? options.flights
                         : d.has_concurrent()
                             ? d.concurrent().flights()
                             : d.flow().flights_per_hour() * d.flow().duration_s() / 3600.0;
  const std::string field = !own                 ? ""
                            : d.has_concurrent() ? "demand.concurrent.flights"
                                                 : "demand.flow.flights_per_hour";
  auto refuse = [&](const std::string& what) {
    if (own) throw ScenarioError(display_name, 0, 0, field, field + ": " + what);
    throw std::invalid_argument(fmt::format("{} flights: {}", options.flights, what));
  };
  if (flights > kMaxFlights) {
    refuse(fmt::format("more than {} flights (scenarios/input_limits.h)", kMaxFlights));
  }
  if (c.has_tube()) {
    const double chain = c.tube().centreline_size() + 3.0;
    const double tests = flights * chain * chain / 2.0;
    if (tests > kMaxTubeRouteTests) {
      refuse(fmt::format(
          "{:.0f} flights along a tube of {} centreline points need up to {:.3g} route tests "
          "(flights x (points + 3)^2 / 2), more than {:.0g} (scenarios/input_limits.h): use "
          "fewer flights or centreline points",
          std::round(flights), c.tube().centreline_size(), tests, kMaxTubeRouteTests));
    }
  }
}

Fleet buildCorridorFleet(const CorridorScenario& c, std::uint64_t seed,
                         const CorridorOptions& options, const std::string& display_name) {
  try {
    checkFleetBudget(c, options, display_name);
    return buildUnlocated(c, seed, options, display_name);
  } catch (const ScenarioError& e) {
    throw locateBuildError(e, CorridorScenario::descriptor());
  }
}

}  // namespace utm::scenario
