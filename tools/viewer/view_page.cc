#include "tools/viewer/view_page.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <system_error>

#include "utm/fcd_writer.h"

namespace utm::viewer {

namespace fs = std::filesystem;

namespace {

double cm(double v) { return std::round(v * 100.0) / 100.0; }

// Times to the microsecond (frame times summed from steps print as 53.900000000000006).
double us(double t) { return std::round(t * 1e6) / 1e6; }

nlohmann::json vec(const Vec3& v) {
  return nlohmann::json::array({cm(v.x()), cm(v.y()), cm(v.z())});
}

// Replaces every `from` in `text` by `to`.
std::string replaceAll(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t pos = 0; (pos = text.find(from, pos)) != std::string::npos; pos += to.size()) {
    text.replace(pos, from.size(), to);
  }
  return text;
}

std::string summaryText(const Replay& r, const ReplayConflicts& c) {
  const double span = r.frames.back().time - r.frames.front().time;
  std::string s =
      fmt::format("{} drones, {:.1f} s\nLoS {}  NMAC {}  collisions {}  conflicts {}",
                  r.drones.size(), span, c.loss_events, c.nmac_events, c.collisions, c.conflicts);
  if (c.min_distance_m >= 0.0)
    s += fmt::format("\nclosest flagged pair {:.2f} m", c.min_distance_m);
  s += fmt::format("\nzones: protected {} m / {} m, NMAC {} m / {} m, collision {} m",
                   r.zones.protected_radius_m, r.zones.protected_half_height_m,
                   r.zones.nmac_radius_m, r.zones.nmac_half_height_m, r.zones.collision_radius_m);
  s += "\nfrom " + r.source;
  return s;
}

}  // namespace

std::optional<fs::path> locateViewerBundle() {
  if (const char* env = std::getenv("UTM_VIEWER_BUNDLE"); env != nullptr && *env != '\0') {
    return fs::exists(env) ? std::optional<fs::path>(env) : std::nullopt;
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path prefix = exe.parent_path().parent_path();
    for (const fs::path& p :
         {prefix / "viewer" / "viewer.js", prefix / "share" / "utm" / "viewer" / "viewer.js"}) {
      if (fs::exists(p, ec)) return p;
    }
  }
#ifdef UTM_VIEWER_BUNDLE_PATH
  if (fs::exists(UTM_VIEWER_BUNDLE_PATH, ec)) return fs::path(UTM_VIEWER_BUNDLE_PATH);
#endif
  return std::nullopt;
}

int autoStride(const Replay& r) {
  std::size_t total = 0;
  for (const ReplayFrame& f : r.frames) total += f.drone.size();
  return static_cast<int>(
      std::max<std::size_t>(1, (total + kMaxPagePositions - 1) / kMaxPagePositions));
}

