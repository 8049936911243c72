#include "scenarios/corridor_loader.h"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "scenarios/build_helpers.h"
#include "scenarios/file_kind.h"
#include "scenarios/format_version.h"
#include "scenarios/input_limits.h"
#include "scenarios/obstacles.h"
#include "scenarios/simulation_checks.h"
#include "scenarios/text_diagnostics.h"
#include "utm/route_planner.h"

namespace utm::scenario {
namespace {

using ParseInfoTree = google::protobuf::TextFormat::ParseInfoTree;

FieldPath root() { return FieldPath(CorridorScenario::descriptor()); }

class Checker {
 public:
  Checker(const CorridorScenario& c, const ParseInfoTree& tree, const std::string& file)
      : c_(c), d_(tree, file) {}

  // Runs every check; throws the earliest finding as a ScenarioError.
  void run() {
    // Counts first (the later checks loop over the entries), then every number and string.
    d_.atMostEntries(c_, root(), "obstacle", kMaxObstacles, "input_limits.h");
    d_.atMostEntries(c_, root(), "vertiport", kMaxVertiports, "input_limits.h");
    d_.atMostEntries(c_.tube(), root()("tube"), "centreline", kMaxCentrelinePoints,
                     "input_limits.h");
    d_.atMost(c_, root(), "altitude_layers", kMaxAltitudeLayers, "input_limits.h");
    d_.throwFirst();
    d_.checkScalars(c_, root());
    d_.throwFirst();  // later checks compare numbers, so non-finite values stop here
    checkVolume();
    checkObstacles();
    checkTubeClearance();
    checkVertiports();
    checkDemand();
    checkMix();
    checkSeparation();
    checkSimulation();
    checkDuration();
    if (airspace_) checkClearanceMap(d_, c_.planning(), root(), *airspace_, shape_at_, indexed_);
    d_.throwFirst();
  }

 private:
  void checkVolume() {
    double lo_z = 0.0, hi_z = 0.0;
    std::string what;
    if (c_.has_tube()) {
      if (!checkTube()) return;
      lo_z = 0.0;
      hi_z = c_.altitude_max_m() + c_.tube().headroom_m();
      what = "the tube";
    } else {
      const FieldPath at = root()("volume");
      if (!c_.has_volume() || !c_.volume().has_min() || !c_.volume().has_max()) {
        d_.complain(at,
                    "missing (the corridor needs volume { min {...} max {...} } or tube { "
                    "centreline {...} centreline {...} width_m: W })");
        return;
      }
      const utm::Vec3 lo = toVec3(c_.volume().min()), hi = toVec3(c_.volume().max());
      static constexpr const char* kAxes[] = {"x", "y", "z"};
      for (int k = 0; k < 3; ++k) {
        if (!(lo[k] < hi[k])) {
          d_.fail(at("max")(kAxes[k]), formatNumber(hi[k]),
                  std::string("must be greater than volume.min.") + kAxes[k] + " = " +
                      formatNumber(lo[k]));
          return;
        }
      }
      box_ = utm::Aabb{lo, hi};
      has_box_ = true;
      airspace_ = box_;
      shape_at_ = at;
      lo_z = lo.z();
      hi_z = hi.z();
      what = "the volume";
    }
    const FieldPath amin = root()("altitude_min_m"), amax = root()("altitude_max_m");
    if (!c_.has_altitude_min_m()) d_.complain(amin, "missing (lower edge of the cruise band)");
    if (!c_.has_altitude_max_m()) d_.complain(amax, "missing (upper edge of the cruise band)");
    const double a = c_.altitude_min_m(), b = c_.altitude_max_m();
    const std::string range = "outside the open z range of " + what + " (" + formatNumber(lo_z) +
                              ", " + formatNumber(hi_z) + ")";
    if (c_.has_altitude_min_m() && !(a > lo_z && a < hi_z)) d_.fail(amin, formatNumber(a), range);
    if (c_.has_altitude_max_m() && !(b > lo_z && b < hi_z)) d_.fail(amax, formatNumber(b), range);
    if (c_.has_altitude_min_m() && c_.has_altitude_max_m() && b < a) {
      d_.fail(amax, formatNumber(b), "must be >= altitude_min_m = " + formatNumber(a));
    }
    if (c_.altitude_layers() < 1) {
      d_.fail(root()("altitude_layers"), std::to_string(c_.altitude_layers()), "must be >= 1");
    }
  }

