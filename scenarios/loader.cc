#include "scenarios/loader.h"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "scenarios/file_kind.h"
#include "scenarios/format_version.h"
#include "scenarios/input_limits.h"
#include "scenarios/obstacles.h"
#include "scenarios/simulation_checks.h"
#include "scenarios/text_diagnostics.h"

namespace utm::scenario {
namespace {

namespace fs = std::filesystem;
namespace pb = google::protobuf;
using ParseInfoTree = pb::TextFormat::ParseInfoTree;

const char* roleName(Role role) {
  const std::string& name = Role_Name(role);
  return name.empty() ? "an unknown role" : name.c_str();
}

// ---------------------------------------------------------------------------------------------
// Semantic checks.

class Validator {
 public:
  Validator(Scenario& scenario, const ParseInfoTree& tree, const std::string& file,
            const fs::path& base_dir)
      : s_(scenario), base_dir_(base_dir), d_(tree, file) {}

  // Runs every check; throws the earliest finding as a ScenarioError.
  void run() {
    // Counts first (the later checks loop over the entries), then every number and string.
    d_.atMostEntries(s_, root(), "agent", kMaxAgents, "input_limits.h");
    d_.atMostEntries(s_, root(), "obstacle", kMaxObstacles, "input_limits.h");
    d_.atMostEntries(s_.encounters(), root()("encounters"), "adversary_mode", kMaxEncounterModes,
                     "input_limits.h");
    d_.throwFirst();
    d_.checkScalars(s_, root());
    d_.throwFirst();  // later checks compare numbers, so non-finite values stop here
    checkAirspace();
    checkSimulation();
    checkSensors();
    checkRandomization();
    checkPlanning();
    checkObstacles();
    checkAgents();
    checkAdversaryRules();
    checkPhase();
    checkEncounters();
    checkOctomapFile();
    checkOutputs();
    checkClearanceMap();
    d_.throwFirst();
  }

 private:
  FieldPath root() const { return FieldPath(Scenario::descriptor()); }

  // Checks that a referenced file exists; returns the resolved path.
  std::optional<fs::path> checkFile(const std::string& value, const FieldPath& p,
                                    const char* kind) {
    if (value.empty()) {
      d_.fail(p, quoteText(value), std::string("empty ") + kind + " path");
      return std::nullopt;
    }
    const fs::path resolved = resolve(value);
    std::error_code ec;
    const fs::file_status st = fs::status(resolved, ec);
    if (!fs::exists(st)) {
      d_.fail(p, quoteText(value), std::string(kind) + " not found: " + resolved.string());
      return std::nullopt;
    }
    if (!fs::is_regular_file(st)) {
      d_.fail(p, quoteText(value),
              std::string(kind) + " is not a regular file: " + resolved.string());
      return std::nullopt;
    }
    return resolved;
  }

  fs::path resolve(const std::string& value) const {
    const fs::path p(value);
    if (p.is_absolute() || base_dir_.empty()) return p.lexically_normal();
    return (base_dir_ / p).lexically_normal();
  }

  // Reports a point outside the airspace or inside a (valid) obstacle.
  void checkPlacement(const Vec3& point, const FieldPath& p) {
    const utm::Vec3 v = toVec3(point);
    if (airspace_ && !airspace_->contains(v)) {
      d_.fail(p, formatPoint(v), "outside the airspace " + formatBox(*airspace_));
      return;
    }
    for (const auto& [index, obstacle] : obstacles_) {
      if (obstacle.contains(v)) {
        d_.fail(p, formatPoint(v),
                "inside obstacle[" + std::to_string(index) + "] " + quoteText(obstacle.id));
        return;
      }
    }
  }

  // --- the sections ---

