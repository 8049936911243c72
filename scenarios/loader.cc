#include "scenarios/loader.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <google/protobuf/text_format.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <stdexcept>
#include <tuple>
#include <utility>
#include <vector>

#include "scenarios/obstacles.h"

namespace utm::scenario {
namespace {

namespace fs = std::filesystem;
namespace pb = google::protobuf;
using ParseInfoTree = pb::TextFormat::ParseInfoTree;

// Longest string value or parser message echoed in a diagnostic [bytes]; keeps messages on one
// short line even for a 1 MB token.
constexpr std::size_t kMaxEcho = 80;
constexpr std::size_t kMaxParserMessage = 300;

// ---------------------------------------------------------------------------------------------
// Value formatting for messages.

std::string formatDouble(double v) {
  char buf[64];
  const auto result = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, result.ptr);
}

std::string formatPoint(const utm::Vec3& v) {
  return "(" + formatDouble(v.x()) + ", " + formatDouble(v.y()) + ", " + formatDouble(v.z()) + ")";
}

std::string formatBox(const utm::Aabb& b) {
  return "[" + formatPoint(b.lo) + ", " + formatPoint(b.hi) + "]";
}

// Appends `text` to `out` with non-printable bytes escaped as \xHH (and, when `quotes`, also
// double quotes and backslashes), cut at `limit` bytes of input (an ellipsis marks the cut).
void appendEscaped(std::string& out, std::string_view text, std::size_t limit, bool quotes) {
  static constexpr char kHex[] = "0123456789abcdef";
  const std::size_t n = std::min(text.size(), limit);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (quotes && (c == '"' || c == '\\')) {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 0xf];
    }
  }
  if (text.size() > limit) out += "...";
}

std::string quote(std::string_view text) {
  std::string out = "\"";
  appendEscaped(out, text, kMaxEcho, /*quotes=*/true);
  out += '"';
  return out;
}

// True when `s` is well-formed UTF-8 without ASCII control characters.
bool isCleanUtf8(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      if (c < 0x20 || c == 0x7f) return false;
      ++i;
      continue;
    }
    int len = 0;
    std::uint32_t cp = 0;
    if ((c & 0xe0) == 0xc0) {
      len = 2;
      cp = c & 0x1f;
    } else if ((c & 0xf0) == 0xe0) {
      len = 3;
      cp = c & 0x0f;
    } else if ((c & 0xf8) == 0xf0) {
      len = 4;
      cp = c & 0x07;
    } else {
      return false;
    }
    if (i + len > s.size()) return false;
    for (int k = 1; k < len; ++k) {
      const auto cc = static_cast<unsigned char>(s[i + k]);
      if ((cc & 0xc0) != 0x80) return false;
      cp = (cp << 6) | (cc & 0x3f);
    }
    static constexpr std::uint32_t kMinCodePoint[] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < kMinCodePoint[len] || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff)) return false;
    i += len;
  }
  return true;
}

const char* roleName(Role role) {
  const std::string& name = Role_Name(role);
  return name.empty() ? "an unknown role" : name.c_str();
}

// ---------------------------------------------------------------------------------------------
// Field paths and their locations in the parsed text.

// One step of a field path: a field and, for repeated fields, the element index (-1 for a
// singular field, or for a repeated field as a whole).
struct Step {
  const pb::FieldDescriptor* field;
  int index;
};

// A path from the Scenario root to a field, e.g. agent[1].start.x.
class FieldPath {
 public:
  explicit FieldPath(const pb::Descriptor* root) : type_(root) {}

  // The child field `name` of this (message-typed) path; `index` selects a repeated element.
  FieldPath operator()(std::string_view name, int index = -1) const {
    if (type_ == nullptr) throw std::logic_error("scenario loader: path into a scalar field");
    const pb::FieldDescriptor* f = type_->FindFieldByName(std::string(name));
    if (f == nullptr) {
      throw std::logic_error("scenario loader: no field " + std::string(name) + " in " +
                             type_->full_name());
    }
    return child(f, index);
  }

  FieldPath child(const pb::FieldDescriptor* f, int index) const {
    FieldPath next = *this;
    next.steps_.push_back({f, f->is_repeated() ? index : -1});
    next.type_ = f->message_type();
    return next;
  }

