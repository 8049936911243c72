#include "scenarios/corridor_generator.h"

#include <fmt/format.h>
#include <google/protobuf/text_format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "scenarios/corridor_loader.h"
#include "scenarios/obstacles.h"
#include "scenarios/scenario_error.h"
#include "utm/polyline_tube.h"
#include "utm/rng.h"
#include "utm/route_planner.h"

namespace utm::scenario {
namespace {

constexpr std::uint64_t kGeneratorStream = 0x636f'7272'6964'6f72ull;  // "corridor"
constexpr int kTriesPerItem = 200;      // placements tried per vertiport / building
constexpr double kPadGap = 5.0;         // between two pad discs [m]
constexpr double kKeepOutBuffer = 5.0;  // building clearance beyond the planning margin [m]
constexpr double kFoldGap = 10.0;       // non-adjacent tube segments: width + this apart [m]
constexpr UniformRange kSegmentWeight{0.5, 1.5};  // tube length split in these proportions
constexpr double kMinSegmentWidths = 1.5;         // each tube segment >= this x the width
constexpr double kMaxCrossFraction = 0.4;         // box corridors: building extent across / width
constexpr double kEndSpan = 0.2;  // "ends" layout: pads within at least this length fraction
constexpr double kDeg = std::numbers::pi / 180.0;

enum class Layout { kEnds, kSides, kHubs };
constexpr const char* kLayoutNames[] = {"ends", "sides", "hubs"};

double round1(double v) { return std::round(v * 10.0) / 10.0; }
utm::Vec2 round1(const utm::Vec2& p) { return utm::Vec2(round1(p.x()), round1(p.y())); }

double draw(Rng& rng, const UniformRange& r) { return rng.uniform(r.min, r.max); }
int draw(Rng& rng, const CountRange& r) {
  return r.min + static_cast<int>(rng.below(static_cast<std::uint64_t>(r.max - r.min) + 1));
}

double cross(const utm::Vec2& u, const utm::Vec2& v) { return u.x() * v.y() - u.y() * v.x(); }

double pointSegmentDistance(const utm::Vec2& p, const utm::Vec2& a, const utm::Vec2& b) {
  const utm::Vec2 d = b - a;
  const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * d)).norm();
}

// Distance [m] between the 2-D segments [a, b] and [c, e] (both of non-zero length).
double segmentDistance(const utm::Vec2& a, const utm::Vec2& b, const utm::Vec2& c,
                       const utm::Vec2& e) {
  const bool crossing = cross(b - a, c - a) * cross(b - a, e - a) < 0 &&
                        cross(e - c, a - c) * cross(e - c, b - c) < 0;
  if (crossing) return 0.0;
  return std::min({pointSegmentDistance(a, c, e), pointSegmentDistance(b, c, e),
                   pointSegmentDistance(c, a, b), pointSegmentDistance(e, a, b)});
}

// Horizontal gap [m] between the footprints' bounding rectangles (<= the true gap).
double footprintGap(const utm::Obstacle& a, const utm::Obstacle& b) {
  const utm::Aabb p = a.bounds(), q = b.bounds();
  const double dx = std::max({0.0, q.lo.x() - p.hi.x(), p.lo.x() - q.hi.x()});
  const double dy = std::max({0.0, q.lo.y() - p.hi.y(), p.lo.y() - q.hi.y()});
  return std::hypot(dx, dy);
}

// Horizontal layout of a corridor: an along-track coordinate s in [0, length] and a signed
// across-track offset t in [-half_width, half_width] (left of the direction of travel positive),
// mapped to world x, y. Boxes: s runs along the long side; tubes: along the centreline.
struct Frame {
  double length = 0.0;      // box: long side; tube: centreline length [m]
  double half_width = 0.0;  // [m]
  bool along_y = false;     // box: the long side runs along y
  std::optional<utm::PolylineTube> tube;
  std::vector<double> arc;  // tube: arc length at each centreline point [m]

