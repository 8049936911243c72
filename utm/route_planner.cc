#include "utm/route_planner.h"

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace utm {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

// Motion-check step as a fraction of the margin (the margin is 4x the step).
constexpr double kStepFraction = 0.25;
// Shortcuts must keep the margin plus this slack [m], so that the final path keeps the margin
// with room for rounding.
constexpr double kShortcutSlack = 1e-3;
// Spacing [m] of the points the raw path is densified to before shortcutting.
constexpr double kDensifySpacing = 0.5;
// Maximum densify + shortcut rounds (each stops early once the length gain is < 1 mm).
constexpr int kShortcutRounds = 8;
std::mutex& plannerMutex() {
  static std::mutex m;
  return m;
}

std::string vecText(const Vec3& v) {
  std::ostringstream s;
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}

// A uniform sampler whose generator is seeded per planning call, so that repeated calls in one
// process repeat exactly (OMPL's own seeding is process-global and only works once).
class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint_fast32_t seed)
      : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

std::uint_fast32_t fold(std::uint64_t seed) {
  // SplitMix64 finaliser folded to 32 bit, so that nearby seeds give unrelated streams.
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return static_cast<std::uint_fast32_t>((z ^ (z >> 32)) & 0xFFFFFFFFULL);
}

// Obstacle checks made by one planNominalRoute call, against RouteRequest::max_obstacle_checks.
struct Work {
  std::int64_t used = 0;
  std::int64_t limit = 0;
  bool over() const { return used > limit; }
  void add(std::size_t checks) { used += static_cast<std::int64_t>(checks); }
};

struct Nearest {
  double distance = std::numeric_limits<double>::infinity();
  const Obstacle* obstacle = nullptr;
};

// The obstacle nearest to segment [a, b] among those that may lie within `margin` of it (their
// bounding box is closer than `margin` to the segment's); distance infinity when there is none.
// So the result is exact whenever it is < margin, and >= margin otherwise.
Nearest nearestWithin(const Vec3& a, const Vec3& b, const std::vector<Obstacle>& obstacles,
                      double margin, Work& work) {
  work.add(obstacles.size());
  const Vec3 lo = a.cwiseMin(b), hi = a.cwiseMax(b);
  Nearest n;
  for (const Obstacle& ob : obstacles) {
    const Aabb bb = ob.bounds();
    if ((bb.lo - hi).cwiseMax(lo - bb.hi).cwiseMax(0.0).norm() >= margin) continue;
    const double d = segmentObstacleDistance(a, b, ob);
    if (d < n.distance) n = {d, &ob};
  }
  return n;
}

std::string describe(const Nearest& n) {
  std::ostringstream s;
  s << "obstacle '" << (n.obstacle ? n.obstacle->id : std::string("?")) << "' at " << n.distance
    << " m";
  return s.str();
}

void validate(const RouteRequest& r) {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("planNominalRoute: " + what);
  };
  if (!std::isfinite(r.clearance_margin_m) || r.clearance_margin_m <= 0.0) {
    fail("clearance_margin_m must be > 0, got " + std::to_string(r.clearance_margin_m));
  }
  if (r.max_obstacle_checks < 1) {
    fail("max_obstacle_checks must be >= 1, got " + std::to_string(r.max_obstacle_checks));
  }
  if (r.max_evaluations < 1) {
    fail("max_evaluations must be >= 1, got " + std::to_string(r.max_evaluations));
  }
  if (!r.airspace.lo.allFinite() || !r.airspace.hi.allFinite() ||
      !(r.airspace.lo.array() < r.airspace.hi.array()).all()) {
    fail("airspace must have lo < hi, got lo " + vecText(r.airspace.lo) + " hi " +
         vecText(r.airspace.hi));
  }
  if (!r.start.allFinite() || !r.airspace.contains(r.start)) {
    fail("start " + vecText(r.start) + " is outside the airspace");
  }
  if (!r.goal.allFinite() || !r.airspace.contains(r.goal)) {
    fail("goal " + vecText(r.goal) + " is outside the airspace");
  }
  if (!std::isfinite(r.cruise_altitude_m) || r.cruise_altitude_m < r.airspace.lo.z() ||
      r.cruise_altitude_m > r.airspace.hi.z()) {
    fail("cruise_altitude_m " + std::to_string(r.cruise_altitude_m) +
         " is outside the airspace z range");
  }
}