  const pb::FieldDescriptor* field() const { return steps_.back().field; }
  const std::vector<Step>& steps() const { return steps_; }

  std::string str() const {
    std::string out;
    for (const Step& s : steps_) {
      if (!out.empty()) out += '.';
      out += s.field->name();
      if (s.index >= 0) out += '[' + std::to_string(s.index) + ']';
    }
    return out;
  }

 private:
  const pb::Descriptor* type_;
  std::vector<Step> steps_;
};

struct Location {
  int line = 1;    // 1-based
  int column = 1;  // 1-based
};

// The location of the deepest step of `path` that appears in the text: the field itself when
// it was written, otherwise its nearest written ancestor, otherwise 1:1. Elements of a list
// (`agent: [{...}, {...}]`) have no location of their own; they fall back to the list's.
Location locate(const ParseInfoTree& root, const FieldPath& path) {
  Location best;
  const ParseInfoTree* tree = &root;
  for (const Step& s : path.steps()) {
    if (tree == nullptr) break;
    const int index = s.field->is_repeated() ? std::max(s.index, 0) : -1;
    pb::TextFormat::ParseLocation loc = tree->GetLocation(s.field, index);
    if (loc.line < 0 && index > 0) loc = tree->GetLocation(s.field, 0);
    if (loc.line >= 0) best = {loc.line + 1, loc.column + 1};
    const bool whole_list = s.field->is_repeated() && s.index < 0;
    tree = s.field->message_type() != nullptr && !whole_list
               ? tree->GetTreeForNested(s.field, index)
               : nullptr;
    if (loc.line < 0 && tree == nullptr) break;
  }
  return best;
}

// ---------------------------------------------------------------------------------------------
// Syntax errors.

// Keeps the first error the text-format parser reports.
class FirstErrorCollector : public pb::io::ErrorCollector {
 public:
  void AddError(int line, pb::io::ColumnNumber column, const std::string& message) override {
    if (has_error_) return;
    has_error_ = true;
    line_ = line;
    column_ = column;
    message_ = message;
  }
  void AddWarning(int, pb::io::ColumnNumber, const std::string&) override {}

  bool has_error() const { return has_error_; }
  int line() const { return line_; }
  int column() const { return column_; }
  const std::string& message() const { return message_; }

 private:
  bool has_error_ = false;
  int line_ = -1;
  int column_ = -1;
  std::string message_;
};

class QuietErrorCollector : public pb::io::ErrorCollector {
 public:
  void AddError(int, pb::io::ColumnNumber, const std::string&) override {}
};

// The text-format parser reports some errors only after consuming the offending token, at the
// start of the *next* token. These message fragments identify them; the loader moves their
// location back to the offending token.
constexpr std::string_view kAfterTokenErrors[] = {
    "Unknown enumeration value",        // the enum value
    "has no field named",               // the field name
    "is specified multiple times",      // the field name
    "is specified along with field",    // the field name (second member of a oneof)
    "Invalid value for boolean field",  // the value
};

bool reportedAfterToken(const std::string& message) {
  for (std::string_view fragment : kAfterTokenErrors) {
    if (message.find(fragment) != std::string::npos) return true;
  }
  return false;
}

// 0-based start of the token that precedes the token starting at (line, column), found by
// re-tokenizing `text` the way the text-format parser does; nullopt when no token starts there.
std::optional<std::pair<int, int>> previousTokenStart(std::string_view text, int line, int column) {
  pb::io::ArrayInputStream input(text.data(), static_cast<int>(text.size()));
  QuietErrorCollector quiet;
  pb::io::Tokenizer tokenizer(&input, &quiet);
  tokenizer.set_allow_f_after_float(true);
  tokenizer.set_comment_style(pb::io::Tokenizer::SH_COMMENT_STYLE);
  tokenizer.set_require_space_after_number(false);
  tokenizer.set_allow_multiline_strings(true);
  std::optional<std::pair<int, int>> previous;
  while (tokenizer.Next()) {
    const pb::io::Tokenizer::Token& t = tokenizer.current();
    if (t.line == line && t.column == column) return previous;
    if (t.line > line || (t.line == line && t.column > column)) return std::nullopt;
    previous = std::make_pair(t.line, t.column);
  }
  const pb::io::Tokenizer::Token& end = tokenizer.current();  // TYPE_END
  if (end.line == line && end.column == column) return previous;
  return std::nullopt;
}

