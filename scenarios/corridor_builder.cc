#include "scenarios/corridor_builder.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <tuple>

#include "scenarios/obstacles.h"
#include "scenarios/scenario_error.h"
#include "utm/rng.h"
#include "utm/route_planner.h"

namespace utm::scenario {
namespace {

double polylineLength(const utm::Vec3& start, const std::vector<utm::Vec3>& route) {
  double length = 0.0;
  utm::Vec3 prev = start;
  for (const utm::Vec3& w : route) {
    length += (w - prev).norm();
    prev = w;
  }
  return length;
}

utm::Vec3 padPoint(const Vertiport& v, Rng& rng) {
  const double r = v.pad_radius_m() * std::sqrt(rng.uniform());
  const double a = rng.uniform(0.0, 2.0 * std::numbers::pi);
  return toVec3(v.position()) + utm::Vec3(r * std::cos(a), r * std::sin(a), 0.0);
}

// True when every segment of start -> route keeps `margin` from every obstacle.
bool routeClear(const utm::Vec3& start, const std::vector<utm::Vec3>& route,
                const std::vector<utm::Obstacle>& obstacles, double margin) {
  utm::Vec3 prev = start;
  for (const utm::Vec3& p : route) {
    for (const utm::Obstacle& o : obstacles) {
      if (segmentObstacleDistance(prev, p, o) < margin) return false;
    }
    prev = p;
  }
  return true;
}

}  // namespace

Fleet buildCorridorFleet(const CorridorScenario& c, std::uint64_t seed,
                         const CorridorOptions& options, const std::string& display_name) {
  Fleet fleet;
  World& w = fleet.world;
  w.name = c.name();
  w.airspace = utm::Aabb{toVec3(c.volume().min()), toVec3(c.volume().max())};
  for (const Obstacle& o : c.obstacle()) w.obstacles.push_back(toObstacle(o));
  const Simulation& sim = c.simulation();
  w.sim.dt = sim.dt_s();
  w.sim.move_delta = sim.move_delta_m();
  w.sim.collision_radius = sim.collision_radius_m();
  w.sim.evasion_range = sim.evasion_range_m();
  w.sim.goal_radius = sim.goal_radius_m();
  w.sim.separation_shaping = sim.separation_shaping_m();
  w.sim.cruise_altitude = 0.5 * (c.altitude_min_m() + c.altitude_max_m());
  w.sensors.camera_range = c.sensors().camera_range_m();
  w.sensors.lidar_range = c.sensors().lidar_range_m();
  w.sensors.gps_sigma = c.sensors().gps_noise_sigma_m();
  w.sensors.v2v = c.sensors().v2v();
  w.sensors.ttc_cap = c.sensors().ttc_cap_s();
  w.rules.mode = AdversaryMode::kSingleAttack;
  w.seed = seed;
  w.clearance = std::make_shared<const ClearanceMap>(w.airspace, w.obstacles,
                                                     c.planning().octree_resolution_m());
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
    throw ScenarioError(display_name, 0, 0, "separation", e.what());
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
  const int layers = c.altitude_layers();
  auto layerAltitude = [&](int l) {
    return layers == 1
               ? 0.5 * (c.altitude_min_m() + c.altitude_max_m())
               : c.altitude_min_m() + (c.altitude_max_m() - c.altitude_min_m()) * l / (layers - 1);
  };
  std::map<std::tuple<int, int, int>, std::vector<utm::Vec3>> cruise_cache;
  auto cruise = [&](int o, int dst, int l) -> const std::vector<utm::Vec3>& {
    auto key = std::make_tuple(o, dst, l);
    auto it = cruise_cache.find(key);
    if (it != cruise_cache.end()) return it->second;
    RouteRequest req;
    req.start = toVec3(c.vertiport(o).position());
    req.goal = toVec3(c.vertiport(dst).position());
    req.cruise_altitude_m = layerAltitude(l);
    req.airspace = w.airspace;
    req.obstacles = &w.obstacles;
    req.clearance_margin_m = c.planning().clearance_margin_m();
    req.time_limit_s = c.planning().time_limit_s();
    req.seed = deriveSeed(seed, 1000 + (o * 131 + dst) * 17 + l);
    RouteResult r = planNominalRoute(req);
    if (r.status != RouteResult::Status::kOk) {
      throw ScenarioError(
          display_name, 0, 0, "vertiport",
          fmt::format("no route from vertiport '{}' to '{}' at {} m: {}", c.vertiport(o).id(),
                      c.vertiport(dst).id(), req.cruise_altitude_m, r.message));
    }
    return cruise_cache.emplace(key, std::move(r.waypoints)).first->second;
  };

  const double coop_share = mix.cooperative() / (mix.cooperative() + mix.noncooperative());
  const double speed = w.sim.move_delta / w.sim.dt;
  auto steps = [&](double t) { return static_cast<int>(std::llround(t / w.sim.dt)); };
  auto push = [&](AgentSpec spec, FlightKind kind, int depart, int partner) {
    spec.nominal_length = polylineLength(spec.start, spec.route);
    w.agents.push_back(std::move(spec));
    fleet.kind.push_back(kind);
    fleet.depart_step.push_back(depart);
    fleet.partner.push_back(partner);
    fleet.expire_step.push_back(-1);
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
    const std::vector<utm::Vec3>& base = cruise(o, dst, l);
    const double alt = layerAltitude(l);
    AgentSpec spec;
    spec.id = fmt::format("f{}-{}-{}", k, c.vertiport(o).id(), c.vertiport(dst).id());
    spec.role = utm::Role::kHero;
    spec.start = start;
    spec.goal = goal;
    spec.route.push_back(utm::Vec3(start.x(), start.y(), alt));
    for (std::size_t m = 1; m + 2 < base.size(); ++m) spec.route.push_back(base[m]);
    spec.route.push_back(utm::Vec3(goal.x(), goal.y(), alt));
    spec.route.push_back(goal);
    auto planOwn = [&](AgentSpec& a, std::uint64_t stream) {
      RouteRequest req;
      req.start = a.start;
      req.goal = a.goal;
      req.cruise_altitude_m = alt;
      req.airspace = w.airspace;
      req.obstacles = &w.obstacles;
      req.clearance_margin_m = c.planning().clearance_margin_m();
      req.time_limit_s = c.planning().time_limit_s();
      req.seed = deriveSeed(seed, stream);
      RouteResult r = planNominalRoute(req);
      if (r.status != RouteResult::Status::kOk) {
        throw ScenarioError(display_name, 0, 0, "vertiport",
                            fmt::format("no route for flight '{}': {}", a.id, r.message));
      }
      a.route = std::move(r.waypoints);
    };
    const double margin = 0.5 * c.planning().clearance_margin_m();
    // The shared cruise was planned from the pad centres: re-plan a flight whose own pad points
    // make it pass closer than half the margin to a building.
    if (!routeClear(spec.start, spec.route, w.obstacles, margin)) planOwn(spec, 5000000 + 2 * k);
    const int depart = steps(departs[k]);
    const int lead =
        push(spec, coop ? FlightKind::kCooperative : FlightKind::kNonCooperative, depart, -1);
    leaders.push_back(lead);
    longest = std::max(longest, w.agents[lead].nominal_length);
    if (coop) {
      utm::Vec3 dir = goal - start;
      dir.z() = 0.0;
      dir = dir.norm() > 1e-9 ? dir.normalized() : utm::Vec3::UnitX();
      const utm::Vec3 off = utm::Vec3(-dir.y(), dir.x(), 0.0) * mix.formation_offset_m();
      auto inside = [&](const utm::Vec3& p) {
        return p.cwiseMax(w.airspace.lo).cwiseMin(w.airspace.hi);
      };
      AgentSpec f;
      f.id = spec.id + "-friend";
      f.role = utm::Role::kFriend;
      f.start = inside(start + off);
      f.goal = inside(goal + off);
      for (const utm::Vec3& p : spec.route) f.route.push_back(inside(p + off));
      f.route.back() = f.goal;
      if (!routeClear(f.start, f.route, w.obstacles, margin)) planOwn(f, 5000001 + 2 * k);
      const int fi = push(f, FlightKind::kCooperative, depart, lead);
      fleet.partner[lead] = fi;
      longest = std::max(longest, w.agents[fi].nominal_length);
    }
  }
  int last_depart = 0;
  for (int s : fleet.depart_step) last_depart = std::max(last_depart, s);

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
      bool blocked = false;
      for (const utm::Obstacle& ob : w.obstacles) blocked = blocked || ob.contains(spawn, 0.5);
      if (blocked) continue;
      const double arrive = fleet.depart_step[t] * w.sim.dt + (climb + f * cruise_len) / speed;
      const int spawn_step = std::max(0, steps(arrive - dist / speed));
      AgentSpec spec;
      spec.id = fmt::format("i{}-{}", count++, a.id);
      spec.role = utm::Role::kAdversary;  // action frame faces spec.target (referenceDirection)
      spec.target = t;
      spec.start = spawn;
      spec.goal = enc;
      spec.route = {enc};
      const int slot = push(spec, FlightKind::kInterceptor, spawn_step, -1);
      fleet.expire_step[slot] = spawn_step + steps(3.0 * dist / speed + 10.0);
      last_depart = std::max(last_depart, spawn_step);
    }
  }
  w.hero = w.friend_ = w.adversary = -1;
  const double tail = d.has_tail_s() ? d.tail_s() : 2.0 * longest / speed;
  fleet.max_steps = std::max(1, last_depart + steps(tail));
  w.sim.max_steps = fleet.max_steps;
  fleet.validate();
  return fleet;
}

}  // namespace utm::scenario