  void checkAirspace() {
    const FieldPath at = root()("airspace");
    if (!s_.has_airspace()) {
      d_.complain(at, "missing (the scenario needs airspace { min {...} max {...} })");
      return;
    }
    const Airspace& a = s_.airspace();
    if (!a.has_min()) d_.complain(at("min"), "missing (the airspace's lower corner)");
    if (!a.has_max()) d_.complain(at("max"), "missing (the airspace's upper corner)");
    if (!a.has_min() || !a.has_max()) return;
    const utm::Vec3 lo = toVec3(a.min());
    const utm::Vec3 hi = toVec3(a.max());
    static constexpr const char* kAxes[] = {"x", "y", "z"};
    bool ok = true;
    for (int k = 0; k < 3; ++k) {
      if (lo[k] >= hi[k]) {
        d_.fail(at("max")(kAxes[k]), formatNumber(hi[k]),
                std::string("must be greater than airspace.min.") + kAxes[k] + " = " +
                    formatNumber(lo[k]));
        ok = false;
      }
    }
    if (ok) airspace_ = utm::Aabb{lo, hi};
  }

  void checkSimulation() {
    const FieldPath at = root()("simulation");
    const Simulation& sim = s_.simulation();
    checkMotion(d_, sim, at);
    d_.atLeast(sim, at, "max_steps", 1);
    d_.atMost(sim, at, "max_steps", kMaxSteps, "input_limits.h");
    const double agent_steps = static_cast<double>(sim.max_steps()) * s_.agent_size();
    if (sim.max_steps() <= kMaxSteps && agent_steps > kMaxAgentSteps) {
      d_.fail(at("max_steps"), std::to_string(sim.max_steps()),
              fmt::format("{} agents x {} steps = {:.0f} drone-steps per episode, more than {:.0f} "
                          "(each is one FCD line; input_limits.h)",
                          s_.agent_size(), sim.max_steps(), agent_steps, kMaxAgentSteps));
    }
    d_.nonNegative(sim, at, "separation_shaping_m");
    if (sim.collision_scope() == Simulation::COLLISION_SCOPE_UNSPECIFIED) {
      d_.fail(at("collision_scope"), "COLLISION_SCOPE_UNSPECIFIED",
              "must be HERO_PAIRS or ALL_PAIRS");
    }
    if (airspace_) {
      const double lo = airspace_->lo.z();
      const double hi = airspace_->hi.z();
      d_.checkDouble(
          sim, at, "cruise_altitude_m", [&](double v) { return v >= lo && v <= hi; },
          "outside the airspace's z range [" + formatNumber(lo) + ", " + formatNumber(hi) + "]");
    }
  }

  void checkSensors() { scenario::checkSensors(d_, s_.sensors(), root()("sensors")); }

  void checkRandomization() {
    d_.nonNegative(s_.randomization(), root()("randomization"), "start_jitter_m");
  }

  void checkPlanning() {
    const FieldPath at = root()("planning");
    const Planning& planning = s_.planning();
    checkPlanningSection(d_, planning, at);
  }

  void checkObstacles() {
    std::map<std::string, int> first_index;
    for (int i = 0; i < s_.obstacle_size(); ++i) {
      const Obstacle& o = s_.obstacle(i);
      const FieldPath at = root()("obstacle", i);
      d_.checkId(o, at, "obstacle", first_index);
      if (checkShape(o, at)) obstacles_.emplace_back(i, toObstacle(o));
    }
  }

  // Returns true when the obstacle's shape is usable for containment tests.
  bool checkShape(const Obstacle& o, const FieldPath& at) {
    switch (o.shape_case()) {
      case Obstacle::SHAPE_NOT_SET:
        d_.complain(at, "shape missing (set box {...} or cylinder {...})");
        return false;
      case Obstacle::kBox: {
        const FieldPath box = at("box");
        const Box& b = o.box();
        if (!b.has_min()) d_.complain(box("min"), "missing (the box's lower corner)");
        if (!b.has_max()) d_.complain(box("max"), "missing (the box's upper corner)");
        if (!b.has_min() || !b.has_max()) return false;
        const utm::Vec3 lo = toVec3(b.min());
        const utm::Vec3 hi = toVec3(b.max());
        static constexpr const char* kAxes[] = {"x", "y", "z"};
        bool ok = true;
        for (int k = 0; k < 3; ++k) {
          if (lo[k] > hi[k]) {
            d_.fail(
                box("max")(kAxes[k]), formatNumber(hi[k]),
                "must be >= " + at.str() + ".box.min." + kAxes[k] + " = " + formatNumber(lo[k]));
            ok = false;
          }
        }
        return ok;
      }
      case Obstacle::kCylinder: {
        const FieldPath cyl = at("cylinder");
        const Cylinder& c = o.cylinder();
        bool ok = true;
        if (!c.has_base()) {
          d_.complain(cyl("base"), "missing (centre of the cylinder's bottom disc)");
          ok = false;
        }
        for (const char* name : {"radius", "height"}) {
          const FieldPath p = cyl(name);
          const pb::Reflection* r = c.GetReflection();
          if (!r->HasField(c, p.field())) {
            d_.complain(p, "missing (must be > 0)");
            ok = false;
          } else if (!(r->GetDouble(c, p.field()) > 0.0)) {
            d_.fail(p, formatNumber(r->GetDouble(c, p.field())), "must be > 0");
            ok = false;
          }
        }
        return ok;
      }
    }
    return false;
  }