double polylineLength(const std::vector<Vec3>& pts) {
  double l = 0.0;
  for (std::size_t i = 1; i < pts.size(); ++i) l += (pts[i] - pts[i - 1]).norm();
  return l;
}

// Densifies a polyline so that no segment is longer than `spacing`.
std::vector<Vec3> densify(const std::vector<Vec3>& pts, double spacing) {
  std::vector<Vec3> out;
  out.push_back(pts.front());
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const Vec3 d = pts[i] - pts[i - 1];
    const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / spacing)));
    for (int k = 1; k <= n; ++k) out.push_back(pts[i - 1] + d * (static_cast<double>(k) / n));
  }
  return out;
}

// Greedy shortcutting: from each kept point jump to the farthest later point reachable by a
// straight segment that keeps `clearance`. Deterministic (no random shortcuts).
// Stops early (leaving the rest of the path out) once `work` is over its budget.
std::vector<Vec3> shortcut(const std::vector<Vec3>& pts, const std::vector<Obstacle>& obstacles,
                           double clearance, Work& work) {
  std::vector<Vec3> out{pts.front()};
  std::size_t i = 0;
  const auto clear = [&](const Vec3& a, const Vec3& b) {
    work.add(obstacles.size());
    return segmentClear(a, b, obstacles, clearance);
  };
  while (i + 1 < pts.size() && !work.over()) {
    std::size_t j = pts.size() - 1;
    while (j > i + 1 && !work.over() && !clear(pts[i], pts[j])) --j;
    out.push_back(pts[j]);
    i = j;
  }
  return out;
}