// Throws the ScenarioError of a text-format syntax error.
[[noreturn]] void throwSyntaxError(std::string_view text, const std::string& file,
                                   const FirstErrorCollector& errors) {
  if (!errors.has_error()) throw ScenarioError(file, 0, 0, "", "cannot parse the file");
  std::string message = errors.message();
  if (message.size() >= 5 && message.compare(message.size() - 5, 5, "got: ") == 0) {
    message += "end of file";
  }
  std::string detail;
  appendEscaped(detail, message, kMaxParserMessage, /*quotes=*/false);
  int line = errors.line();
  int column = std::max(errors.column(), 0);
  if (line < 0) throw ScenarioError(file, 0, 0, "", detail);
  if (reportedAfterToken(errors.message())) {
    if (const auto start = previousTokenStart(text, line, column)) {
      std::tie(line, column) = *start;
    }
  }
  throw ScenarioError(file, line + 1, column + 1, "", detail);
}

// ---------------------------------------------------------------------------------------------
// Semantic checks.

class Validator {
 public:
  Validator(Scenario& scenario, const ParseInfoTree& tree, const std::string& file,
            const fs::path& base_dir)
      : s_(scenario), tree_(tree), file_(file), base_dir_(base_dir) {}

  // Runs every check; throws the earliest finding as a ScenarioError.
  void run() {
    checkFinite(s_, root());
    throwFirst();  // later checks compare numbers, so non-finite values stop here
    checkAirspace();
    checkSimulation();
    checkSensors();
    checkRandomization();
    checkPlanning();
    checkObstacles();
    checkAgents();
    checkAdversaryRules();
    checkPhase();
    checkOctomapFile();
    checkOutputs();
    throwFirst();
  }

 private:
  struct Finding {
    Location loc;
    std::string path;
    std::string detail;
  };

  FieldPath root() const { return FieldPath(Scenario::descriptor()); }

  // `path = value: what`
  void fail(const FieldPath& path, const std::string& value, const std::string& what) {
    const std::string p = path.str();
    findings_.push_back({locate(tree_, path), p, p + " = " + value + ": " + what});
  }
  // `path: what` (the field is missing, or the problem is not about one value)
  void complain(const FieldPath& path, const std::string& what) {
    const std::string p = path.str();
    findings_.push_back({locate(tree_, path), p, p + ": " + what});
  }

  void throwFirst() const {
    if (findings_.empty()) return;
    const Finding* first = &findings_.front();
    for (const Finding& f : findings_) {
      if (f.loc.line < first->loc.line ||
          (f.loc.line == first->loc.line && f.loc.column < first->loc.column)) {
        first = &f;
      }
    }
    throw ScenarioError(file_, first->loc.line, first->loc.column, first->path, first->detail);
  }

  // --- generic helpers (reflection) ---

  static std::string defaultMark(const pb::Message& m, const pb::FieldDescriptor* f) {
    return m.GetReflection()->HasField(m, f) ? "" : " (default)";
  }

  template <class Pred>
  void checkDouble(const pb::Message& m, const FieldPath& at, const char* name, Pred ok,
                   const std::string& what) {
    const FieldPath p = at(name);
    const double v = m.GetReflection()->GetDouble(m, p.field());
    if (!ok(v)) fail(p, formatDouble(v) + defaultMark(m, p.field()), what);
  }
  void positive(const pb::Message& m, const FieldPath& at, const char* name) {
    checkDouble(
        m, at, name, [](double v) { return v > 0.0; }, "must be > 0");
  }
  void nonNegative(const pb::Message& m, const FieldPath& at, const char* name) {
    checkDouble(
        m, at, name, [](double v) { return v >= 0.0; }, "must be >= 0");
  }
  void atLeast(const pb::Message& m, const FieldPath& at, const char* name, int min) {
    const FieldPath p = at(name);
    const int v = m.GetReflection()->GetInt32(m, p.field());
    if (v < min) {
      fail(p, std::to_string(v) + defaultMark(m, p.field()), "must be >= " + std::to_string(min));
    }
  }