nlohmann::json replayJson(const Replay& r, const ReplayConflicts& c, int stride) {
  nlohmann::json j;
  j["format"] = "utm-view/1";
  j["title"] = r.title;
  j["source"] = r.source;
  j["summary_text"] = summaryText(r, c);
  j["stride"] = stride;
  j["drones"] = nlohmann::json::array();
  for (const ReplayDrone& d : r.drones) j["drones"].push_back({{"id", d.id}, {"kind", d.kind}});
  nlohmann::json times = nlohmann::json::array();
  nlohmann::json frames = nlohmann::json::array();
  nlohmann::json pairs = nlohmann::json::array();
  nlohmann::json decisions = nlohmann::json::array();
  const bool explained = !r.explain_actions.empty();
  for (std::size_t f = 0; f < r.frames.size(); f += static_cast<std::size_t>(stride)) {
    const ReplayFrame& fr = r.frames[f];
    times.push_back(us(fr.time));
    nlohmann::json pos = nlohmann::json::array();
    for (std::size_t k = 0; k < fr.drone.size(); ++k) {
      pos.push_back(fr.drone[k]);
      pos.push_back(cm(fr.pos[k].x()));
      pos.push_back(cm(fr.pos[k].y()));
      pos.push_back(cm(fr.pos[k].z()));
    }
    frames.push_back(std::move(pos));
    nlohmann::json pf = nlohmann::json::array();
    for (const ReplayPair& p : c.pairs[f]) {
      pf.push_back(p.i);
      pf.push_back(p.j);
      pf.push_back(p.flags);
    }
    pairs.push_back(std::move(pf));
    if (explained) {
      nlohmann::json df = nlohmann::json::array();
      for (const ReplayDecision& d : fr.decisions) {
        df.push_back(d.drone);
        df.push_back(d.action);
        for (std::size_t k = 0; k < 3; ++k) {
          df.push_back(k < d.features.size() ? d.features[k] : -1);
        }
      }
      decisions.push_back(std::move(df));
    }
  }
  j["dt"] = r.frames.size() > 1 ? us((r.frames.back().time - r.frames.front().time) /
                                     static_cast<double>(r.frames.size() - 1) * stride)
                                : 0.1;
  j["times"] = std::move(times);
  j["frames"] = std::move(frames);
  j["pairs"] = std::move(pairs);
  j["explain"] = explained ? nlohmann::json{{"actions", r.explain_actions},
                                            {"features", r.explain_features},
                                            {"frames", std::move(decisions)}}
                           : nlohmann::json(nullptr);
  j["events"] = nlohmann::json::array();
  for (const ReplayEvent& e : c.events) {
    j["events"].push_back({us(e.time), eventKindName(e.kind), e.i, e.j, cm(e.where.x()),
                           cm(e.where.y()), cm(e.where.z())});
  }
  j["counts"] = {{"los", c.loss_events},
                 {"nmac", c.nmac_events},
                 {"collisions", c.collisions},
                 {"conflicts", c.conflicts}};
  j["zones"] = {{"collision_radius", r.zones.collision_radius_m},
                {"nmac_radius", r.zones.nmac_radius_m},
                {"nmac_half_height", r.zones.nmac_half_height_m},
                {"protected_radius", r.zones.protected_radius_m},
                {"protected_half_height", r.zones.protected_half_height_m}};
  j["airspace"] = r.airspace
                      ? nlohmann::json{{"lo", vec(r.airspace->lo)}, {"hi", vec(r.airspace->hi)}}
                      : nlohmann::json(nullptr);
  j["obstacles"] = nlohmann::json::array();
  for (const Obstacle& o : r.obstacles) {
    if (o.shape == Obstacle::Shape::kBox) {
      j["obstacles"].push_back({{"box", {vec(o.box.lo), vec(o.box.hi)}}});
    } else {
      j["obstacles"].push_back(
          {{"cylinder", {cm(o.base.x()), cm(o.base.y()), cm(o.base.z()), o.radius, o.height}}});
    }
  }
  if (r.tube) {
    nlohmann::json line = nlohmann::json::array();
    for (const Vec2& p : r.tube->centreline()) line.push_back({cm(p.x()), cm(p.y())});
    j["tube"] = {{"centreline", line},
                 {"half_width", r.tube->halfWidth()},
                 {"floor", r.tube->floor()},
                 {"ceiling", r.tube->ceiling()}};
  } else {
    j["tube"] = nullptr;
  }
  return j;
}

std::string viewerPage(const Replay& r, const ReplayConflicts& c, const std::string& bundle,
                       int stride) {
  // "</" cannot end the script elements early: JSON may write "<\/" for it, JavaScript too
  // (the bundle has it only inside strings, regular expressions and comments).
  const std::string data = replaceAll(
      replayJson(r, c, stride).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), "</",
      "<\\/");
  const std::string script = replaceAll(bundle, "</script", "<\\/script");
  return fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
      "<title>{} - utm view</title>\n</head>\n<body>\n"
      "<pre id=\"utm-status\" hidden></pre>\n"
      "<script type=\"application/json\" id=\"utm-data\">{}</script>\n"
      "<script>\n{}\n</script>\n</body>\n</html>\n",
      xmlEscape(r.title), data, script);
}

}  // namespace utm::viewer