// Plans the cruise from a to b with RRTConnect; dims = 2 keeps z = a.z(), dims = 3 is free 3D.
std::optional<std::vector<Vec3>> planCruise(const RouteRequest& r, const Vec3& a, const Vec3& b,
                                            int dims, Work& work, std::string& why) {
  const std::vector<Obstacle>& obstacles = *r.obstacles;
  const double margin = r.clearance_margin_m;
  const double step = kStepFraction * margin;
  const double plan_clearance = margin + step;
  const double z = a.z();

  auto space = std::make_shared<ob::RealVectorStateSpace>(dims);
  ob::RealVectorBounds bounds(dims);
  for (int i = 0; i < dims; ++i) {
    // Airspace shrunk by the margin, but always containing the endpoints.
    double lo = r.airspace.lo[i] + margin, hi = r.airspace.hi[i] - margin;
    lo = std::min({lo, a[i], b[i]});
    hi = std::max({hi, a[i], b[i]});
    if (!(lo < hi)) hi = lo + 1e-6;
    bounds.setLow(i, lo);
    bounds.setHigh(i, hi);
  }
  space->setBounds(bounds);
  const std::uint_fast32_t seed = fold(r.seed * 4 + static_cast<std::uint64_t>(dims));
  space->setStateSamplerAllocator([seed](const ob::StateSpace* s) -> ob::StateSamplerPtr {
    return std::make_shared<SeededSampler>(s, seed);
  });

  auto toVec = [dims, z](const ob::State* s) {
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
    return Vec3(v->values[0], v->values[1], dims == 3 ? v->values[2] : z);
  };
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([&](const ob::State* s) {
    if (work.over() || !si->satisfiesBounds(s)) return false;
    work.add(obstacles.size());
    const Vec3 p = toVec(s);
    for (const Obstacle& ob : obstacles) {
      if (ob.distance(p) < plan_clearance) return false;
    }
    return true;
  });
  si->setStateValidityCheckingResolution(step / space->getMaximumExtent());
  si->setup();

  ob::ScopedState<> start(space), goal(space);
  for (int i = 0; i < dims; ++i) {
    start[i] = a[i];
    goal[i] = b[i];
  }
  if (!si->isValid(start.get()) || !si->isValid(goal.get())) {
    why = "cruise endpoint closer than margin + motion-check step (" +
          std::to_string(plan_clearance) + " m) to an obstacle";
    return std::nullopt;
  }
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(start, goal);
  auto planner = std::make_shared<og::RRTConnect>(si);
  planner->setProblemDefinition(pdef);
  planner->setup();

  long evaluations = 0;
  ob::PlannerTerminationCondition ptc(
      [&] { return ++evaluations > r.max_evaluations || work.over(); });
  const ob::PlannerStatus status = planner->solve(ptc);
  if (work.over()) {
    why = "work budget exhausted";
    return std::nullopt;
  }
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    why = "planner budget of " + std::to_string(r.max_evaluations) + " evaluations exhausted";
    return std::nullopt;
  }
  const auto& path = *pdef->getSolutionPath()->as<og::PathGeometric>();
  std::vector<Vec3> pts;
  pts.reserve(path.getStateCount());
  for (std::size_t i = 0; i < path.getStateCount(); ++i) pts.push_back(toVec(path.getState(i)));
  pts.front() = a;  // exact endpoints (states hold the same doubles, this only guards rounding)
  pts.back() = b;
  // Shortcut rounds on the re-densified path pull the bends toward the taut path.
  double length = polylineLength(pts);
  for (int round = 0; round < kShortcutRounds; ++round) {
    // Alternate the direction: a forward pass cannot move a bend back along the incoming leg,
    // a backward pass can.
    std::vector<Vec3> dense = densify(pts, kDensifySpacing);
    if (round % 2 == 1) std::reverse(dense.begin(), dense.end());
    std::vector<Vec3> next = shortcut(dense, obstacles, margin + kShortcutSlack, work);
    if (work.over()) {
      why = "work budget exhausted";
      return std::nullopt;
    }
    if (round % 2 == 1) std::reverse(next.begin(), next.end());
    const double next_length = polylineLength(next);
    if (next_length > length - 1e-3 && round > 0) {
      if (next_length < length) pts = std::move(next);
      break;
    }
    pts = std::move(next);
    length = next_length;
  }
  return pts;
}

}  // namespace

