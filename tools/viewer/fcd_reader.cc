#include "tools/viewer/fcd_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <unordered_map>
#include <utility>
#include <vector>

namespace utm::viewer {

namespace {

std::string where(const std::string& file, int line, int column) {
  if (line <= 0) return file;
  return fmt::format("{}:{}:{}", file, line, column);
}

/// One attribute of a tag: its name, its (unescaped) value and the value's offset.
struct Attribute {
  std::string_view name;
  std::string value;
  std::size_t offset = 0;
};

class Parser {
 public:
  Parser(std::string_view text, const std::string& name) : text_(text), name_(name) {}

  Replay parse() {
    std::size_t pos = 0;
    bool root = false;
    bool in_step = false;
    while ((pos = text_.find('<', pos)) != std::string_view::npos) {
      const std::size_t start = pos;
      if (text_.substr(pos, 4) == "<!--") {
        const std::size_t end = text_.find("-->", pos + 4);
        if (end == std::string_view::npos) fail(start, "unterminated comment");
        pos = end + 3;
        continue;
      }
      if (text_.substr(pos, 2) == "<?" || text_.substr(pos, 2) == "<!") {
        const std::size_t end = text_.find('>', pos);
        if (end == std::string_view::npos) fail(start, "unterminated declaration");
        pos = end + 1;
        continue;
      }
      std::size_t end = 0;
      const std::string_view tag = tagName(pos + 1);
      std::vector<Attribute> attrs = attributes(pos + 1 + tag.size(), end);
      pos = end;
      if (tag == "fcd-export") {
        root = true;
      } else if (tag == "timestep") {
        if (!root) fail(start, "<timestep> outside <fcd-export>: not an FCD file");
        beginStep(start, attrs);
        in_step = true;
      } else if (tag == "/timestep") {
        in_step = false;
      } else if (tag == "vehicle") {
        if (!in_step) fail(start, "<vehicle> outside a <timestep>");
        vehicle(start, attrs);
      }
    }
    if (!root) fail(0, "not an FCD file: no <fcd-export> element");
    if (replay_.frames.empty()) throw ViewInputError(name_, 0, 0, "the FCD file has no <timestep>");
    return std::move(replay_);
  }

 private:
  [[noreturn]] void fail(std::size_t offset, const std::string& detail) const {
    const std::string_view before = text_.substr(0, offset);
    const int line = 1 + static_cast<int>(std::count(before.begin(), before.end(), '\n'));
    const std::size_t nl = before.rfind('\n');
    const int column =
        1 + static_cast<int>(nl == std::string_view::npos ? offset : offset - nl - 1);
    throw ViewInputError(name_, line, column, detail);
  }

  std::string_view tagName(std::size_t pos) const {
    std::size_t end = pos;
    while (end < text_.size() && text_[end] != '>' && text_[end] != '/' &&
           std::isspace(static_cast<unsigned char>(text_[end])) == 0) {
      ++end;
    }
    if (end == pos && end < text_.size() && text_[end] == '/') {
      ++end;  // closing tag: keep the slash in the name
      while (end < text_.size() && text_[end] != '>' &&
             std::isspace(static_cast<unsigned char>(text_[end])) == 0) {
        ++end;
      }
    }
    return text_.substr(pos, end - pos);
  }

