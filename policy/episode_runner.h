// Runs whole episodes of a World with one controller per drone.
#pragma once

#include <cstdint>
#include <functional>
#include <span>

#include "policy/controller.h"
#include "utm/sim_state.h"
#include "utm/world.h"

namespace utm::policy {

/// What one episode did (Hero-centred, like the paper's tables).
struct EpisodeSummary {
  EpisodeStatus outcome = EpisodeStatus::kRunning;
  CollisionKind collision = CollisionKind::kNone;
  int steps = 0;                 ///< steps until the episode ended
  double min_sep_adversary = 0;  ///< closest Hero-Adversary distance [m] (inf: no adversary)
  double min_sep_friend = 0;     ///< closest Hero-Friend distance [m] (inf: no friend)
  int geofence_hits = 0;         ///< clamped moves over all drones
  int hero_geofence_hits = 0;    ///< clamped moves of the Hero
  int passes = 0;                ///< adversary passes completed (all adversaries)
  bool engaged = false;          ///< the adversary came within the evasion range
  double hero_flown = 0;         ///< Hero path length [m]
};

/// Called after reset (step 0) and after every step with the current state.
using StepCallback = std::function<void(const SimState&)>;

/// Runs one episode from resetState(world, seed) until it ends. `controllers[i]` drives drone i
/// (must be non-null for every drone). Controller randomness uses its own stream derived from
/// `seed`, so it never shifts the simulation's GPS noise.
EpisodeSummary runEpisode(const World& world, std::span<Controller* const> controllers,
                          std::uint64_t seed, const StepCallback& on_step = {});

/// Seed of the controllers' own random stream in the episode of `seed` (what runEpisode uses,
/// for callers that step an episode themselves).
std::uint64_t controllerSeed(std::uint64_t seed);

/// The summary of the episode in `state` so far (runEpisode's result once it has ended).
EpisodeSummary summarizeEpisode(const World& world, const SimState& state);

}  // namespace utm::policy