double segmentObstacleDistance(const Vec3& a, const Vec3& b, const Obstacle& obstacle) {
  // The distance to a convex set is a convex function along a line, so golden-section search
  // on t in [0, 1] converges to the minimum (the interval shrinks to 1e-21 of the length).
  auto f = [&](double t) { return obstacle.distance(a + t * (b - a)); };
  constexpr double kInvPhi = 0.6180339887498949;
  double lo = 0.0, hi = 1.0;
  double x1 = hi - kInvPhi * (hi - lo), x2 = lo + kInvPhi * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  for (int it = 0; it < 100 && f1 > 0.0 && f2 > 0.0; ++it) {
    if (f1 <= f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - kInvPhi * (hi - lo);
      f1 = f(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + kInvPhi * (hi - lo);
      f2 = f(x2);
    }
  }
  return std::min({f1, f2, f(0.0), f(1.0)});
}

bool segmentClear(const Vec3& a, const Vec3& b, const std::vector<Obstacle>& obstacles,
                  double clearance) {
  const Vec3 lo = a.cwiseMin(b), hi = a.cwiseMax(b);
  for (const Obstacle& ob : obstacles) {
    // Cheap reject on the bounding boxes first: the obstacle lies inside its box, so the gap
    // between the boxes bounds the exact distance from below.
    const Aabb bb = ob.bounds();
    const Vec3 gap = (bb.lo - hi).cwiseMax(lo - bb.hi).cwiseMax(0.0);
    if (gap.norm() >= clearance) continue;
    if (segmentObstacleDistance(a, b, ob) < clearance) return false;
  }
  return true;
}

RouteResult planNominalRoute(const RouteRequest& request) {
  validate(request);
  static const std::vector<Obstacle> kNone;
  RouteRequest r = request;
  if (r.obstacles == nullptr) r.obstacles = &kNone;
  const std::vector<Obstacle>& obstacles = *r.obstacles;
  const double margin = r.clearance_margin_m;
  const Vec3 top(r.start.x(), r.start.y(), r.cruise_altitude_m);
  const Vec3 end(r.goal.x(), r.goal.y(), r.cruise_altitude_m);

  RouteResult result;
  Work work{0, r.max_obstacle_checks};
  const auto over_budget = [&] {
    result.status = RouteResult::Status::kOverBudget;
    result.obstacle_checks = work.used;
    result.message = "route planning from " + vecText(top) + " to " + vecText(end) +
                     " needs more than " + std::to_string(r.max_obstacle_checks) +
                     " obstacle checks";
    return result;
  };
  const Nearest takeoff = nearestWithin(r.start, top, obstacles, margin, work);
  if (work.over()) return over_budget();
  result.obstacle_checks = work.used;
  if (takeoff.distance < margin) {
    result.status = RouteResult::Status::kStartBlocked;
    result.message = "takeoff column " + vecText(r.start) + " -> " + vecText(top) + " is within " +
                     std::to_string(margin) + " m of " + describe(takeoff);
    return result;
  }
  const Nearest landing = nearestWithin(end, r.goal, obstacles, margin, work);
  if (work.over()) return over_budget();
  result.obstacle_checks = work.used;
  if (landing.distance < margin) {
    result.status = RouteResult::Status::kGoalBlocked;
    result.message = "landing column " + vecText(end) + " -> " + vecText(r.goal) + " is within " +
                     std::to_string(margin) + " m of " + describe(landing);
    return result;
  }
  const bool straight = nearestWithin(top, end, obstacles, margin, work).distance >= margin;
  if (work.over()) return over_budget();
  result.obstacle_checks = work.used;
  if (straight) {
    result.status = RouteResult::Status::kOk;
    result.waypoints = {top, end, r.goal};
    return result;
  }

  std::optional<std::vector<Vec3>> cruise;
  std::string why2d, why3d;
  {
    std::lock_guard<std::mutex> lock(plannerMutex());
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    // Process-global and effective only before OMPL's first random draw in this process;
    // determinism comes from the per-call SeededSampler, this only pins OMPL's other RNGs.
    ompl::RNG::setSeed(std::max<std::uint_fast32_t>(1, fold(r.seed)));
    cruise = planCruise(r, top, end, 2, work, why2d);
    if (!cruise && !work.over()) cruise = planCruise(r, top, end, 3, work, why3d);
  }
  result.obstacle_checks = work.used;
  if (work.over()) return over_budget();
  if (!cruise) {
    result.status = RouteResult::Status::kNoPath;
    result.message = "no cruise path from " + vecText(top) + " to " + vecText(end) + " keeping " +
                     std::to_string(margin) + " m: at cruise altitude: " + why2d +
                     "; in 3D: " + why3d;
    return result;
  }
  // Route = cruise points after the takeoff top, then the goal.
  std::vector<Vec3> route(cruise->begin(), cruise->end());
  route.push_back(r.goal);
  // Final analytic verification of every segment of the whole route.
  Vec3 prev = r.start;
  for (const Vec3& p : route) {
    const Nearest n = nearestWithin(prev, p, obstacles, margin, work);
    if (n.distance < margin) {
      result.status = RouteResult::Status::kNoPath;
      result.message = "internal: planned segment " + vecText(prev) + " -> " + vecText(p) +
                       " violates the margin: " + describe(n);
      return result;
    }
    prev = p;
  }
  if (work.over()) return over_budget();
  result.obstacle_checks = work.used;
  result.status = RouteResult::Status::kOk;
  result.waypoints = std::move(route);
  result.message = "planned around obstacles with OMPL RRTConnect" +
                   std::string(why2d.empty() ? " at cruise altitude" : " in 3D");
  return result;
}

}  // namespace utm