  // Checks the tube's own fields (true when valid); stores the tube in tube_ when the cruise
  // band's top is valid too.
  bool checkTube() {
    const FieldPath at = root()("tube");
    const Tube& t = c_.tube();
    const std::size_t before = d_.count();
    if (t.centreline_size() < 2) {
      d_.complain(at("centreline"),
                  "needs at least 2 points, found " + std::to_string(t.centreline_size()));
    }
    for (int k = 0; k < t.centreline_size(); ++k) {
      const Point2& p = t.centreline(k);
      const FieldPath pk = at("centreline", k);
      if (!p.has_x()) d_.complain(pk("x"), "missing");
      if (!p.has_y()) d_.complain(pk("y"), "missing");
      if (k > 0 && p.x() == t.centreline(k - 1).x() && p.y() == t.centreline(k - 1).y()) {
        d_.fail(pk, "(" + formatNumber(p.x()) + ", " + formatNumber(p.y()) + ")",
                "repeats tube.centreline[" + std::to_string(k - 1) +
                    "] (consecutive points must differ)");
      }
    }
    if (!t.has_width_m()) {
      d_.complain(at("width_m"), "missing (full tube width [m])");
    } else {
      d_.positive(t, at, "width_m");
    }
    d_.positive(t, at, "headroom_m");
    if (d_.count() != before) return false;
    // The ceiling needs the band's top (checkVolume reports it when missing or out of range).
    if (c_.has_altitude_max_m() && c_.altitude_max_m() > 0.0) {
      tube_.emplace(toTube(c_));
      airspace_ = tube_->bounds();
      shape_at_ = at;
    }
    return true;
  }

  // Tube routes fly along the centreline: every segment must keep the planning margin from
  // every obstacle at every cruise level.
  void checkTubeClearance() {
    if (!tube_ || d_.count() != 0) return;
    const double margin = c_.planning().clearance_margin_m();
    const std::vector<utm::Vec2>& cl = tube_->centreline();
    for (int l = 0; l < c_.altitude_layers(); ++l) {
      const double z = layerAltitude(c_, l);
      for (std::size_t k = 0; k + 1 < cl.size(); ++k) {
        const utm::Vec3 a(cl[k].x(), cl[k].y(), z), b(cl[k + 1].x(), cl[k + 1].y(), z);
        if (utm::segmentClear(a, b, obstacles_, margin)) continue;
        for (const utm::Obstacle& o : obstacles_) {
          const double d = utm::segmentObstacleDistance(a, b, o);
          if (d >= margin) continue;
          d_.fail(root()("tube")("centreline", static_cast<int>(k + 1)),
                  "(" + formatNumber(b.x()) + ", " + formatNumber(b.y()) + ")",
                  "the centreline segment from tube.centreline[" + std::to_string(k) + "] passes " +
                      formatNumber(d) + " m from obstacle \"" + o.id + "\" at cruise altitude " +
                      formatNumber(z) +
                      " m (routes follow the centreline; keep planning.clearance_margin_m = " +
                      formatNumber(margin) + " m)");
          return;
        }
      }
    }
  }

  void checkObstacles() {
    std::map<std::string, int> first_index;
    for (int i = 0; i < c_.obstacle_size(); ++i) {
      const Obstacle& o = c_.obstacle(i);
      const FieldPath at = root()("obstacle", i);
      d_.checkId(o, at, "obstacle", first_index);
      if (o.has_box()) {
        const utm::Vec3 lo = toVec3(o.box().min()), hi = toVec3(o.box().max());
        if (!(lo.array() <= hi.array()).all()) {
          d_.fail(at("box")("max"), formatPoint(hi), "must be >= box.min on every axis");
          continue;
        }
      } else if (o.has_cylinder()) {
        d_.positive(o.cylinder(), at("cylinder"), "radius");
        d_.positive(o.cylinder(), at("cylinder"), "height");
        if (!(o.cylinder().radius() > 0 && o.cylinder().height() > 0)) continue;
      } else {
        d_.complain(at, "has no shape (box or cylinder)");
        continue;
      }
      obstacles_.push_back(toObstacle(o));
      indexed_.emplace_back(i, obstacles_.back());
    }
  }