  utm::Vec2 extent() const {  // box: size in x and y [m]
    return along_y ? utm::Vec2(2.0 * half_width, length) : utm::Vec2(length, 2.0 * half_width);
  }

  utm::Vec2 at(double s, double t) const {
    if (!tube) {
      const double u = std::clamp(s, 0.0, length), v = t + half_width;
      return along_y ? utm::Vec2(v, u) : utm::Vec2(u, v);
    }
    const std::vector<utm::Vec2>& cl = tube->centreline();
    std::size_t k = 0;
    while (k + 2 < cl.size() && s > arc[k + 1]) ++k;
    const utm::Vec2 dir = (cl[k + 1] - cl[k]).normalized();
    const double along = std::clamp(s - arc[k], 0.0, arc[k + 1] - arc[k]);
    return cl[k] + along * dir + t * utm::Vec2(-dir.y(), dir.x());
  }

  // Range of s a pad of radius r may be centred at (tubes: the end caps hold pads).
  double sMin(double r) const { return tube ? 0.0 : r; }
  double sMax(double r) const { return length - sMin(r); }

  // Horizontal distance [m] of p from the tube's centreline (0 for boxes).
  double offCentre(const utm::Vec2& p) const {
    return tube ? tube->distance(utm::Vec3(p.x(), p.y(), 0.0)) : 0.0;
  }

  // True when the pad disc (centre c, radius r) lies inside the volume / tube (the loader's
  // check).
  bool padFits(const utm::Vec2& c, double r) const {
    if (tube) return offCentre(c) + r <= half_width;
    const utm::Vec2 e = extent();
    return c.x() >= r && c.y() >= r && c.x() <= e.x() - r && c.y() <= e.y() - r;
  }
};

struct Pad {
  utm::Vec2 centre;
  double radius = 0.0;
  double keep_out = 0.0;  // buildings stay this far from the centre [m]
};

// The discrete choices of a seed, drawn once from their own stream so that redrawing the
// geometry of a draw that does not fit leaves their distributions as documented.
struct Plan {
  bool tube = false;
  int points = 0;  // tube centreline points
  int layers = 0;
  int vertiports = 0;
  Layout layout = Layout::kEnds;
  int hubs = 0;  // kHubs: clusters, 2 (3 for 6 and more vertiports at even odds)
  int buildings = 0;
};

Plan drawPlan(Rng& rng, const CorridorGeneratorOptions& o) {
  Plan p;
  p.tube = rng.uniform() < o.tube_share;
  p.points = draw(rng, o.tube_points);
  p.layers = draw(rng, o.altitude_layers);
  p.vertiports = draw(rng, o.vertiports);
  p.layout = static_cast<Layout>(rng.below(3));
  p.hubs = std::min(p.vertiports, 2 + (p.vertiports >= 6 ? static_cast<int>(rng.below(2)) : 0));
  p.buildings = draw(rng, o.buildings);
  return p;
}

// The tube's centreline of n points: straight, L, Z or zig-zag (see CorridorGeneratorOptions),
// its length split among the segments in kSegmentWeight proportions, translated so that the
// tube's bounding box starts at (0, 0) and rounded to 0.1 m; nullopt when a segment is shorter
// than kMinSegmentWidths x the width or two non-adjacent segments come closer than the width +
// kFoldGap.
std::optional<std::vector<utm::Vec2>> drawCentreline(Rng& rng, const CorridorGeneratorOptions& o,
                                                     int n, double width) {
  double heading = rng.uniform(0.0, 360.0) * kDeg;
  const double first_turn = rng.uniform() < 0.5 ? 1.0 : -1.0;
  const double length = draw(rng, o.tube_length_m);
  std::vector<double> weight(n - 1);
  for (double& w : weight) w = draw(rng, kSegmentWeight);
  double weights = 0.0;
  for (const double w : weight) weights += w;
  std::vector<utm::Vec2> pts{utm::Vec2::Zero()};
  for (int k = 0; k + 1 < n; ++k) {
    if (k > 0) heading += (k % 2 == 1 ? first_turn : -first_turn) * draw(rng, o.bend_deg) * kDeg;
    const double len = length * weight[k] / weights;
    if (len < kMinSegmentWidths * width) return std::nullopt;
    pts.push_back(pts.back() + len * utm::Vec2(std::cos(heading), std::sin(heading)));
  }
  for (int i = 0; i + 1 < n; ++i) {
    for (int j = i + 2; j + 1 < n; ++j) {
      if (segmentDistance(pts[i], pts[i + 1], pts[j], pts[j + 1]) < width + kFoldGap) {
        return std::nullopt;
      }
    }
  }
  utm::Vec2 lo = pts.front();
  for (const utm::Vec2& p : pts) lo = lo.cwiseMin(p);
  const utm::Vec2 shift = utm::Vec2::Constant(0.5 * width) - lo;
  for (utm::Vec2& p : pts) p = round1(p + shift);
  return pts;
}

