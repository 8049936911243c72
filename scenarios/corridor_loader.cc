#include "scenarios/corridor_loader.h"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <google/protobuf/text_format.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include "scenarios/build_helpers.h"
#include "scenarios/obstacles.h"
#include "utm/route_planner.h"

namespace utm::scenario {
namespace {

namespace pb = google::protobuf;
using ParseInfoTree = pb::TextFormat::ParseInfoTree;

std::string num(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

class CollectFirst : public pb::io::ErrorCollector {
 public:
  void AddError(int line, pb::io::ColumnNumber column, const std::string& message) override {
    if (has) return;
    has = true;
    this->line = line;
    this->column = column;
    this->message = message;
  }
  bool has = false;
  int line = -1;
  int column = -1;
  std::string message;
};

// A field path from the CorridorScenario root: (field, repeated index or -1) steps.
struct Path {
  std::vector<std::pair<const pb::FieldDescriptor*, int>> steps;
  const pb::Descriptor* type = CorridorScenario::descriptor();

  Path operator()(const char* name, int index = -1) const {
    Path p = *this;
    const pb::FieldDescriptor* f = type->FindFieldByName(name);
    if (f == nullptr) throw std::logic_error(std::string("corridor loader: no field ") + name);
    p.steps.push_back({f, f->is_repeated() ? index : -1});
    p.type = f->message_type();
    return p;
  }
  std::string str() const {
    std::string out;
    for (const auto& [f, i] : steps) {
      if (!out.empty()) out += '.';
      out += f->name();
      if (i >= 0) out += "[" + std::to_string(i) + "]";
    }
    return out;
  }
};

class Checker {
 public:
  Checker(const CorridorScenario& c, const ParseInfoTree& tree, std::string file)
      : c_(c), tree_(tree), file_(std::move(file)) {}

  void run() {
    checkVolume();
    checkObstacles();
    checkTubeClearance();
    checkVertiports();
    checkDemand();
    checkMix();
    checkSeparation();
    checkSimulation();
    if (findings_.empty()) return;
    const Finding* first = &findings_.front();
    for (const Finding& f : findings_) {
      if (std::pair(f.line, f.col) < std::pair(first->line, first->col)) first = &f;
    }
    throw ScenarioError(file_, first->line, first->col, first->path, first->detail);
  }

 private:
  struct Finding {
    int line, col;
    std::string path, detail;
  };

  // Location of the deepest written step of `p` (1:1 when nothing of it was written).
  std::pair<int, int> locate(const Path& p) const {
    std::pair<int, int> best{1, 1};
    const ParseInfoTree* t = &tree_;
    for (const auto& [f, i] : p.steps) {
      if (t == nullptr) break;
      const int index = f->is_repeated() ? std::max(i, 0) : -1;
      const auto loc = t->GetLocation(f, index);
      if (loc.line < 0) break;
      best = {loc.line + 1, loc.column + 1};
      t = f->message_type() != nullptr ? t->GetTreeForNested(f, index) : nullptr;
    }
    return best;
  }
  void fail(const Path& p, const std::string& value, const std::string& what) {
    const auto [l, c] = locate(p);
    findings_.push_back({l, c, p.str(), p.str() + " = " + value + ": " + what});
  }
  void complain(const Path& p, const std::string& what) {
    const auto [l, c] = locate(p);
    findings_.push_back({l, c, p.str(), p.str() + ": " + what});
  }
  void finite(const Path& p, double v) {
    if (!std::isfinite(v)) fail(p, num(v), "not a finite number");
  }
  void positive(const Path& p, double v) {
    if (!(v > 0.0)) fail(p, num(v), "must be > 0");
  }
  void nonNegative(const Path& p, double v) {
    if (!(v >= 0.0)) fail(p, num(v), "must be >= 0");
  }
  void vec(const Path& p, const Vec3& v) {
    finite(p("x"), v.x());
    finite(p("y"), v.y());
    finite(p("z"), v.z());
  }

  void checkVolume() {
    double lo_z = 0.0, hi_z = 0.0;
    std::string what;
    if (c_.has_tube()) {
      if (!checkTube()) return;
      lo_z = 0.0;
      hi_z = c_.altitude_max_m() + c_.tube().headroom_m();
      what = "the tube";
    } else {
      const Path at = Path()("volume");
      if (!c_.has_volume() || !c_.volume().has_min() || !c_.volume().has_max()) {
        complain(at,
                 "missing (the corridor needs volume { min {...} max {...} } or tube { "
                 "centreline {...} centreline {...} width_m: W })");
        return;
      }
      vec(at("min"), c_.volume().min());
      vec(at("max"), c_.volume().max());
      const utm::Vec3 lo = toVec3(c_.volume().min()), hi = toVec3(c_.volume().max());
      static constexpr const char* kAxes[] = {"x", "y", "z"};
      for (int k = 0; k < 3; ++k) {
        if (!(lo[k] < hi[k])) {
          fail(at("max")(kAxes[k]), num(hi[k]),
               std::string("must be greater than volume.min.") + kAxes[k] + " = " + num(lo[k]));
          return;
        }
      }
      box_ = utm::Aabb{lo, hi};
      has_box_ = true;
      lo_z = lo.z();
      hi_z = hi.z();
      what = "the volume";
    }
    const Path amin = Path()("altitude_min_m"), amax = Path()("altitude_max_m");
    if (!c_.has_altitude_min_m()) complain(amin, "missing (lower edge of the cruise band)");
    if (!c_.has_altitude_max_m()) complain(amax, "missing (upper edge of the cruise band)");
    const double a = c_.altitude_min_m(), b = c_.altitude_max_m();
    const std::string range =
        "outside the open z range of " + what + " (" + num(lo_z) + ", " + num(hi_z) + ")";
    if (c_.has_altitude_min_m() && !(a > lo_z && a < hi_z)) fail(amin, num(a), range);
    if (c_.has_altitude_max_m() && !(b > lo_z && b < hi_z)) fail(amax, num(b), range);
    if (c_.has_altitude_min_m() && c_.has_altitude_max_m() && b < a) {
      fail(amax, num(b), "must be >= altitude_min_m = " + num(a));
    }
    if (c_.altitude_layers() < 1) {
      fail(Path()("altitude_layers"), std::to_string(c_.altitude_layers()), "must be >= 1");
    }
  }

  // Checks the tube's own fields (true when valid); stores the tube in tube_ when the cruise
  // band's top is valid too.
  bool checkTube() {
    const Path at = Path()("tube");
    const Tube& t = c_.tube();
    const std::size_t before = findings_.size();
    if (t.centreline_size() < 2) {
      complain(at("centreline"),
               "needs at least 2 points, found " + std::to_string(t.centreline_size()));
    }
    for (int k = 0; k < t.centreline_size(); ++k) {
      const Point2& p = t.centreline(k);
      const Path pk = at("centreline", k);
      if (!p.has_x()) complain(pk("x"), "missing");
      if (!p.has_y()) complain(pk("y"), "missing");
      finite(pk("x"), p.x());
      finite(pk("y"), p.y());
      if (k > 0 && p.x() == t.centreline(k - 1).x() && p.y() == t.centreline(k - 1).y()) {
        fail(pk, "(" + num(p.x()) + ", " + num(p.y()) + ")",
             "repeats tube.centreline[" + std::to_string(k - 1) +
                 "] (consecutive points must differ)");
      }
    }
    if (!t.has_width_m()) {
      complain(at("width_m"), "missing (full tube width [m])");
    } else {
      finite(at("width_m"), t.width_m());
      positive(at("width_m"), t.width_m());
    }
    finite(at("headroom_m"), t.headroom_m());
    positive(at("headroom_m"), t.headroom_m());
    if (findings_.size() != before) return false;
    // The ceiling needs the band's top (checkVolume reports it when missing or out of range).
    if (c_.has_altitude_max_m() && c_.altitude_max_m() > 0.0 &&
        std::isfinite(c_.altitude_max_m())) {
      tube_.emplace(toTube(c_));
    }
    return true;
  }

  // Tube routes fly along the centreline: every segment must keep the planning margin from
  // every obstacle at every cruise level.
  void checkTubeClearance() {
    if (!tube_ || !findings_.empty()) return;
    const double margin = c_.planning().clearance_margin_m();
    const std::vector<utm::Vec2>& cl = tube_->centreline();
    for (int l = 0; l < c_.altitude_layers(); ++l) {
      const double z = layerAltitude(c_, l);
      for (std::size_t k = 0; k + 1 < cl.size(); ++k) {
        const utm::Vec3 a(cl[k].x(), cl[k].y(), z), b(cl[k + 1].x(), cl[k + 1].y(), z);
        for (const utm::Obstacle& o : obstacles_) {
          const double d = utm::segmentObstacleDistance(a, b, o);
          if (d >= margin) continue;
          fail(Path()("tube")("centreline", static_cast<int>(k + 1)),
               "(" + num(b.x()) + ", " + num(b.y()) + ")",
               "the centreline segment from tube.centreline[" + std::to_string(k) + "] passes " +
                   num(d) + " m from obstacle \"" + o.id + "\" at cruise altitude " + num(z) +
                   " m (routes follow the centreline; keep planning.clearance_margin_m = " +
                   num(margin) + " m)");
          return;
        }
      }
    }
  }

  void checkObstacles() {
    std::set<std::string> ids;
    for (int i = 0; i < c_.obstacle_size(); ++i) {
      const Obstacle& o = c_.obstacle(i);
      const Path at = Path()("obstacle", i);
      if (o.id().empty())
        complain(at("id"), "missing (every obstacle needs a unique id)");
      else if (!ids.insert(o.id()).second)
        fail(at("id"), '"' + o.id() + '"', "duplicate id");
      if (o.has_box()) {
        vec(at("box")("min"), o.box().min());
        vec(at("box")("max"), o.box().max());
        const utm::Vec3 lo = toVec3(o.box().min()), hi = toVec3(o.box().max());
        if (!(lo.array() <= hi.array()).all()) {
          fail(at("box")("max"), "(" + num(hi.x()) + ", " + num(hi.y()) + ", " + num(hi.z()) + ")",
               "must be >= box.min on every axis");
          continue;
        }
      } else if (o.has_cylinder()) {
        vec(at("cylinder")("base"), o.cylinder().base());
        positive(at("cylinder")("radius"), o.cylinder().radius());
        positive(at("cylinder")("height"), o.cylinder().height());
        if (!(o.cylinder().radius() > 0 && o.cylinder().height() > 0)) continue;
      } else {
        complain(at, "has no shape (box or cylinder)");
        continue;
      }
      obstacles_.push_back(toObstacle(o));
    }
  }

  void checkVertiports() {
    if (c_.vertiport_size() < 2) {
      complain(Path()("vertiport"),
               "needs at least 2 vertiports, found " + std::to_string(c_.vertiport_size()));
    }
    std::set<std::string> ids;
    for (int i = 0; i < c_.vertiport_size(); ++i) {
      const Vertiport& v = c_.vertiport(i);
      const Path at = Path()("vertiport", i);
      if (v.id().empty())
        complain(at("id"), "missing (every vertiport needs a unique id)");
      else if (!ids.insert(v.id()).second)
        fail(at("id"), '"' + v.id() + '"', "duplicate id");
      if (!v.has_position()) {
        complain(at("position"), "missing");
        continue;
      }
      vec(at("position"), v.position());
      nonNegative(at("pad_radius_m"), v.pad_radius_m());
      const utm::Vec3 p = toVec3(v.position());
      if (tube_) {
        const double d = tube_->distance(p);
        if (!(d + v.pad_radius_m() <= tube_->halfWidth()) || p.z() < tube_->floor() ||
            p.z() > tube_->ceiling()) {
          fail(at("position"), "(" + num(p.x()) + ", " + num(p.y()) + ", " + num(p.z()) + ")",
               "the pad (radius " + num(v.pad_radius_m()) + " m) is not inside the tube (centre " +
                   num(d) + " m from the centreline, half-width " + num(tube_->halfWidth()) +
                   " m, z range [" + num(tube_->floor()) + ", " + num(tube_->ceiling()) + "])");
        }
      }
      if (has_box_) {
        utm::Aabb pad = box_;
        pad.lo.head<2>().array() += v.pad_radius_m();
        pad.hi.head<2>().array() -= v.pad_radius_m();
        if (!pad.contains(p)) {
          fail(at("position"), "(" + num(p.x()) + ", " + num(p.y()) + ", " + num(p.z()) + ")",
               "the pad (radius " + num(v.pad_radius_m()) + " m) is not inside the volume");
        }
      }
      for (std::size_t k = 0; k < obstacles_.size(); ++k) {
        if (obstacles_[k].distance(p) <= v.pad_radius_m()) {
          fail(at("position"), "(" + num(p.x()) + ", " + num(p.y()) + ", " + num(p.z()) + ")",
               "the pad overlaps obstacle \"" + obstacles_[k].id + "\"");
          break;
        }
      }
    }
  }

  void checkDemand() {
    const Path at = Path()("demand");
    const Demand& d = c_.demand();
    if (d.has_concurrent()) {
      if (d.concurrent().flights() < 1) {
        fail(at("concurrent")("flights"), std::to_string(d.concurrent().flights()), "must be >= 1");
      }
      finite(at("concurrent")("departure_window_s"), d.concurrent().departure_window_s());
      nonNegative(at("concurrent")("departure_window_s"), d.concurrent().departure_window_s());
    } else if (d.has_flow()) {
      positive(at("flow")("flights_per_hour"), d.flow().flights_per_hour());
      positive(at("flow")("duration_s"), d.flow().duration_s());
      finite(at("flow")("flights_per_hour"), d.flow().flights_per_hour());
      finite(at("flow")("duration_s"), d.flow().duration_s());
    } else {
      complain(at, "missing (demand { concurrent {...} } or demand { flow {...} })");
    }
    if (d.has_tail_s()) positive(at("tail_s"), d.tail_s());
  }

  void checkMix() {
    const Path at = Path()("mix");
    const TrafficMix& m = c_.mix();
    nonNegative(at("cooperative"), m.cooperative());
    nonNegative(at("noncooperative"), m.noncooperative());
    if (m.cooperative() >= 0 && m.noncooperative() >= 0 &&
        !(m.cooperative() + m.noncooperative() > 0)) {
      fail(at("noncooperative"), num(m.noncooperative()),
           "cooperative + noncooperative must be > 0");
    }
    if (!(m.interceptor_rate() >= 0 && m.interceptor_rate() <= 1)) {
      fail(at("interceptor_rate"), num(m.interceptor_rate()), "must be in [0, 1]");
    }
    positive(at("formation_offset_m"), m.formation_offset_m());
    positive(at("spawn_distance_min_m"), m.spawn_distance_min_m());
    if (!(m.spawn_distance_max_m() >= m.spawn_distance_min_m())) {
      fail(at("spawn_distance_max_m"), num(m.spawn_distance_max_m()),
           "must be >= spawn_distance_min_m = " + num(m.spawn_distance_min_m()));
    }
    if (!(m.spawn_bearing_min_deg() >= 0 && m.spawn_bearing_min_deg() <= 180)) {
      fail(at("spawn_bearing_min_deg"), num(m.spawn_bearing_min_deg()), "must be in [0, 180]");
    }
    if (!(m.spawn_bearing_max_deg() >= m.spawn_bearing_min_deg() &&
          m.spawn_bearing_max_deg() <= 180)) {
      fail(at("spawn_bearing_max_deg"), num(m.spawn_bearing_max_deg()),
           "must be in [spawn_bearing_min_deg, 180]");
    }
    nonNegative(at("spawn_altitude_jitter_m"), m.spawn_altitude_jitter_m());
    if (!(m.encounter_fraction_min() > 0 && m.encounter_fraction_min() < 1)) {
      fail(at("encounter_fraction_min"), num(m.encounter_fraction_min()), "must be in (0, 1)");
    }
    if (!(m.encounter_fraction_max() >= m.encounter_fraction_min() &&
          m.encounter_fraction_max() < 1)) {
      fail(at("encounter_fraction_max"), num(m.encounter_fraction_max()),
           "must be in [encounter_fraction_min, 1)");
    }
    nonNegative(at("pursuit_lead_s"), m.pursuit_lead_s());
  }

  void checkSeparation() {
    const Path at = Path()("separation");
    const Separation& s = c_.separation();
    const double r = s.collision_radius_m(), rn = s.nmac_radius_m(), hn = s.nmac_half_height_m(),
                 rp = s.protected_radius_m(), hp = s.protected_half_height_m();
    positive(at("collision_radius_m"), r);
    if (!(rn >= r)) fail(at("nmac_radius_m"), num(rn), "must be >= collision_radius_m");
    if (!(hn >= r)) fail(at("nmac_half_height_m"), num(hn), "must be >= collision_radius_m");
    if (!(rp >= rn)) fail(at("protected_radius_m"), num(rp), "must be >= nmac_radius_m");
    if (!(hp >= hn)) {
      fail(at("protected_half_height_m"), num(hp), "must be >= nmac_half_height_m");
    }
    nonNegative(at("lookahead_s"), s.lookahead_s());
  }

  void checkSimulation() {
    const Path at = Path()("simulation");
    const Simulation& s = c_.simulation();
    positive(at("dt_s"), s.dt_s());
    positive(at("move_delta_m"), s.move_delta_m());
    positive(at("collision_radius_m"), s.collision_radius_m());
    positive(at("goal_radius_m"), s.goal_radius_m());
    positive(at("evasion_range_m"), s.evasion_range_m());
    const Path sens = Path()("sensors");
    positive(sens("camera_range_m"), c_.sensors().camera_range_m());
    positive(sens("lidar_range_m"), c_.sensors().lidar_range_m());
    nonNegative(sens("gps_noise_sigma_m"), c_.sensors().gps_noise_sigma_m());
    positive(sens("ttc_cap_s"), c_.sensors().ttc_cap_s());
    const Path pl = Path()("planning");
    positive(pl("clearance_margin_m"), c_.planning().clearance_margin_m());
    if (c_.planning().max_evaluations() < 1) {
      fail(pl("max_evaluations"), std::to_string(c_.planning().max_evaluations()), "must be >= 1");
    }
    positive(pl("octree_resolution_m"), c_.planning().octree_resolution_m());
  }

  const CorridorScenario& c_;
  const ParseInfoTree& tree_;
  std::string file_;
  std::vector<Finding> findings_;
  utm::Aabb box_;
  bool has_box_ = false;
  std::optional<utm::PolylineTube> tube_;  // set once the tube's fields are valid
  std::vector<utm::Obstacle> obstacles_;
};

}  // namespace

CorridorScenario parseCorridor(std::string_view text, const std::string& display_name) {
  if (text.size() > (64u << 20)) throw ScenarioError(display_name, 0, 0, "", "file too large");
  CorridorScenario c;
  pb::TextFormat::Parser parser;
  CollectFirst errors;
  parser.RecordErrorsTo(&errors);
  ParseInfoTree tree;
  parser.WriteLocationsTo(&tree);
  pb::io::ArrayInputStream input(text.data(), static_cast<int>(text.size()));
  if (!parser.Parse(&input, &c)) {
    if (!errors.has) throw ScenarioError(display_name, 0, 0, "", "cannot parse the file");
    throw ScenarioError(display_name, errors.line + 1, std::max(errors.column, 0) + 1, "",
                        errors.message.substr(0, 300));
  }
  Checker(c, tree, display_name).run();
  return c;
}

CorridorScenario loadCorridor(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in || std::filesystem::is_directory(file)) {
    throw ScenarioError(file.string(), 0, 0, "", "cannot open file");
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return parseCorridor(ss.str(), file.string());
}

}  // namespace utm::scenario
