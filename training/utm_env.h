// The simulator as a PPO environment for one curriculum phase: one learning drone (the Hero in
// phases 1, s1, s2; the Adversary in phase 2), every other drone flown by a frozen policy.
//
//   phase 1   learner Hero; Friend flies a snapshot of the learning Hero policy (refreshed by
//             the caller after each update) — "the Friend flies the same Hero policy".
//   phase 2   learner Adversary; Hero and Friend fly the frozen Hero policy (greedy).
//   s1, s2    learner Hero; Friend flies the learning-policy snapshot; the Adversary flies one
//             opponent of the population per episode (paper: the frozen Phase 2 Adversary).
// A drone whose policy has not been set falls back to the scripted controller of its role.
//
// Encounters. By default every episode is the World given at construction (the paper's stock
// files, start jitter and GPS noise only). With a world sampler (scenarios/encounter_generator)
// each reset draws the episode's World from its seed.
//
// Termination. Goal and collision terminate. The step limit is a terminal state (with the
// phase's timeout penalty) when the learner observes its time to go (the ego layout), and a
// time-limit truncation without penalty (the trainer bootstraps) when it does not (the paper
// layout): an unobserved clock cannot be part of what the value function predicts.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "policy/actor.h"
#include "policy/evasion_shield.h"
#include "policy/predictive_shield.h"
#include "policy/scripted_controllers.h"
#include "training/env.h"
#include "training/rewards.h"
#include "utm/observation_layout.h"
#include "utm/sim_state.h"
#include "utm/world.h"

namespace utm::training {

/// Draws the World of an episode from the episode seed (deterministic).
using WorldSampler = std::function<std::shared_ptr<const World>(std::uint64_t episode_seed)>;

/// A frozen policy, the observation layout it reads and, for a Hero, its worst-case shield
/// (policy/evasion_shield.h; flown greedy).
struct FrozenPolicy {
  policy::Actor actor;
  ObservationLayout layout = ObservationLayout::kPaper;
  std::optional<policy::EvasionShieldParams> shield;
  /// A Hero's predictive shield (policy/predictive_shield.h): flown by the environment as the
  /// checkpoint flies it, the network's greedy action being its own.
  std::optional<policy::PredictiveShieldParams> predictive_shield;
};

/// One opponent of an adversary population.
struct Opponent {
  std::optional<FrozenPolicy> policy;  ///< a trained Adversary; empty = scripted pursuit
  double pursuit_lead_s = 0.5;         ///< scripted pursuit lead time [s], >= 0
};

/// EpisodeInfo::outcome codes = static_cast<int>(EpisodeStatus).
class UtmEnv final : public Env {
 public:
  /// `world` must contain a Hero; phases 2, s1, s2 also need an Adversary. `layout` is what the
  /// learner observes. Throws std::invalid_argument otherwise.
  UtmEnv(std::shared_ptr<const World> world, Phase phase, RewardConfig rewards = {},
         ObservationLayout layout = ObservationLayout::kPaper);

  int obsDim() const override;
  int numActions() const override;
  void reset(std::uint64_t seed, std::span<float> obs) override;
  StepResult step(int action, std::span<float> obs) override;
  /// outcome = EpisodeStatus; values: steps, min_sep_adversary, min_sep_friend, engaged,
  /// passes, geofence (Hero clamped moves), fixed_encounter (1 when the World is one of the
  /// fixed-encounter population's), opponent (index in the episode's population).
  EpisodeInfo episodeInfo() const override;

  /// Per-episode Worlds (generated encounters); each must have the roles of the first one.
  void setWorldSampler(WorldSampler sampler);
  /// Frozen Hero policy for the Hero (phase 2) — and for the Friend in phase 2.
  void setHeroPolicy(FrozenPolicy hero);
  /// Policy flying the Friend (phases 1, s1, s2: a snapshot of the learning Hero policy, in the
  /// learner's layout).
  void setFriendPolicy(const policy::Actor& actor);
  /// Frozen Adversary policy (s1, s2): a population of one.
  void setAdversaryPolicy(FrozenPolicy adversary);
  /// Adversary population (s1, s2): episode k flies opponent floor(u_k * size) with u_k drawn
  /// from the episode seed. Not empty.
  void setAdversaryPopulation(std::vector<Opponent> population);
  /// A second population for the fixed encounters mixed into the episodes (training/
  /// world_mix.h): an episode whose World is one of `worlds` (by identity) draws its opponent
  /// from `population` instead, the same way. Not empty.
  void setFixedEncounterPopulation(std::vector<std::shared_ptr<const World>> worlds,
                                   std::vector<Opponent> population);

  const World& world() const { return *world_; }
  const SimState& state() const { return state_; }
  Phase phase() const { return phase_; }
  ObservationLayout layout() const { return layout_; }

 private:
  int learner() const;
  int otherAction(int i);
  void observeLearner(std::span<float> obs) const;

  std::shared_ptr<const World> world_;
  WorldSampler sampler_;
  Phase phase_;
  RewardConfig rewards_;
  ObservationLayout layout_;
  SimState state_;
  std::optional<FrozenPolicy> hero_policy_;
  /// With a predictive shield on the Hero policy: the greedy network its futures fly, and the
  /// shield.
  std::unique_ptr<policy::Controller> hero_flyer_;
  std::unique_ptr<policy::PredictiveShield> hero_shield_;
  std::optional<policy::Actor> friend_policy_;
  std::vector<Opponent> population_;
  std::vector<std::shared_ptr<const World>> fixed_worlds_;
  std::vector<Opponent> fixed_population_;
  bool fixed_episode_ = false;  ///< this episode draws from fixed_population_
  int opponent_ = -1;
  policy::RouteFollower route_follower_;
  Rng scripted_rng_{1};
  std::vector<int> actions_;
  std::vector<float> scratch_;
};

}  // namespace utm::training