// The plan's vertiport pads (appended to `pads`); false when one does not fit.
bool placePads(Rng& rng, const CorridorGeneratorOptions& o, const Frame& f, double margin,
               const Plan& plan, std::vector<Pad>& pads) {
  const int n = plan.vertiports, hubs = plan.hubs;
  std::vector<utm::Vec2> hub_centre;
  hub_centre.reserve(static_cast<std::size_t>(std::max(0, hubs)));
  for (int j = 0; j < hubs; ++j) {
    hub_centre.push_back(
        f.at((j + rng.uniform(0.2, 0.8)) / hubs * f.length, rng.uniform(-0.5, 0.5) * f.half_width));
  }
  const double side = rng.uniform() < 0.5 ? 1.0 : -1.0;
  const double r_max = f.tube ? std::min(o.pad_radius_m.max, f.half_width) : o.pad_radius_m.max;
  // "ends": each end's stretch holds its half of the pads side by side at the largest radius
  // (at least kEndSpan, at most half of the length).
  const double pitch = 2.0 * r_max + kPadGap;
  const double across = std::max(1.0, std::floor(2.0 * f.half_width / pitch));
  const double end_span = std::clamp(std::ceil(static_cast<double>((n + 1) / 2) / across) * pitch,
                                     kEndSpan * f.length, 0.5 * f.length);
  for (int k = 0; k < n; ++k) {
    const double r = round1(rng.uniform(o.pad_radius_m.min, r_max));
    const double lateral = std::max(0.0, f.half_width - r);  // |t| keeping a box pad inside
    const double s_lo = f.sMin(r), s_hi = f.sMax(r);
    bool placed = false;
    for (int attempt = 0; attempt < kTriesPerItem && !placed; ++attempt) {
      utm::Vec2 c;
      switch (plan.layout) {
        case Layout::kEnds: {  // alternating between the two ends
          const double s =
              k % 2 == 0 ? s_lo + rng.uniform(0.0, end_span) : s_hi - rng.uniform(0.0, end_span);
          c = f.at(s, rng.uniform(-lateral, lateral));
          break;
        }
        case Layout::kSides: {  // spread along the length, alternating sides, near the wall
          const double s = s_lo + (k + rng.uniform(0.25, 0.75)) / n * (s_hi - s_lo);
          const double t = std::max(0.0, lateral - rng.uniform(0.0, 0.25) * f.half_width);
          c = f.at(s, (k % 2 == 0 ? side : -side) * t);
          break;
        }
        case Layout::kHubs: {  // the first pad of a hub at its centre, the others around it
          const double a = rng.uniform(0.0, 2.0 * std::numbers::pi);
          const double d = k < hubs ? rng.uniform(0.0, 1.0) * attempt
                                    : pads[k % hubs].radius + r + kPadGap + rng.uniform(0.0, 15.0);
          c = hub_centre[k % hubs] + d * utm::Vec2(std::cos(a), std::sin(a));
          break;
        }
      }
      c = round1(c);
      if (!f.padFits(c, r)) continue;
      placed = std::all_of(pads.begin(), pads.end(), [&](const Pad& p) {
        return (p.centre - c).norm() >= p.radius + r + kPadGap;
      });
      if (!placed) continue;
      // Tubes: a flight flies from its pad point (within r of c) to the nearest centreline
      // point, at most offCentre(c) + r further, so that link stays within offCentre(c) + 2 r.
      const double reach = f.tube ? f.offCentre(c) + 2.0 * r : r;
      pads.push_back({c, r, reach + margin + kKeepOutBuffer});
    }
    if (!placed) return false;
  }
  return true;
}