  // Reads the attributes from `pos` to the closing '>' of the tag; `end` is set past it.
  std::vector<Attribute> attributes(std::size_t pos, std::size_t& end) const {
    std::vector<Attribute> out;
    const std::size_t tag_start = text_.rfind('<', pos);
    while (true) {
      while (pos < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos])) != 0) ++pos;
      if (pos >= text_.size()) fail(tag_start, "unterminated tag");
      if (text_[pos] == '>') {
        end = pos + 1;
        return out;
      }
      if (text_[pos] == '/' && pos + 1 < text_.size() && text_[pos + 1] == '>') {
        end = pos + 2;
        return out;
      }
      const std::size_t name_start = pos;
      while (pos < text_.size() && text_[pos] != '=' && text_[pos] != '>' &&
             std::isspace(static_cast<unsigned char>(text_[pos])) == 0) {
        ++pos;
      }
      if (pos >= text_.size() || text_[pos] != '=') {
        fail(name_start, "malformed attribute (expected name=\"value\")");
      }
      Attribute a;
      a.name = text_.substr(name_start, pos - name_start);
      ++pos;
      if (pos >= text_.size() || (text_[pos] != '"' && text_[pos] != '\'')) {
        fail(pos, fmt::format("attribute '{}': expected a quoted value", a.name));
      }
      const char quote = text_[pos];
      const std::size_t close = text_.find(quote, pos + 1);
      if (close == std::string_view::npos) {
        fail(pos, fmt::format("attribute '{}': unterminated value", a.name));
      }
      a.offset = pos + 1;
      a.value = unescape(text_.substr(pos + 1, close - pos - 1));
      out.push_back(std::move(a));
      pos = close + 1;
    }
  }

  static std::string unescape(std::string_view v) {
    static const std::pair<std::string_view, char> kEntities[] = {
        {"&amp;", '&'}, {"&quot;", '"'}, {"&apos;", '\''}, {"&lt;", '<'}, {"&gt;", '>'}};
    std::string out;
    out.reserve(v.size());
    for (std::size_t k = 0; k < v.size();) {
      bool replaced = false;
      if (v[k] == '&') {
        for (const auto& [entity, c] : kEntities) {
          if (v.substr(k, entity.size()) == entity) {
            out += c;
            k += entity.size();
            replaced = true;
            break;
          }
        }
      }
      if (!replaced) out += v[k++];
    }
    return out;
  }

  static const Attribute* find(const std::vector<Attribute>& attrs, std::string_view name) {
    for (const Attribute& a : attrs) {
      if (a.name == name) return &a;
    }
    return nullptr;
  }

  double number(const Attribute& a) const {
    double v = 0.0;
    const char* first = a.value.data();
    const char* last = first + a.value.size();
    const auto [ptr, ec] = std::from_chars(first, last, v);
    if (ec != std::errc() || ptr != last || !std::isfinite(v)) {
      fail(a.offset, fmt::format("{}=\"{}\": not a finite number", a.name, a.value));
    }
    return v;
  }

  double required(const std::vector<Attribute>& attrs, std::string_view name,
                  std::size_t tag) const {
    const Attribute* a = find(attrs, name);
    if (a == nullptr) fail(tag, fmt::format("<vehicle> without the '{}' attribute", name));
    return number(*a);
  }

  void beginStep(std::size_t tag, const std::vector<Attribute>& attrs) {
    const Attribute* t = find(attrs, "time");
    if (t == nullptr) fail(tag, "<timestep> without the 'time' attribute");
    const double time = number(*t);
    if (!replay_.frames.empty() && !(time > replay_.frames.back().time)) {
      fail(t->offset, fmt::format("timestep time {} does not increase (previous {})", t->value,
                                  replay_.frames.back().time));
    }
    if (replay_.frames.size() >= kMaxFcdTimesteps) {
      fail(tag, fmt::format("more than {} timesteps", kMaxFcdTimesteps));
    }
    replay_.frames.emplace_back();
    replay_.frames.back().time = time;
  }

  int internDrone(std::size_t tag, const std::string& id, const std::string& kind) {
    const auto it = ids_.find(id);
    if (it != ids_.end()) return it->second;
    if (replay_.drones.size() >= kMaxFcdVehicles) {
      fail(tag, fmt::format("more than {} vehicles", kMaxFcdVehicles));
    }
    const int index = static_cast<int>(replay_.drones.size());
    replay_.drones.push_back({id, kind});
    ids_.emplace(id, index);
    return index;
  }

  static int intern(std::vector<std::string>& names, std::map<std::string, int>& index,
                    const std::string& name) {
    const auto it = index.find(name);
    if (it != index.end()) return it->second;
    names.push_back(name);
    return index.emplace(name, static_cast<int>(names.size()) - 1).first->second;
  }

  void vehicle(std::size_t tag, const std::vector<Attribute>& attrs) {
    const Attribute* id = find(attrs, "id");
    if (id == nullptr || id->value.empty()) fail(tag, "<vehicle> without an 'id'");
    const Vec3 p(required(attrs, "x", tag), required(attrs, "y", tag),
                 find(attrs, "z") != nullptr ? number(*find(attrs, "z")) : 0.0);
    const Attribute* type = find(attrs, "type");
    const int d = internDrone(tag, id->value, type != nullptr ? type->value : "unknown");
    ReplayFrame& f = replay_.frames.back();
    const std::size_t frame = replay_.frames.size();
    if (seen_in_.size() <= static_cast<std::size_t>(d)) seen_in_.resize(d + 1, 0);
    if (seen_in_[d] == frame) {
      fail(id->offset, fmt::format("vehicle '{}' twice in one timestep", id->value));
    }
    seen_in_[d] = frame;
    f.drone.push_back(d);
    f.pos.push_back(p);
    if (const Attribute* action = find(attrs, "xai_action"); action != nullptr) {
      ReplayDecision dec;
      dec.drone = d;
      dec.action = intern(replay_.explain_actions, action_index_, action->value);
      for (const char* key : {"xai_top1", "xai_top2", "xai_top3"}) {
        if (const Attribute* top = find(attrs, key); top != nullptr) {
          dec.features.push_back(intern(replay_.explain_features, feature_index_, top->value));
        }
      }
      f.decisions.push_back(std::move(dec));
    }
  }

  std::string_view text_;
  const std::string& name_;
  Replay replay_;
  std::unordered_map<std::string, int> ids_;
  std::vector<std::size_t> seen_in_;  // per drone: 1 + index of the last frame it was in
  std::map<std::string, int> action_index_;
  std::map<std::string, int> feature_index_;
};