  void checkAgents() {
    const FieldPath agents = root()("agent");
    if (s_.agent_size() == 0) {
      d_.complain(agents, "missing (the scenario needs at least one agent, with exactly one HERO)");
      return;
    }
    std::map<std::string, int> first_index;
    int hero = -1;
    for (int i = 0; i < s_.agent_size(); ++i) {
      Agent& a = *s_.mutable_agent(i);
      const FieldPath at = root()("agent", i);
      d_.checkId(a, at, "agent", first_index);
      if (!a.has_role()) {
        d_.complain(at("role"), "missing (HERO, FRIEND or ADVERSARY)");
      } else if (a.role() == ROLE_UNSPECIFIED) {
        d_.fail(at("role"), "ROLE_UNSPECIFIED", "must be HERO, FRIEND or ADVERSARY");
      } else if (a.role() == HERO) {
        if (hero >= 0) {
          d_.fail(at("role"), "HERO",
                  "a scenario has exactly one HERO (agent[" + std::to_string(hero) +
                      "] is already one)");
        } else {
          hero = i;
        }
      }
      const bool generated = s_.has_encounters();  // positions come from the generator
      if (!a.has_start()) {
        if (!generated) d_.complain(at("start"), "missing (the agent's start position)");
      } else {
        checkPlacement(a.start(), at("start"));
      }
      if (a.role() == HERO || a.role() == FRIEND) {
        if (!a.has_goal()) {
          if (!generated)
            d_.complain(at("goal"), std::string("missing (a ") + roleName(a.role()) +
                                        " needs a landing point)");
        } else {
          checkPlacement(a.goal(), at("goal"));
        }
      }
      if (a.has_controller()) checkController(a, at("controller"));
      if (a.role() == ADVERSARY) has_adversary_ = true;
    }
    if (hero < 0) {
      d_.complain(agents, "no agent has role HERO (a scenario needs exactly one)");
    } else {
      checkStartSeparation(hero);
    }
  }

  // Reports an agent that starts within the collision radius of the Hero (Hero-Friend and
  // Hero-Adversary contacts are collisions, so the episode would begin in one).
  void checkStartSeparation(int hero) {
    const Agent& h = s_.agent(hero);
    const double radius = s_.simulation().collision_radius_m();
    if (!h.has_start() || !(radius > 0.0)) return;
    const utm::Vec3 hero_start = toVec3(h.start());
    for (int i = 0; i < s_.agent_size(); ++i) {
      const Agent& a = s_.agent(i);
      if (i == hero || !a.has_start()) continue;
      const utm::Vec3 v = toVec3(a.start());
      const double d = (v - hero_start).norm();
      if (d < radius) {
        d_.fail(root()("agent", i)("start"), formatPoint(v),
                formatNumber(d) + " m from the HERO's start agent[" + std::to_string(hero) +
                    "].start, closer than simulation.collision_radius_m = " + formatNumber(radius) +
                    " (the episode would begin in a collision)");
      }
    }
  }