// `count` buildings (appended to `out`); false when one cannot be placed.
bool placeBuildings(Rng& rng, const CorridorGeneratorOptions& o, const Frame& f,
                    const std::vector<Pad>& pads, double ceiling, int count,
                    std::vector<Obstacle>& out) {
  std::vector<utm::Obstacle> placed;
  for (int b = 0; b < count; ++b) {
    bool ok = false;
    for (int attempt = 0; attempt < kTriesPerItem && !ok; ++attempt) {
      Obstacle ob;
      ob.set_id(fmt::format("building_{}", b + 1));
      const bool cylinder = rng.uniform() < o.cylinder_share;
      const double h = std::max(0.1, round1(ceiling * draw(rng, o.building_height_ceiling)));
      const utm::Vec2 c =
          round1(f.at(rng.uniform(0.0, f.length), rng.uniform(-f.half_width, f.half_width)));
      if (cylinder) {
        Cylinder* cy = ob.mutable_cylinder();
        cy->mutable_base()->set_x(c.x());
        cy->mutable_base()->set_y(c.y());
        cy->mutable_base()->set_z(0.0);
        cy->set_radius(std::max(0.1, round1(0.5 * draw(rng, o.building_size_m))));
        cy->set_height(h);
      } else {
        const double sx = draw(rng, o.building_size_m), sy = draw(rng, o.building_size_m);
        Box* bx = ob.mutable_box();
        bx->mutable_min()->set_x(round1(c.x() - 0.5 * sx));
        bx->mutable_min()->set_y(round1(c.y() - 0.5 * sy));
        bx->mutable_min()->set_z(0.0);
        bx->mutable_max()->set_x(round1(c.x() + 0.5 * sx));
        bx->mutable_max()->set_y(round1(c.y() + 0.5 * sy));
        bx->mutable_max()->set_z(h);
      }
      const utm::Obstacle g = toObstacle(ob);
      const utm::Aabb bounds = g.bounds();
      if (f.tube) {
        // Horizontal distance: both ends at z = 0, inside the building's vertical extent.
        const std::vector<utm::Vec2>& cl = f.tube->centreline();
        bool clear = true;
        for (std::size_t k = 0; clear && k + 1 < cl.size(); ++k) {
          clear = segmentObstacleDistance(utm::Vec3(cl[k].x(), cl[k].y(), 0.0),
                                          utm::Vec3(cl[k + 1].x(), cl[k + 1].y(), 0.0),
                                          g) >= o.centreline_clearance_m;
        }
        if (!clear) continue;
      } else {
        const utm::Vec2 e = f.extent();
        const utm::Vec3 size = bounds.size();
        if (bounds.lo.x() < 0 || bounds.lo.y() < 0 || bounds.hi.x() > e.x() ||
            bounds.hi.y() > e.y() ||
            (f.along_y ? size.x() : size.y()) > kMaxCrossFraction * 2.0 * f.half_width) {
          continue;
        }
      }
      const bool pads_clear = std::all_of(pads.begin(), pads.end(), [&](const Pad& p) {
        return g.distance(utm::Vec3(p.centre.x(), p.centre.y(), 0.0)) >= p.keep_out;
      });
      const bool gaps = std::all_of(placed.begin(), placed.end(), [&](const utm::Obstacle& q) {
        return footprintGap(g, q) >= o.building_gap_m;
      });
      if (!pads_clear || !gaps) continue;
      placed.push_back(g);
      out.push_back(std::move(ob));
      ok = true;
    }
    if (!ok) return false;
  }
  return true;
}