  // Reports every float/double value that is NaN or infinite, anywhere in `m`.
  void checkFinite(const pb::Message& m, const FieldPath& at) {
    const pb::Reflection* r = m.GetReflection();
    std::vector<const pb::FieldDescriptor*> fields;
    r->ListFields(m, &fields);
    for (const pb::FieldDescriptor* f : fields) {
      const int n = f->is_repeated() ? r->FieldSize(m, f) : 1;
      for (int i = 0; i < n; ++i) {
        const int index = f->is_repeated() ? i : -1;
        double v = 0.0;
        switch (f->cpp_type()) {
          case pb::FieldDescriptor::CPPTYPE_MESSAGE:
            checkFinite(f->is_repeated() ? r->GetRepeatedMessage(m, f, i) : r->GetMessage(m, f),
                        at.child(f, index));
            continue;
          case pb::FieldDescriptor::CPPTYPE_DOUBLE:
            v = f->is_repeated() ? r->GetRepeatedDouble(m, f, i) : r->GetDouble(m, f);
            break;
          case pb::FieldDescriptor::CPPTYPE_FLOAT:
            v = f->is_repeated() ? r->GetRepeatedFloat(m, f, i) : r->GetFloat(m, f);
            break;
          default:
            continue;
        }
        if (!std::isfinite(v)) fail(at.child(f, index), formatDouble(v), "not a finite number");
      }
    }
  }

  // Reports a non-empty, clean id or the reason it is not one; returns true when usable.
  bool checkId(const pb::Message& m, const FieldPath& at, const char* what) {
    const FieldPath p = at("id");
    const pb::Reflection* r = m.GetReflection();
    if (!r->HasField(m, p.field())) {
      complain(p, std::string("missing (every ") + what + " needs a unique id)");
      return false;
    }
    const std::string id = r->GetString(m, p.field());
    if (id.empty()) {
      fail(p, quote(id), "must not be empty");
      return false;
    }
    if (!isCleanUtf8(id)) {
      fail(p, quote(id), "must be valid UTF-8 without control characters");
      return false;
    }
    return true;
  }

  // Checks that a referenced file exists; returns the resolved path.
  std::optional<fs::path> checkFile(const std::string& value, const FieldPath& p,
                                    const char* kind) {
    if (value.empty()) {
      fail(p, quote(value), std::string("empty ") + kind + " path");
      return std::nullopt;
    }
    if (value.find('\0') != std::string::npos) {
      fail(p, quote(value), std::string(kind) + " path contains a NUL byte");
      return std::nullopt;
    }
    const fs::path resolved = resolve(value);
    std::error_code ec;
    const fs::file_status st = fs::status(resolved, ec);
    if (!fs::exists(st)) {
      fail(p, quote(value), std::string(kind) + " not found: " + resolved.string());
      return std::nullopt;
    }
    if (!fs::is_regular_file(st)) {
      fail(p, quote(value), std::string(kind) + " is not a regular file: " + resolved.string());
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
      fail(p, formatPoint(v), "outside the airspace " + formatBox(*airspace_));
      return;
    }
    for (const auto& [index, obstacle] : obstacles_) {
      if (obstacle.contains(v)) {
        fail(p, formatPoint(v),
             "inside obstacle[" + std::to_string(index) + "] " + quote(obstacle.id));
        return;
      }
    }
  }

  // --- the sections ---

  void checkAirspace() {
    const FieldPath at = root()("airspace");
    if (!s_.has_airspace()) {
      complain(at, "missing (the scenario needs airspace { min {...} max {...} })");
      return;
    }
    const Airspace& a = s_.airspace();
    if (!a.has_min()) complain(at("min"), "missing (the airspace's lower corner)");
    if (!a.has_max()) complain(at("max"), "missing (the airspace's upper corner)");
    if (!a.has_min() || !a.has_max()) return;
    const utm::Vec3 lo = toVec3(a.min());
    const utm::Vec3 hi = toVec3(a.max());
    static constexpr const char* kAxes[] = {"x", "y", "z"};
    bool ok = true;
    for (int k = 0; k < 3; ++k) {
      if (lo[k] >= hi[k]) {
        fail(at("max")(kAxes[k]), formatDouble(hi[k]),
             std::string("must be greater than airspace.min.") + kAxes[k] + " = " +
                 formatDouble(lo[k]));
        ok = false;
      }
    }
    if (ok) airspace_ = utm::Aabb{lo, hi};
  }