  void checkController(Agent& a, const FieldPath& at) {
    Controller& c = *a.mutable_controller();
    const bool known_role = a.role() == HERO || a.role() == FRIEND || a.role() == ADVERSARY;
    switch (c.kind_case()) {
      case Controller::KIND_NOT_SET:
        d_.complain(at,
                    "empty (set route_follower, pursuit, policy or reference_evader, or omit "
                    "controller)");
        break;
      case Controller::kRouteFollower:
        if (a.role() == ADVERSARY) {
          d_.complain(at("route_follower"),
                      "only for HERO and FRIEND agents (this agent is ADVERSARY; use pursuit)");
        }
        break;
      case Controller::kPursuit:
        if (known_role && a.role() != ADVERSARY) {
          d_.complain(at("pursuit"), std::string("only for ADVERSARY agents (this agent is ") +
                                         roleName(a.role()) + "; use route_follower)");
        }
        d_.nonNegative(c.pursuit(), at("pursuit"), "lead_time_s");
        break;
      case Controller::kReferenceEvader: {
        const FieldPath p = at("reference_evader");
        if (a.role() == ADVERSARY) {
          d_.complain(p, "only for HERO and FRIEND agents (this agent is ADVERSARY; use pursuit)");
        }
        const ReferenceEvader& e = c.reference_evader();
        d_.atLeast(e, p, "depth", 1);
        // policy::ReferenceEvaderParams::kMaxDepth: the search grows as 36^depth.
        if (e.depth() > 6) {
          d_.fail(p("depth"), std::to_string(e.depth()),
                  "must be <= 6 (the search grows as 36^depth)");
        }
        d_.positive(e, p, "safety_margin_m");
        d_.nonNegative(e, p, "separation_weight");
        break;
      }
      case Controller::kPolicy: {
        const FieldPath p = at("policy")("checkpoint");
        PolicyController& policy = *c.mutable_policy();
        if (!policy.has_checkpoint()) {
          d_.complain(p, "missing (path of the policy checkpoint file)");
        } else if (const auto path = checkFile(policy.checkpoint(), p, "policy checkpoint")) {
          policy.set_checkpoint(path->string());
        }
        break;
      }
    }
  }

  void checkAdversaryRules() {
    const FieldPath at = root()("adversary");
    const AdversaryRules& rules = s_.adversary();
    if (rules.mode() == AdversaryRules::MODE_UNSPECIFIED) {
      d_.fail(at("mode"), "MODE_UNSPECIFIED", "must be UNLIMITED, SINGLE_ATTACK or PERSISTENT");
    }
    d_.atLeast(rules, at, "max_passes", 1);
    d_.atMost(rules, at, "max_passes", kMaxAdversaryPasses, "input_limits.h");
    d_.positive(rules, at, "pass_radius_m");
    d_.checkDouble(
        rules, at, "reposition_fraction", [](double v) { return v > 0.0 && v < 1.0; },
        "must be inside (0, 1)");
    if (!airspace_) return;
    if (rules.has_target_zone()) {
      const utm::Vec3 v = toVec3(rules.target_zone());
      if (!airspace_->contains(v)) {
        d_.fail(at("target_zone"), formatPoint(v), "outside the airspace " + formatBox(*airspace_));
      }
    } else if (has_adversary_) {
      const utm::Vec3 v(10.0, 10.0, 10.0);  // the schema's documented default
      if (!airspace_->contains(v)) {
        d_.fail(at("target_zone"), formatPoint(v) + " (default)",
                "outside the airspace " + formatBox(*airspace_));
      }
    }
  }