constexpr const char* shapeName(int points) {
  switch (points) {
    case 2:
      return "straight";
    case 3:
      return "L-shaped";
    case 4:
      return "Z-shaped";
    default:
      return "zig-zag";
  }
}

// One draw of the plan's geometry; nullopt when some part does not fit.
std::optional<CorridorScenario> tryDraw(Rng& rng, std::uint64_t seed, const Plan& plan,
                                        const CorridorGeneratorOptions& o) {
  const double margin = Planning::default_instance().clearance_margin_m();
  CorridorScenario c;

  // Altitudes.
  const double ceiling = round1(draw(rng, o.ceiling_m));
  const int layers = plan.layers;
  // The band: its lower edge leaves room for the layers below the top (ceiling - headroom), its
  // thickness at least the layers' spacing and at most up to the top.
  const double top = ceiling - o.min_headroom_m, needed = o.min_layer_spacing_m * (layers - 1);
  const double min_hi = std::min(o.cruise_min_m.max, top - needed);
  if (min_hi < o.cruise_min_m.min) return std::nullopt;
  const double alt_min = round1(rng.uniform(o.cruise_min_m.min, min_hi));
  const double thick_hi = std::min(std::max(o.cruise_band_m.max, needed), top - alt_min);
  const double thick_lo = std::min(std::max(o.cruise_band_m.min, needed), thick_hi);
  const double alt_max =
      std::ceil((alt_min + rng.uniform(thick_lo, thick_hi)) * 10.0 - 1e-6) / 10.0;
  if (alt_max > top + 1e-9 || alt_max - alt_min < needed - 1e-9) return std::nullopt;

  // Volume.
  Frame f;
  std::string shape;
  if (plan.tube) {
    const double width = round1(draw(rng, o.tube_width_m));
    std::optional<std::vector<utm::Vec2>> cl = drawCentreline(rng, o, plan.points, width);
    if (!cl) return std::nullopt;
    f.half_width = 0.5 * width;
    f.arc.push_back(0.0);
    Tube* t = c.mutable_tube();
    for (std::size_t k = 0; k < cl->size(); ++k) {
      if (k > 0) f.arc.push_back(f.arc.back() + ((*cl)[k] - (*cl)[k - 1]).norm());
      Point2* p = t->add_centreline();
      p->set_x((*cl)[k].x());
      p->set_y((*cl)[k].y());
    }
    f.length = f.arc.back();
    t->set_width_m(width);
    t->set_headroom_m(round1(ceiling - alt_max));
    shape = fmt::format("{} tube, {:.0f} m of centreline, {:g} m wide",
                        shapeName(static_cast<int>(cl->size())), f.length, width);
    f.tube.emplace(std::move(*cl), width, 0.0, ceiling);
  } else {
    f.length = round1(draw(rng, o.box_length_m));
    const double width =
        round1(rng.uniform(o.box_width_m.min, std::min(o.box_width_m.max, f.length)));
    f.half_width = 0.5 * width;
    f.along_y = rng.uniform() < 0.5;
    const utm::Vec2 e = f.extent();
    Box* v = c.mutable_volume();
    v->mutable_min()->set_x(0.0);
    v->mutable_min()->set_y(0.0);
    v->mutable_min()->set_z(0.0);
    v->mutable_max()->set_x(e.x());
    v->mutable_max()->set_y(e.y());
    v->mutable_max()->set_z(ceiling);
    shape = fmt::format("box {:g} m x {:g} m", e.x(), e.y());
  }
  c.set_altitude_min_m(alt_min);
  c.set_altitude_max_m(alt_max);
  c.set_altitude_layers(layers);

  // Vertiports, then the buildings around them.
  std::vector<Pad> pads;
  if (!placePads(rng, o, f, margin, plan, pads)) return std::nullopt;
  std::vector<Obstacle> buildings;
  if (!placeBuildings(rng, o, f, pads, ceiling, plan.buildings, buildings)) return std::nullopt;
  for (Obstacle& b : buildings) *c.add_obstacle() = std::move(b);
  for (std::size_t k = 0; k < pads.size(); ++k) {
    Vertiport* v = c.add_vertiport();
    v->set_id(fmt::format("V{}", k + 1));
    v->mutable_position()->set_x(pads[k].centre.x());
    v->mutable_position()->set_y(pads[k].centre.y());
    v->mutable_position()->set_z(0.0);
    v->set_pad_radius_m(pads[k].radius);
  }

  // Demand and traffic mix.
  Demand::Concurrent* d = c.mutable_demand()->mutable_concurrent();
  d->set_flights(o.flights);
  d->set_departure_window_s(round1(o.departure_window_s_per_m * f.length));
  const double coop = draw(rng, o.cooperative_fraction);
  c.mutable_mix()->set_cooperative(coop);
  c.mutable_mix()->set_noncooperative(1.0 - coop);
  c.mutable_mix()->set_interceptor_rate(draw(rng, o.interceptor_rate));
  c.mutable_planning()->set_octree_resolution_m(1.0);

  c.set_name(fmt::format("generated_{}", seed));
  c.set_description(fmt::format(
      "Generated corridor (seed {}): {}, ceiling {:g} m, cruise {:g}-{:g} m in {} layers; {} "
      "vertiports ({}), {} buildings",
      seed, shape, ceiling, alt_min, alt_max, layers, pads.size(),
      kLayoutNames[static_cast<int>(plan.layout)], c.obstacle_size()));
  c.set_seed(seed);
  return c;
}