  void checkVertiports() {
    if (c_.vertiport_size() < 2) {
      d_.complain(root()("vertiport"),
                  "needs at least 2 vertiports, found " + std::to_string(c_.vertiport_size()));
    }
    std::map<std::string, int> first_index;
    for (int i = 0; i < c_.vertiport_size(); ++i) {
      const Vertiport& v = c_.vertiport(i);
      const FieldPath at = root()("vertiport", i);
      d_.checkId(v, at, "vertiport", first_index);
      if (!v.has_position()) {
        d_.complain(at("position"), "missing");
        continue;
      }
      d_.nonNegative(v, at, "pad_radius_m");
      const utm::Vec3 p = toVec3(v.position());
      if (tube_) {
        const double d = tube_->distance(p);
        if (!(d + v.pad_radius_m() <= tube_->halfWidth()) || p.z() < tube_->floor() ||
            p.z() > tube_->ceiling()) {
          d_.fail(at("position"), formatPoint(p),
                  "the pad (radius " + formatNumber(v.pad_radius_m()) +
                      " m) is not inside the tube (centre " + formatNumber(d) +
                      " m from the centreline, half-width " + formatNumber(tube_->halfWidth()) +
                      " m, z range [" + formatNumber(tube_->floor()) + ", " +
                      formatNumber(tube_->ceiling()) + "])");
        }
      }
      if (has_box_) {
        utm::Aabb pad = box_;
        pad.lo.head<2>().array() += v.pad_radius_m();
        pad.hi.head<2>().array() -= v.pad_radius_m();
        if (!pad.contains(p)) {
          d_.fail(
              at("position"), formatPoint(p),
              "the pad (radius " + formatNumber(v.pad_radius_m()) + " m) is not inside the volume");
        }
      }
      for (std::size_t k = 0; k < obstacles_.size(); ++k) {
        if (obstacles_[k].distance(p) <= v.pad_radius_m()) {
          d_.fail(at("position"), formatPoint(p),
                  "the pad overlaps obstacle \"" + obstacles_[k].id + "\"");
          break;
        }
      }
    }
  }

  void checkDemand() {
    const FieldPath at = root()("demand");
    const Demand& d = c_.demand();
    if (d.has_concurrent()) {
      if (d.concurrent().flights() < 1) {
        d_.fail(at("concurrent")("flights"), std::to_string(d.concurrent().flights()),
                "must be >= 1");
      }
      d_.atMost(d.concurrent(), at("concurrent"), "flights", kMaxFlights, "input_limits.h");
      d_.nonNegative(d.concurrent(), at("concurrent"), "departure_window_s");
    } else if (d.has_flow()) {
      d_.positive(d.flow(), at("flow"), "flights_per_hour");
      d_.positive(d.flow(), at("flow"), "duration_s");
      const double expected = d.flow().flights_per_hour() * d.flow().duration_s() / 3600.0;
      if (expected > kMaxFlights) {
        d_.fail(at("flow")("flights_per_hour"), formatNumber(d.flow().flights_per_hour()),
                "with flow.duration_s = " + formatNumber(d.flow().duration_s()) + " s that is " +
                    fmt::format("{:.0f}", std::round(expected)) + " flights, more than " +
                    std::to_string(kMaxFlights) + " (input_limits.h)");
      }
    } else {
      d_.complain(at, "missing (demand { concurrent {...} } or demand { flow {...} })");
    }
    if (d.has_tail_s()) d_.positive(d, at, "tail_s");
  }

  void checkMix() {
    const FieldPath at = root()("mix");
    const TrafficMix& m = c_.mix();
    d_.nonNegative(m, at, "cooperative");
    d_.nonNegative(m, at, "noncooperative");
    if (m.cooperative() >= 0 && m.noncooperative() >= 0 &&
        !(m.cooperative() + m.noncooperative() > 0)) {
      d_.fail(at("noncooperative"), formatNumber(m.noncooperative()),
              "cooperative + noncooperative must be > 0");
    }
    if (!(m.interceptor_rate() >= 0 && m.interceptor_rate() <= 1)) {
      d_.fail(at("interceptor_rate"), formatNumber(m.interceptor_rate()), "must be in [0, 1]");
    }
    d_.positive(m, at, "formation_offset_m");
    d_.positive(m, at, "spawn_distance_min_m");
    if (!(m.spawn_distance_max_m() >= m.spawn_distance_min_m())) {
      d_.fail(at("spawn_distance_max_m"), formatNumber(m.spawn_distance_max_m()),
              "must be >= spawn_distance_min_m = " + formatNumber(m.spawn_distance_min_m()));
    }
    if (!(m.spawn_bearing_min_deg() >= 0 && m.spawn_bearing_min_deg() <= 180)) {
      d_.fail(at("spawn_bearing_min_deg"), formatNumber(m.spawn_bearing_min_deg()),
              "must be in [0, 180]");
    }
    if (!(m.spawn_bearing_max_deg() >= m.spawn_bearing_min_deg() &&
          m.spawn_bearing_max_deg() <= 180)) {
      d_.fail(at("spawn_bearing_max_deg"), formatNumber(m.spawn_bearing_max_deg()),
              "must be in [spawn_bearing_min_deg, 180]");
    }
    d_.nonNegative(m, at, "spawn_altitude_jitter_m");
    if (!(m.encounter_fraction_min() > 0 && m.encounter_fraction_min() < 1)) {
      d_.fail(at("encounter_fraction_min"), formatNumber(m.encounter_fraction_min()),
              "must be in (0, 1)");
    }
    if (!(m.encounter_fraction_max() >= m.encounter_fraction_min() &&
          m.encounter_fraction_max() < 1)) {
      d_.fail(at("encounter_fraction_max"), formatNumber(m.encounter_fraction_max()),
              "must be in [encounter_fraction_min, 1)");
    }
    d_.nonNegative(m, at, "pursuit_lead_s");
  }