  // The phase must be set; the adversary phases need an ADVERSARY agent, and the two evaluation
  // scenarios fix the adversary's pass rules (Scenario 1: one attack, Scenario 2: persistent).
  void checkPhase() {
    const FieldPath at = root()("phase");
    const Phase phase = s_.phase();
    const std::string value = Phase_Name(phase) + (s_.has_phase() ? "" : " (default)");
    if (phase == PHASE_UNSPECIFIED) {
      d_.fail(at, value,
              "must be PHASE1_GOAL_SEEKING, PHASE2_ADVERSARY, SCENARIO1_SINGLE_ATTACK or "
              "SCENARIO2_PERSISTENT");
      return;
    }
    if (phase == PHASE1_GOAL_SEEKING) return;
    if (!has_adversary_ && s_.agent_size() > 0) {
      d_.fail(at, value, "needs an agent with role ADVERSARY");
    }
    const AdversaryRules::Mode mode = s_.adversary().mode();
    const AdversaryRules::Mode needed = phase == SCENARIO1_SINGLE_ATTACK
                                            ? AdversaryRules::SINGLE_ATTACK
                                        : phase == SCENARIO2_PERSISTENT ? AdversaryRules::PERSISTENT
                                                                        : mode;
    if (mode != needed && mode != AdversaryRules::MODE_UNSPECIFIED) {
      d_.fail(root()("adversary")("mode"),
              AdversaryRules::Mode_Name(mode) + (s_.adversary().has_mode() ? "" : " (default)"),
              "phase " + Phase_Name(phase) + " needs mode " + AdversaryRules::Mode_Name(needed));
    }
  }

  // A closed interval field of `encounters`: min <= max and both satisfy `ok`.
  template <class Pred>
  void checkRange(const Encounters& e, const char* name, Pred ok, const std::string& what) {
    const FieldPath at = root()("encounters")(name);
    const pb::Reflection* r = e.GetReflection();
    if (!r->HasField(e, at.field())) return;
    const Range& range = static_cast<const Range&>(r->GetMessage(e, at.field()));
    if (!range.has_min()) d_.complain(at("min"), "missing (the interval's lower bound)");
    if (!range.has_max()) d_.complain(at("max"), "missing (the interval's upper bound)");
    if (!range.has_min() || !range.has_max()) return;
    d_.checkDouble(range, at, "min", ok, what);
    d_.checkDouble(range, at, "max", ok, what);
    if (range.min() > range.max()) {
      d_.fail(at("max"), formatNumber(range.max()),
              "must be >= " + at.str() + ".min = " + formatNumber(range.min()));
    }
  }

  // Generated encounters: valid intervals, a template cast (one HERO, at most one FRIEND and
  // one ADVERSARY) and a step limit that leaves time to fly the longest mission.
  void checkEncounters() {
    if (!s_.has_encounters()) return;
    const FieldPath at = root()("encounters");
    const Encounters& e = s_.encounters();
    const auto positive = [](double v) { return v > 0.0; };
    const auto nonNegative = [](double v) { return v >= 0.0; };
    checkRange(e, "mission_length_m", positive, "must be > 0");
    checkRange(
        e, "heading_deg", [](double v) { return v >= -360.0 && v <= 720.0; },
        "must be in [-360, 720] degrees");
    if (airspace_) {
      const double lo = airspace_->lo.z();
      const double hi = airspace_->hi.z();
      checkRange(
          e, "cruise_altitude_m", [&](double v) { return v > lo && v <= hi; },
          "outside the airspace's z range (" + formatNumber(lo) + ", " + formatNumber(hi) + "]");
    }
    checkRange(
        e, "target_fraction", [](double v) { return v >= 0.0 && v <= 1.0; }, "must be in [0, 1]");
    checkRange(e, "adversary_range_m", positive, "must be > 0");
    checkRange(
        e, "adversary_bearing_deg", [](double v) { return std::abs(v) <= 360.0; },
        "must be in [-360, 360] degrees");
    checkRange(
        e, "adversary_altitude_m", [](double) { return true; }, "");
    checkRange(e, "friend_offset_m", nonNegative, "must be >= 0");
    checkRange(e, "gps_noise_sigma_m", nonNegative, "must be >= 0");
    checkRange(
        e, "camera_dropout", [](double v) { return v >= 0.0 && v < 1.0; }, "must be in [0, 1)");
    checkRange(e, "gust_sigma_m", nonNegative, "must be >= 0");
    checkRange(e, "airspace_margin_m", positive, "must be > 0");
    d_.nonNegative(e, at, "boundary_margin_m");
    if (e.friend_side() == Encounters::SIDE_UNSPECIFIED) {
      d_.fail(at("friend_side"), "SIDE_UNSPECIFIED", "must be LEFT, RIGHT or EITHER");
    }
    for (int i = 0; i < e.adversary_mode_size(); ++i) {
      if (e.adversary_mode(i) == AdversaryRules::MODE_UNSPECIFIED) {
        d_.fail(at("adversary_mode", i), "MODE_UNSPECIFIED",
                "must be UNLIMITED, SINGLE_ATTACK or PERSISTENT");
      }
    }
    std::map<Role, int> seen;
    for (int i = 0; i < s_.agent_size(); ++i) {
      const Role role = s_.agent(i).role();
      if ((role == FRIEND || role == ADVERSARY) && seen.count(role) > 0) {
        d_.fail(root()("agent", i)("role"), Role_Name(role),
                "generated encounters have at most one " + Role_Name(role) + " (agent[" +
                    std::to_string(seen[role]) + "] is one)");
      }
      seen.emplace(role, i);
    }
    // The longest nominal route (climb, cruise, descent) must take at most 2/3 of the steps.
    const Range& len = e.mission_length_m();
    const Range& alt = e.cruise_altitude_m();
    const double longest = (e.has_mission_length_m() && len.has_max() ? len.max() : 120.0) +
                           2.0 * (e.has_cruise_altitude_m() && alt.has_max() ? alt.max() : 15.0);
    const double move = s_.simulation().move_delta_m();
    if (move > 0.0) {
      const double needed = std::ceil(1.5 * longest / move);
      if (s_.simulation().max_steps() < needed) {
        d_.fail(root()("simulation")("max_steps"),
                std::to_string(s_.simulation().max_steps()) +
                    (s_.simulation().has_max_steps() ? "" : " (default)"),
                fmt::format("too few for the longest generated mission ({} m of route): needs "
                            ">= {} (1.5 x its length in moves)",
                            formatNumber(longest), formatNumber(needed)));
      }
    }
  }