void require(bool ok, std::string_view field, const std::string& value, std::string_view rule) {
  if (!ok) {
    throw std::invalid_argument(
        fmt::format("CorridorGeneratorOptions.{} = {}: {}", field, value, rule));
  }
}

std::string show(const UniformRange& r) { return fmt::format("[{:g}, {:g}]", r.min, r.max); }
std::string show(const CountRange& r) { return fmt::format("[{}, {}]", r.min, r.max); }

// A finite range with min <= max whose min is > lo (open) or >= lo, and whose max is <= hi.
void requireRange(std::string_view field, const UniformRange& r, double lo, bool lo_open,
                  double hi = HUGE_VAL) {
  const bool ok = std::isfinite(r.min) && std::isfinite(r.max) && r.min <= r.max &&
                  (lo_open ? r.min > lo : r.min >= lo) && r.max <= hi;
  require(ok, field, show(r),
          fmt::format("must be a finite range min <= max within {}{:g}, {:g}]", lo_open ? "(" : "[",
                      lo, hi));
}

void requireCount(std::string_view field, const CountRange& r, int lo) {
  require(r.min >= lo && r.min <= r.max, field, show(r),
          fmt::format("must be a range min <= max with min >= {}", lo));
}

void requireShare(std::string_view field, double v) {
  require(v >= 0.0 && v <= 1.0, field, fmt::format("{:g}", v), "must be in [0, 1]");
}