  void checkSeparation() {
    const FieldPath at = root()("separation");
    const Separation& s = c_.separation();
    const double r = s.collision_radius_m(), rn = s.nmac_radius_m(), hn = s.nmac_half_height_m(),
                 rp = s.protected_radius_m(), hp = s.protected_half_height_m();
    d_.positive(s, at, "collision_radius_m");
    if (!(rn >= r)) d_.fail(at("nmac_radius_m"), formatNumber(rn), "must be >= collision_radius_m");
    if (!(hn >= r))
      d_.fail(at("nmac_half_height_m"), formatNumber(hn), "must be >= collision_radius_m");
    if (!(rp >= rn))
      d_.fail(at("protected_radius_m"), formatNumber(rp), "must be >= nmac_radius_m");
    if (!(hp >= hn)) {
      d_.fail(at("protected_half_height_m"), formatNumber(hp), "must be >= nmac_half_height_m");
    }
    d_.nonNegative(s, at, "lookahead_s");
  }

  // The departure span and the tail, in steps, must each stay within kMaxSteps (the builder adds
  // them; it checks the default tail and the drones x steps product once routes are known).
  void checkDuration() {
    const double dt = c_.simulation().dt_s();
    if (!(dt >= kMinDt)) return;  // checkMotion reports it
    const FieldPath at = root()("demand");
    const Demand& d = c_.demand();
    auto bound = [&](const google::protobuf::Message& m, const FieldPath& p, const char* name) {
      const double v = m.GetReflection()->GetDouble(m, p(name).field());
      if (v / dt > kMaxSteps) {
        d_.fail(p(name), formatNumber(v),
                fmt::format("that is {:.0f}", std::ceil(v / dt)) +
                    " steps of simulation.dt_s = " + formatNumber(dt) + " s, more than " +
                    std::to_string(kMaxSteps) + " (input_limits.h)");
      }
    };
    if (d.has_concurrent()) bound(d.concurrent(), at("concurrent"), "departure_window_s");
    if (d.has_flow()) bound(d.flow(), at("flow"), "duration_s");
    if (d.has_tail_s()) bound(d, at, "tail_s");
  }

  void checkSimulation() {
    const FieldPath at = root()("simulation");
    const Simulation& s = c_.simulation();
    checkMotion(d_, s, at);
    if (s.has_collision_scope() && s.collision_scope() != Simulation::ALL_PAIRS) {
      d_.fail(at("collision_scope"), Simulation::CollisionScope_Name(s.collision_scope()),
              "corridor fleets test every pair (ALL_PAIRS)");
    }
    const FieldPath sens = root()("sensors");
    checkSensors(d_, c_.sensors(), sens);
    checkPlanningSection(d_, c_.planning(), root()("planning"));
  }

  const CorridorScenario& c_;
  Diagnostics d_;
  utm::Aabb box_;
  bool has_box_ = false;
  std::optional<utm::PolylineTube> tube_;  // set once the tube's fields are valid
  std::vector<utm::Obstacle> obstacles_;
  std::vector<std::pair<int, utm::Obstacle>> indexed_;  // obstacles_ with their file index
  std::optional<utm::Aabb> airspace_;  // the volume or the tube's bounding box, once valid
  FieldPath shape_at_ = root();        // `volume` or `tube`
};

}  // namespace

CorridorScenario parseCorridor(std::string_view text, const std::string& display_name) {
  requireFileKind(text, display_name, FileKind::kCorridor);
  CorridorScenario c;
  ParseInfoTree tree;
  parseVersionedText(text, display_name, c, tree, kCorridorFormatVersion);
  Checker(c, tree, display_name).run();
  return c;
}

CorridorScenario loadCorridor(const std::filesystem::path& file) {
  return parseCorridor(readTextFile(file), file.string());
}

}  // namespace utm::scenario
