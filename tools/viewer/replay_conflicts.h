// The separation events of a replayed run, from its trajectories alone, with the project's
// conflict definitions (utm/conflict_detector.h, docs/conflicts-and-metrics.md): per frame the
// pairs in loss of separation (or worse), and every entry of a pair into LoS, NMAC or collision
// (an event, counted as utm::SeparationMetrics counts them). Velocities, which FCD does not
// carry in 3-D, are finite differences of consecutive frames.
#pragma once

#include <cstdint>
#include <vector>

#include "tools/viewer/replay.h"

namespace utm::viewer {

/// One entry of a pair into a state.
struct ReplayEvent {
  enum class Kind : std::uint8_t { kLoss, kNmac, kCollision };
  Kind kind = Kind::kLoss;
  int frame = 0;      ///< index into Replay::frames
  double time = 0.0;  ///< Replay::frames[frame].time [s]
  int i = 0;          ///< drone indices (Replay::drones), i < j
  int j = 0;
  Vec3 where = Vec3::Zero();  ///< midpoint of the two drones [m]
};

/// A pair at a frame with its encounter_flag bits (kLoss at least).
struct ReplayPair {
  int i = 0;
  int j = 0;
  std::uint8_t flags = 0;
};

struct ReplayConflicts {
  std::vector<std::vector<ReplayPair>> pairs;  ///< per frame, sorted by (i, j)
  std::vector<ReplayEvent> events;             ///< by frame, then (i, j), then kind
  int loss_events = 0;
  int nmac_events = 0;
  int collisions = 0;
  int conflicts = 0;             ///< entries into conflict (predicted LoS within the look-ahead)
  double min_distance_m = -1.0;  ///< smallest 3-D distance of any flagged pair [m]; -1: none
};

/// Velocity [m/s] of each drone of frame f: (p_f - p_{f-1}) / (t_f - t_{f-1}) when the drone is
/// in frame f - 1, else the forward difference to frame f + 1, else zero. Aligned with
/// r.frames[f].drone.
std::vector<Vec3> frameVelocities(const Replay& r, int f);

/// Runs the conflict detector with r.zones on every frame (pairs of formation partners,
/// r.partner, only when they collide). Throws std::invalid_argument when
/// r.zones is invalid (ConflictParams::Validate).
ReplayConflicts detectReplayConflicts(const Replay& r);

/// "los", "nmac" or "collision".
const char* eventKindName(ReplayEvent::Kind kind);

}  // namespace utm::viewer
