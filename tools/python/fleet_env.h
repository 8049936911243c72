// A corridor fleet as a multi-agent environment for Python (utmsim.FleetEnv, docs/python.md):
// every cooperative drone is an agent that takes its six-move action from the caller; the
// non-cooperative drones fly their routes and the interceptors chase (scripted pursuit, or an
// Adversary policy), as policy::FleetController flies them. The stepping is the fleet phase's
// (training/fleet_ppo.cc): FleetSim sense / advance, the multi-intruder observation
// (utm/intruder_observation.h, the set-network fleet policy's input) and the fleet rewards
// (training/fleet_rewards.h).
//
// Agents are indexed 0..numAgents()-1 in slot order of the cooperative drones of the current
// fleet. Seeding: episode k after reset(seed) flies the fleet of seed + k (so episode k is seed
// index k of `utm sweep` at the corridor's own demand) with run seed deriveSeed(seed + k, 0), as
// `utm serve CORRIDOR` for k = 0; reset() without a seed starts the next episode.
//
// Between steps in which no cooperative drone flies but more will depart (gaps in the
// departures), the fleet advances on its own, so after reset() and step() either an agent flies
// or the run is over (done()).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "policy/actor.h"
#include "policy/collision_guard.h"
#include "policy/fleet_controller.h"
#include "training/fleet_rewards.h"
#include "utm/fleet_step.h"
#include "utm/intruder_observation.h"
#include "utm/spatial_grid.h"

namespace utm::python {

/// Builds the fleet of a fleet seed (deterministic).
using FleetFactory = std::function<Fleet(std::uint64_t fleet_seed)>;

/// How the environment flies and observes.
struct FleetEnvOptions {
  int max_intruders = 8;  ///< K of the observation, in [1, 64] (the shipped fleet policy: 8)
  /// Adversary checkpoint flying the interceptors (batched, as `utm sweep`); empty: scripted
  /// pursuit (the library default).
  std::string interceptor_policy;
  training::FleetRewards rewards;  ///< the fleet phase's constants
};

class FleetEnv {
 public:
  /// `factory` builds each episode's fleet; `base_seed` is the first fleet seed. Throws
  /// std::invalid_argument for bad options or a missing / wrong interceptor checkpoint.
  FleetEnv(FleetFactory factory, std::uint64_t base_seed, FleetEnvOptions options);

  /// Corridor scenario file `path`; first fleet seed `seed`, default the file's `seed`. Throws
  /// scenario::ScenarioError (file:line:col) for a bad file.
  static std::unique_ptr<FleetEnv> fromCorridor(const std::string& path,
                                                std::optional<std::uint64_t> seed,
                                                FleetEnvOptions options);

  /// Starts the next episode (a new base seed when given): builds its fleet and advances it
  /// until a cooperative drone flies or the run is over. Throws what the factory throws (a
  /// corridor: scenario::ScenarioError when a route cannot be planned).
  void reset(std::optional<std::uint64_t> seed);
  /// One step: actions[a] in [0, 6) for every flying agent a (entries of the others are
  /// ignored; size numAgents()); writes every agent's reward (0 for agents not flying at the
  /// start of the step). Throws std::logic_error before reset() or when the run is over,
  /// std::invalid_argument for a flying agent's action outside [0, 6) or a wrong size.
  void step(std::span<const int> actions, std::span<float> rewards);
  /// Writes the observations of `agents` (agent indices) as rows of `out` (agents.size() x
  /// obsDim(), row-major); rows of agents not flying are zero. Throws std::out_of_range for an
  /// index outside [0, numAgents()), std::invalid_argument for a wrong size of `out`.
  void observe(std::span<const int> agents, std::span<float> out);

  /// The moves the fleet controller's collision guard (policy/collision_guard.h) allows each of
  /// `agents` in the current state, as CollisionGuard::allowedMoves bits (bit a = action a);
  /// CollisionGuard::kAllMoves for agents not flying. `utm sweep --controller fleet` flies the
  /// policy's best allowed move. Throws as observe() (out.size() must be agents.size()).
  void allowedMoves(std::span<const int> agents, std::span<std::uint8_t> out);

  /// Observation size: 25 + 17 x maxIntruders() floats.
  int obsDim() const { return params_.dim(); }
  int maxIntruders() const { return params_.max_intruders; }
  /// Cooperative drones of the current fleet (0 before reset()).
  int numAgents() const { return static_cast<int>(slots_.size()); }
  /// The drone id of agent a (FCD vehicle id).
  const std::string& name(int a) const;
  /// Status of agent a's drone (flying, landed, crashed, scheduled). After reset().
  AgentStatus status(int a) const { return sim_->state().status[slots_[a]]; }
  /// The run is over (the fleet's step limit, or every flight departed and none flies). After
  /// reset().
  bool done() const { return sim_->done(); }

  /// Feature names, units and bounds of the observation (fleet world of the current episode).
  std::vector<Feature> features() const;
  /// The current episode's fleet and its run (after reset()).
  const Fleet& fleet() const { return *fleet_; }
  const FleetSim& sim() const { return *sim_; }
  /// Fleet seed of the current episode (base seed + episode()).
  std::uint64_t fleetSeed() const { return fleet_seed_; }
  /// Episode index since the last seeding (0 after reset(seed)).
  int episode() const { return episode_; }

 private:
  /// The fleet slot of agent `agent`; throws std::out_of_range outside [0, numAgents()).
  int slotOf(int agent) const;
  /// Advances with no agent flying until one flies or the run is over; finish() at the end.
  void skipIdle();
  void advanceOthers();

  FleetFactory factory_;
  FleetEnvOptions options_;
  IntruderObservationParams params_;
  std::unique_ptr<policy::Actor> adversary_;  // interceptor policy prototype
  std::uint64_t base_seed_ = 0;
  std::uint64_t fleet_seed_ = 0;
  int episode_ = -1;
  // Per episode; the sim, controller and tracker refer to *fleet_.
  std::unique_ptr<Fleet> fleet_;
  std::optional<FleetSim> sim_;
  std::optional<policy::FleetController> others_;
  std::optional<training::FleetRewardTracker> tracker_;
  std::vector<int> slots_;  // agent -> slot
  std::vector<std::uint8_t> cooperative_;
  std::vector<int> actions_;
  std::vector<float> slot_rewards_;
  SpatialGrid grid_;
  IntruderScratch scratch_;
  std::optional<policy::CollisionGuard> guard_;  // of the current fleet
  std::vector<std::int32_t> guard_scratch_;
};

}  // namespace utm::python
