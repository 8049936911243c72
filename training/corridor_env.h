// Corridor fine-tuning environment (phase "corridor", our extension of the paper's curriculum):
// the Hero learns to separate from corridor traffic, which the three-agent template never
// shows it (a second cooperative drone, head-on, crossing and overtaking traffic, several
// intruders at once).
//
// An episode is one cooperative flight of a generated corridor fleet (scenarios/corridors),
// chosen by the reset seed from a shared pool of prebuilt fleets: the learner. Every drone flies
// as in `utm sweep --controller hero` (policy::FleetController: the intruder selection, the
// template-frame observation, batched decisions), the other cooperative drones on a snapshot of
// the learning policy (setPeerPolicy, refreshed by the trainer after each update, as the Friend
// of phases 1, s1 and s2), non-cooperative drones on their routes, interceptors in scripted
// pursuit. The learner's observation is its own 36-D Hero observation; its action replaces the
// snapshot's decision for it.
//
// Rewards (CorridorRewards, per step): progress_per_m x (decrease of the learner's remaining
// route length) - step_penalty - separation_weight x (1 - d / separation_range) while the
// nearest other drone (formation partner excluded) is closer than separation_range (d [m]);
// + goal when it lands at its goal, + collision (negative) when it crashes (drone or building).
// The episode terminates at landing or crash and is truncated when the learner has flown
// max(200, 3 x its nominal route steps) steps or the fleet run ends.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "policy/actor.h"
#include "policy/fleet_controller.h"
#include "training/env.h"
#include "utm/fleet_step.h"

namespace utm::training {

/// Reward constants of the corridor phase (our choice; the paper has no corridor phase).
struct CorridorRewards {
  double progress_per_m = 1.0;     ///< per metre of remaining route flown [1/m]
  double step_penalty = 0.05;      ///< per step
  double goal = 200.0;             ///< landing at the goal
  double collision = -300.0;       ///< crash (another drone or a building)
  double separation_weight = 2.0;  ///< shaping scale per step
  double separation_range = 10.0;  ///< shaping range [m], > 0
};

/// One learning cooperative drone in corridor traffic. EpisodeInfo::outcome codes are the
/// EpisodeStatus values, so its training log reads like the template phases'.
class CorridorEnv final : public Env {
 public:
  /// `fleets`: non-empty pool, every fleet with at least one cooperative flight (throws
  /// std::invalid_argument otherwise); shared read-only by any number of environments.
  /// `peer`: initial policy of the other cooperative drones (36-D Hero policy).
  CorridorEnv(std::shared_ptr<const std::vector<Fleet>> fleets, const policy::Actor& peer,
              CorridorRewards rewards = {});

  int obsDim() const override;
  int numActions() const override;
  /// Picks the fleet (seed -> pool index) and the learner (a cooperative flight), runs the fleet
  /// until the learner departs, writes its first observation. A learner that crashes at its
  /// own take-off is redrawn (std::runtime_error after 32 draws without one in the air).
  void reset(std::uint64_t seed, std::span<float> obs) override;
  StepResult step(int action, std::span<float> obs) override;
  /// outcome = EpisodeStatus (goal / collision / timeout); values: steps (learner decisions),
  /// min_sep_adversary (closest approach of any other drone, partner excluded [m]), engaged
  /// (1 when one came within separation_range), passes (0), fleet (pool index), flights.
  EpisodeInfo episodeInfo() const override;

  /// Policy of the other cooperative drones from now on.
  void setPeerPolicy(const policy::Actor& actor);

  /// The learner's fleet slot in the current episode (-1 before the first reset).
  int learner() const { return learner_; }
  /// The current episode's fleet run (valid after the first reset).
  const FleetSim& sim() const { return *sim_; }

 private:
  /// sense(), then the learner's nearest non-partner drone (nearest_, min_sep_).
  void measure();
  /// measure() and decide(); returns false when the learner crashed or the run is over.
  bool senseAndDecide();
  double remaining() const;
  void observe(std::span<float> obs) const;

  std::shared_ptr<const std::vector<Fleet>> fleets_;
  policy::Actor peer_;
  CorridorRewards rewards_;
  int fleet_index_ = -1;
  int learner_ = -1;
  std::optional<FleetSim> sim_;
  std::optional<policy::FleetController> controller_;
  std::vector<int> actions_;
  double prev_remaining_ = 0.0;
  double nearest_ = 0.0;  // nearest other drone at the last sense() [m]
  double min_sep_ = 0.0;
  int steps_ = 0;
  int step_limit_ = 0;
  EpisodeStatus outcome_ = EpisodeStatus::kRunning;
};

}  // namespace utm::training