void validateOptions(const CorridorGeneratorOptions& o) {
  requireShare("tube_share", o.tube_share);
  requireRange("box_length_m", o.box_length_m, 0.0, true);
  requireRange("box_width_m", o.box_width_m, 0.0, true);
  require(o.box_width_m.min <= o.box_length_m.min, "box_width_m.min",
          fmt::format("{:g}", o.box_width_m.min), "must be <= box_length_m.min");
  requireCount("tube_points", o.tube_points, 2);
  requireRange("tube_length_m", o.tube_length_m, 0.0, true);
  requireRange("bend_deg", o.bend_deg, 0.0, false, 180.0);
  require(o.bend_deg.max < 180.0, "bend_deg.max", fmt::format("{:g}", o.bend_deg.max),
          "must be < 180 (a U-turn folds the tube onto itself)");
  requireRange("tube_width_m", o.tube_width_m, 0.0, true);
  requireRange("ceiling_m", o.ceiling_m, 0.0, true);
  requireCount("altitude_layers", o.altitude_layers, 1);
  requireRange("cruise_min_m", o.cruise_min_m, 0.0, true);
  requireRange("cruise_band_m", o.cruise_band_m, 0.0, false);
  require(std::isfinite(o.min_layer_spacing_m) && o.min_layer_spacing_m >= 0.0,
          "min_layer_spacing_m", fmt::format("{:g}", o.min_layer_spacing_m), "must be >= 0");
  require(std::isfinite(o.min_headroom_m) && o.min_headroom_m >= 0.1, "min_headroom_m",
          fmt::format("{:g}", o.min_headroom_m), "must be >= 0.1");
  requireCount("vertiports", o.vertiports, 2);
  requireRange("pad_radius_m", o.pad_radius_m, 0.0, true);
  require(o.pad_radius_m.min <= 0.5 * o.tube_width_m.min, "pad_radius_m.min",
          fmt::format("{:g}", o.pad_radius_m.min), "must be <= tube_width_m.min / 2");
  requireCount("buildings", o.buildings, 0);
  requireShare("cylinder_share", o.cylinder_share);
  requireRange("building_size_m", o.building_size_m, 0.0, true);
  requireRange("building_height_ceiling", o.building_height_ceiling, 0.0, true);
  require(std::isfinite(o.building_gap_m) && o.building_gap_m >= 0.0, "building_gap_m",
          fmt::format("{:g}", o.building_gap_m), "must be >= 0");
  const double margin = Planning::default_instance().clearance_margin_m();
  require(std::isfinite(o.centreline_clearance_m) && o.centreline_clearance_m >= margin,
          "centreline_clearance_m", fmt::format("{:g}", o.centreline_clearance_m),
          fmt::format("must be >= the planning margin {:g} m", margin));
  requireRange("cooperative_fraction", o.cooperative_fraction, 0.0, false, 1.0);
  requireRange("interceptor_rate", o.interceptor_rate, 0.0, false, 1.0);
  require(o.flights >= 1, "flights", std::to_string(o.flights), "must be >= 1");
  require(std::isfinite(o.departure_window_s_per_m) && o.departure_window_s_per_m >= 0.0,
          "departure_window_s_per_m", fmt::format("{:g}", o.departure_window_s_per_m),
          "must be >= 0");
}

}  // namespace

CorridorScenario generateCorridor(std::uint64_t seed, const CorridorGeneratorOptions& options) {
  validateOptions(options);
  const std::uint64_t base = deriveSeed(seed, kGeneratorStream);
  Rng plan_rng(deriveSeed(base, 0));
  const Plan plan = drawPlan(plan_rng, options);
  for (int attempt = 0; attempt < kCorridorGeneratorMaxAttempts; ++attempt) {
    Rng rng(deriveSeed(base, 1 + static_cast<std::uint64_t>(attempt)));
    std::optional<CorridorScenario> c = tryDraw(rng, seed, plan, options);
    if (!c) continue;
    // Self-check: the loader's own validation, through the text the file would hold.
    std::string text;
    google::protobuf::TextFormat::PrintToString(*c, &text);
    try {
      parseCorridor(text, c->name() + ".pbtxt");
    } catch (const ScenarioError& e) {
      throw std::logic_error(fmt::format(
          "generateCorridor: the loader rejects the corridor of seed {}: {}", seed, e.what()));
    }
    return *std::move(c);
  }
  throw std::runtime_error(fmt::format(
      "generateCorridor: no corridor for seed {} fits the options in {} draws (too many or too "
      "large pads and buildings for the volume?)",
      seed, kCorridorGeneratorMaxAttempts));
}

}  // namespace utm::scenario