  void checkSimulation() {
    const FieldPath at = root()("simulation");
    const Simulation& sim = s_.simulation();
    positive(sim, at, "dt_s");
    positive(sim, at, "move_delta_m");
    positive(sim, at, "collision_radius_m");
    atLeast(sim, at, "max_steps", 1);
    positive(sim, at, "evasion_range_m");
    positive(sim, at, "goal_radius_m");
    nonNegative(sim, at, "separation_shaping_m");
    if (airspace_) {
      const double lo = airspace_->lo.z();
      const double hi = airspace_->hi.z();
      checkDouble(
          sim, at, "cruise_altitude_m", [&](double v) { return v >= lo && v <= hi; },
          "outside the airspace's z range [" + formatDouble(lo) + ", " + formatDouble(hi) + "]");
    }
  }

  void checkSensors() {
    const FieldPath at = root()("sensors");
    const Sensors& sensors = s_.sensors();
    positive(sensors, at, "camera_range_m");
    positive(sensors, at, "lidar_range_m");
    nonNegative(sensors, at, "gps_noise_sigma_m");
    positive(sensors, at, "ttc_cap_s");
  }

  void checkRandomization() {
    nonNegative(s_.randomization(), root()("randomization"), "start_jitter_m");
  }

  void checkPlanning() {
    const FieldPath at = root()("planning");
    const Planning& planning = s_.planning();
    positive(planning, at, "clearance_margin_m");
    atLeast(planning, at, "max_evaluations", 1);
    positive(planning, at, "octree_resolution_m");
  }

  void checkObstacles() {
    std::map<std::string, int> first_index;
    for (int i = 0; i < s_.obstacle_size(); ++i) {
      const Obstacle& o = s_.obstacle(i);
      const FieldPath at = root()("obstacle", i);
      if (checkId(o, at, "obstacle")) {
        const auto [it, inserted] = first_index.emplace(o.id(), i);
        if (!inserted) {
          fail(
              at("id"), quote(o.id()),
              "duplicate obstacle id (first used by obstacle[" + std::to_string(it->second) + "])");
        }
      }
      if (checkShape(o, at)) obstacles_.emplace_back(i, toObstacle(o));
    }
  }