/// Sorts each frame's drones ascending (positions and order of first appearance kept aligned).
void sortFrames(Replay& r) {
  for (ReplayFrame& f : r.frames) {
    if (std::is_sorted(f.drone.begin(), f.drone.end())) continue;
    std::vector<std::size_t> order(f.drone.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return f.drone[a] < f.drone[b]; });
    std::vector<int> drone;
    std::vector<Vec3> pos;
    for (const std::size_t k : order) {
      drone.push_back(f.drone[k]);
      pos.push_back(f.pos[k]);
    }
    f.drone = std::move(drone);
    f.pos = std::move(pos);
  }
}

}  // namespace

ViewInputError::ViewInputError(const std::string& file, int line, int column,
                               const std::string& detail)
    : std::runtime_error(fmt::format("{}: error: {}", where(file, line, column), detail)) {}

Replay parseFcd(std::string_view text, const std::string& display_name) {
  Replay r = Parser(text, display_name).parse();
  sortFrames(r);
  r.title = std::filesystem::path(display_name).filename().string();
  r.source = display_name;
  return r;
}

Replay readFcd(const std::string& path) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) throw ViewInputError(path, 0, 0, "no such file");
  if (!std::filesystem::is_regular_file(st)) {
    throw ViewInputError(path, 0, 0, "not a regular file (an FCD file or a sweep folder)");
  }
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec || size > kMaxFcdBytes) {
    throw ViewInputError(
        path, 0, 0, fmt::format("larger than the {} MiB the viewer reads", kMaxFcdBytes >> 20));
  }
  std::ifstream in(path, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) throw ViewInputError(path, 0, 0, "cannot read the file");
  return parseFcd(text, path);
}

}  // namespace utm::viewer
