#include "tools/viewer/replay_conflicts.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

namespace utm::viewer {

const char* eventKindName(ReplayEvent::Kind kind) {
  switch (kind) {
    case ReplayEvent::Kind::kLoss:
      return "los";
    case ReplayEvent::Kind::kNmac:
      return "nmac";
    case ReplayEvent::Kind::kCollision:
      return "collision";
  }
  return "los";
}

namespace {

// Position of drone d in frame f, or nullptr when it is not flying then (frames are sorted).
const Vec3* positionIn(const ReplayFrame& f, int d) {
  const auto it = std::lower_bound(f.drone.begin(), f.drone.end(), d);
  if (it == f.drone.end() || *it != d) return nullptr;
  return &f.pos[static_cast<std::size_t>(it - f.drone.begin())];
}

}  // namespace

std::vector<Vec3> frameVelocities(const Replay& r, int f) {
  const ReplayFrame& now = r.frames[f];
  std::vector<Vec3> v(now.drone.size(), Vec3::Zero());
  for (std::size_t k = 0; k < now.drone.size(); ++k) {
    if (f > 0) {
      const ReplayFrame& prev = r.frames[f - 1];
      if (const Vec3* p = positionIn(prev, now.drone[k]); p != nullptr) {
        v[k] = (now.pos[k] - *p) / (now.time - prev.time);
        continue;
      }
    }
    if (f + 1 < static_cast<int>(r.frames.size())) {
      const ReplayFrame& next = r.frames[f + 1];
      if (const Vec3* p = positionIn(next, now.drone[k]); p != nullptr) {
        v[k] = (*p - now.pos[k]) / (next.time - now.time);
      }
    }
  }
  return v;
}

ReplayConflicts detectReplayConflicts(const Replay& r) {
  ConflictDetector detector(r.zones);
  ReplayConflicts out;
  out.pairs.resize(r.frames.size());
  // Flags of every pair flagged at the previous frame, keyed by drone indices.
  std::map<std::pair<int, int>, std::uint8_t> previous;
  std::map<std::pair<int, int>, std::uint8_t> current;
  double min_distance = std::numeric_limits<double>::infinity();
  for (int f = 0; f < static_cast<int>(r.frames.size()); ++f) {
    const ReplayFrame& frame = r.frames[f];
    const std::vector<Vec3> vel = frameVelocities(r, f);
    current.clear();
    // The frame's pairs: the detector's, with the engine's collisions merged in (as
    // utm::FleetSim's metrics do; every collision is also an NMAC, a LoS and a conflict).
    std::vector<std::pair<std::pair<int, int>, std::uint8_t>> flagged;
    std::map<std::pair<int, int>, Vec3> where;
    for (const PairEncounter& e : detector.Detect(frame.pos, vel, {})) {
      const std::pair<int, int> key(frame.drone[e.i], frame.drone[e.j]);
      if (!r.partner.empty() && r.partner[key.first] == key.second && !e.collision()) continue;
      min_distance = std::min(min_distance, e.distance_m);
      flagged.emplace_back(key, e.flags);
      where[key] = 0.5 * (frame.pos[e.i] + frame.pos[e.j]);
    }
    for (const ReplayContact& c : frame.contacts) {
      const std::pair<int, int> key(c.i, c.j);
      flagged.emplace_back(key, encounter_flag::kConflict | encounter_flag::kLoss |
                                    encounter_flag::kNmac | encounter_flag::kCollision);
      where[key] = c.where;
    }
    for (const auto& [key, flags] : flagged) {
      current[key] |= flags;
    }
    for (const auto& entry : current) {
      const std::pair<int, int>& key = entry.first;
      const std::uint8_t flags = entry.second;
      if ((flags & encounter_flag::kLoss) != 0) {
        out.pairs[f].push_back({key.first, key.second, flags});
      }
      const auto it = previous.find(key);
      const std::uint8_t before = it == previous.end() ? 0 : it->second;
      const std::uint8_t entered = flags & static_cast<std::uint8_t>(~before);
      const Vec3 mid = where[key];
      auto add = [&](ReplayEvent::Kind kind) {
        out.events.push_back({kind, f, frame.time, key.first, key.second, mid});
      };
      if ((entered & encounter_flag::kConflict) != 0) ++out.conflicts;
      if ((entered & encounter_flag::kLoss) != 0) {
        ++out.loss_events;
        add(ReplayEvent::Kind::kLoss);
      }
      if ((entered & encounter_flag::kNmac) != 0) {
        ++out.nmac_events;
        add(ReplayEvent::Kind::kNmac);
      }
      if ((entered & encounter_flag::kCollision) != 0) {
        ++out.collisions;
        add(ReplayEvent::Kind::kCollision);
      }
    }
    std::swap(previous, current);
  }
  if (std::isfinite(min_distance)) out.min_distance_m = min_distance;
  return out;
}

}  // namespace utm::viewer