  // Returns true when the obstacle's shape is usable for containment tests.
  bool checkShape(const Obstacle& o, const FieldPath& at) {
    switch (o.shape_case()) {
      case Obstacle::SHAPE_NOT_SET:
        complain(at, "shape missing (set box {...} or cylinder {...})");
        return false;
      case Obstacle::kBox: {
        const FieldPath box = at("box");
        const Box& b = o.box();
        if (!b.has_min()) complain(box("min"), "missing (the box's lower corner)");
        if (!b.has_max()) complain(box("max"), "missing (the box's upper corner)");
        if (!b.has_min() || !b.has_max()) return false;
        const utm::Vec3 lo = toVec3(b.min());
        const utm::Vec3 hi = toVec3(b.max());
        static constexpr const char* kAxes[] = {"x", "y", "z"};
        bool ok = true;
        for (int k = 0; k < 3; ++k) {
          if (lo[k] > hi[k]) {
            fail(box("max")(kAxes[k]), formatDouble(hi[k]),
                 "must be >= " + at.str() + ".box.min." + kAxes[k] + " = " + formatDouble(lo[k]));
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
          complain(cyl("base"), "missing (centre of the cylinder's bottom disc)");
          ok = false;
        }
        for (const char* name : {"radius", "height"}) {
          const FieldPath p = cyl(name);
          const pb::Reflection* r = c.GetReflection();
          if (!r->HasField(c, p.field())) {
            complain(p, "missing (must be > 0)");
            ok = false;
          } else if (!(r->GetDouble(c, p.field()) > 0.0)) {
            fail(p, formatDouble(r->GetDouble(c, p.field())), "must be > 0");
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
      complain(agents, "missing (the scenario needs at least one agent, with exactly one HERO)");
      return;
    }
    std::map<std::string, int> first_index;
    int hero = -1;
    for (int i = 0; i < s_.agent_size(); ++i) {
      Agent& a = *s_.mutable_agent(i);
      const FieldPath at = root()("agent", i);
      if (checkId(a, at, "agent")) {
        const auto [it, inserted] = first_index.emplace(a.id(), i);
        if (!inserted) {
          fail(at("id"), quote(a.id()),
               "duplicate agent id (first used by agent[" + std::to_string(it->second) + "])");
        }
      }
      if (!a.has_role()) {
        complain(at("role"), "missing (HERO, FRIEND or ADVERSARY)");
      } else if (a.role() == ROLE_UNSPECIFIED) {
        fail(at("role"), "ROLE_UNSPECIFIED", "must be HERO, FRIEND or ADVERSARY");
      } else if (a.role() == HERO) {
        if (hero >= 0) {
          fail(at("role"), "HERO",
               "a scenario has exactly one HERO (agent[" + std::to_string(hero) +
                   "] is already one)");
        } else {
          hero = i;
        }
      }
      if (!a.has_start()) {
        complain(at("start"), "missing (the agent's start position)");
      } else {
        checkPlacement(a.start(), at("start"));
      }
      if (a.role() == HERO || a.role() == FRIEND) {
        if (!a.has_goal()) {
          complain(at("goal"),
                   std::string("missing (a ") + roleName(a.role()) + " needs a landing point)");
        } else {
          checkPlacement(a.goal(), at("goal"));
        }
      }
      if (a.has_controller()) checkController(a, at("controller"));
      if (a.role() == ADVERSARY) has_adversary_ = true;
    }
    if (hero < 0) {
      complain(agents, "no agent has role HERO (a scenario needs exactly one)");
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
        fail(root()("agent", i)("start"), formatPoint(v),
             formatDouble(d) + " m from the HERO's start agent[" + std::to_string(hero) +
                 "].start, closer than simulation.collision_radius_m = " + formatDouble(radius) +
                 " (the episode would begin in a collision)");
      }
    }
  }

  void checkController(Agent& a, const FieldPath& at) {
    Controller& c = *a.mutable_controller();
    const bool known_role = a.role() == HERO || a.role() == FRIEND || a.role() == ADVERSARY;
    switch (c.kind_case()) {
      case Controller::KIND_NOT_SET:
        complain(at, "empty (set route_follower, pursuit or policy, or omit controller)");
        break;
      case Controller::kRouteFollower:
        if (a.role() == ADVERSARY) {
          complain(at("route_follower"),
                   "only for HERO and FRIEND agents (this agent is ADVERSARY; use pursuit)");
        }
        break;
      case Controller::kPursuit:
        if (known_role && a.role() != ADVERSARY) {
          complain(at("pursuit"), std::string("only for ADVERSARY agents (this agent is ") +
                                      roleName(a.role()) + "; use route_follower)");
        }
        nonNegative(c.pursuit(), at("pursuit"), "lead_time_s");
        break;
      case Controller::kPolicy: {
        const FieldPath p = at("policy")("checkpoint");
        PolicyController& policy = *c.mutable_policy();
        if (!policy.has_checkpoint()) {
          complain(p, "missing (path of the policy checkpoint file)");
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
      fail(at("mode"), "MODE_UNSPECIFIED", "must be UNLIMITED, SINGLE_ATTACK or PERSISTENT");
    }
    atLeast(rules, at, "max_passes", 1);
    positive(rules, at, "pass_radius_m");
    checkDouble(
        rules, at, "reposition_fraction", [](double v) { return v > 0.0 && v < 1.0; },
        "must be inside (0, 1)");
    if (!airspace_) return;
    if (rules.has_target_zone()) {
      const utm::Vec3 v = toVec3(rules.target_zone());
      if (!airspace_->contains(v)) {
        fail(at("target_zone"), formatPoint(v), "outside the airspace " + formatBox(*airspace_));
      }
    } else if (has_adversary_) {
      const utm::Vec3 v(10.0, 10.0, 10.0);  // the schema's documented default
      if (!airspace_->contains(v)) {
        fail(at("target_zone"), formatPoint(v) + " (default)",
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
      fail(at, value,
           "must be PHASE1_GOAL_SEEKING, PHASE2_ADVERSARY, SCENARIO1_SINGLE_ATTACK or "
           "SCENARIO2_PERSISTENT");
      return;
    }
    if (phase == PHASE1_GOAL_SEEKING) return;
    if (!has_adversary_ && s_.agent_size() > 0) {
      fail(at, value, "needs an agent with role ADVERSARY");
    }
    const AdversaryRules::Mode mode = s_.adversary().mode();
    const AdversaryRules::Mode needed = phase == SCENARIO1_SINGLE_ATTACK
                                            ? AdversaryRules::SINGLE_ATTACK
                                        : phase == SCENARIO2_PERSISTENT ? AdversaryRules::PERSISTENT
                                                                        : mode;
    if (mode != needed && mode != AdversaryRules::MODE_UNSPECIFIED) {
      fail(root()("adversary")("mode"),
           AdversaryRules::Mode_Name(mode) + (s_.adversary().has_mode() ? "" : " (default)"),
           "phase " + Phase_Name(phase) + " needs mode " + AdversaryRules::Mode_Name(needed));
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
      fail(at("fcd_output"), quote(""), "empty output path (omit the field for no FCD output)");
    }
    if (out.has_summary_json() && out.summary_json().empty()) {
      fail(at("summary_json"), quote(""), "empty output path (omit the field for no summary)");
    }
    for (const char* name : {"fcd_output", "summary_json"}) {
      const FieldPath p = at(name);
      const std::string& value = out.GetReflection()->GetStringReference(out, p.field(), nullptr);
      if (value.find('\0') != std::string::npos) {
        fail(p, quote(value), "output path contains a NUL byte");
      }
    }
    if (!out.fcd_output().empty() && fs::path(out.fcd_output()).lexically_normal() ==
                                         fs::path(out.summary_json()).lexically_normal()) {
      fail(at("summary_json"), quote(out.summary_json()),
           "same file as outputs.fcd_output (one would overwrite the other)");
    }
  }

  Scenario& s_;
  const ParseInfoTree& tree_;
  const std::string& file_;
  const fs::path& base_dir_;
  std::vector<Finding> findings_;
  std::optional<utm::Aabb> airspace_;                     // set when the airspace is valid
  std::vector<std::pair<int, utm::Obstacle>> obstacles_;  // valid obstacles with their index
  bool has_adversary_ = false;
};

}  // namespace

Scenario parseScenario(std::string_view text, const std::string& display_name,
                       const std::filesystem::path& base_dir) {
  if (text.size() > kMaxScenarioBytes) {
    throw ScenarioError(display_name, 0, 0, "",
                        "file too large (" + std::to_string(text.size()) + " bytes; the limit is " +
                            std::to_string(kMaxScenarioBytes) + ")");
  }
  Scenario scenario;
  pb::TextFormat::Parser parser;
  FirstErrorCollector errors;
  parser.RecordErrorsTo(&errors);
  ParseInfoTree tree;
  parser.WriteLocationsTo(&tree);
  pb::io::ArrayInputStream input(text.data(), static_cast<int>(text.size()));
  if (!parser.Parse(&input, &scenario)) throwSyntaxError(text, display_name, errors);
  Validator(scenario, tree, display_name, base_dir).run();
  return scenario;
}

Scenario loadScenario(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  const fs::file_status st = fs::status(file, ec);
  if (!fs::exists(st)) {
    throw ScenarioError(name, 0, 0, "", "cannot open file: no such file or directory");
  }
  if (fs::is_directory(st)) {
    throw ScenarioError(name, 0, 0, "", "cannot read file: it is a directory");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw ScenarioError(
        name, 0, 0, "",
        std::string("cannot open file: ") + (err != 0 ? std::strerror(err) : "unknown error"));
  }
  std::string text;
  char buf[1 << 16];
  while (in.read(buf, sizeof(buf)) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxScenarioBytes) {
      throw ScenarioError(
          name, 0, 0, "",
          "file too large (more than " + std::to_string(kMaxScenarioBytes) + " bytes)");
    }
  }
  if (in.bad()) throw ScenarioError(name, 0, 0, "", "cannot read file: I/O error");
  return parseScenario(text, name, file.parent_path());
}

}  // namespace utm::scenario