  void checkOctomapFile() {
    if (!s_.has_octomap_file()) return;
    if (const auto path = checkFile(s_.octomap_file(), root()("octomap_file"), "octomap file")) {
      s_.set_octomap_file(path->string());
    }
  }

  // Output paths must be non-empty when given and must not name the same file.
  void checkOutputs() {
    const FieldPath at = root()("outputs");
    const Outputs& out = s_.outputs();
    if (out.has_fcd_output() && out.fcd_output().empty()) {
      d_.fail(at("fcd_output"), quoteText(""),
              "empty output path (omit the field for no FCD output)");
    }
    if (out.has_summary_json() && out.summary_json().empty()) {
      d_.fail(at("summary_json"), quoteText(""),
              "empty output path (omit the field for no summary)");
    }
    if (!out.fcd_output().empty() && fs::path(out.fcd_output()).lexically_normal() ==
                                         fs::path(out.summary_json()).lexically_normal()) {
      d_.fail(at("summary_json"), quoteText(out.summary_json()),
              "same file as outputs.fcd_output (one would overwrite the other)");
    }
  }

  void checkClearanceMap() {
    if (!airspace_) return;
    scenario::checkClearanceMap(d_, s_.planning(), root(), *airspace_, root()("airspace"),
                                obstacles_);
  }

  Scenario& s_;
  const fs::path& base_dir_;
  Diagnostics d_;
  std::optional<utm::Aabb> airspace_;                     // set when the airspace is valid
  std::vector<std::pair<int, utm::Obstacle>> obstacles_;  // valid obstacles with their index
  bool has_adversary_ = false;
};

}  // namespace

Scenario parseScenario(std::string_view text, const std::string& display_name,
                       const std::filesystem::path& base_dir) {
  requireFileKind(text, display_name, FileKind::kThreeAgent);
  Scenario scenario;
  ParseInfoTree tree;
  parseVersionedText(text, display_name, scenario, tree, kScenarioFormatVersion);
  Validator(scenario, tree, display_name, base_dir).run();
  return scenario;
}

Scenario loadScenario(const std::filesystem::path& file) {
  return parseScenario(readTextFile(file), file.string(), file.parent_path());
}

}  // namespace utm::scenario
