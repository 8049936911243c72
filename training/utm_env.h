// The simulator as a PPO environment for one curriculum phase: one learning drone (the Hero in
// phases 1, s1, s2; the Adversary in phase 2), every other drone flown by a frozen policy.
//
//   phase 1   learner Hero; Friend flies a snapshot of the learning Hero policy (refreshed by
//             the caller after each update) — "the Friend flies the same Hero policy".
//   phase 2   learner Adversary; Hero and Friend fly the frozen Phase 1 Hero policy (greedy).
//   s1, s2    learner Hero (fine-tuned from Phase 1); Friend flies the learning-policy snapshot;
//             Adversary flies the frozen Phase 2 Adversary policy (greedy).
// A drone whose policy has not been set falls back to the scripted controller of its role.
// Episodes end (terminated) on goal or collision and are truncated at max_steps.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "policy/actor.h"
#include "policy/scripted_controllers.h"
#include "training/env.h"
#include "training/rewards.h"
#include "utm/sim_state.h"
#include "utm/world.h"

namespace utm::training {

/// EpisodeInfo::outcome codes = static_cast<int>(EpisodeStatus).
class UtmEnv final : public Env {
 public:
  /// `world` must contain a Hero; phases 2, s1, s2 also need an Adversary.
  /// Throws std::invalid_argument otherwise.
  UtmEnv(std::shared_ptr<const World> world, Phase phase, RewardConfig rewards = {});

  int obsDim() const override;
  int numActions() const override;
  void reset(std::uint64_t seed, std::span<float> obs) override;
  StepResult step(int action, std::span<float> obs) override;
  /// outcome = EpisodeStatus; values: steps, min_sep_adversary, min_sep_friend, engaged,
  /// passes, geofence (Hero clamped moves).
  EpisodeInfo episodeInfo() const override;

  /// Frozen Hero policy for the Hero (phase 2) — and for the Friend in phase 2.
  void setHeroPolicy(const policy::Actor& actor);
  /// Policy flying the Friend (phases 1, s1, s2: a snapshot of the learning Hero policy).
  void setFriendPolicy(const policy::Actor& actor);
  /// Frozen Adversary policy (s1, s2).
  void setAdversaryPolicy(const policy::Actor& actor);

  const World& world() const { return *world_; }
  const SimState& state() const { return state_; }
  Phase phase() const { return phase_; }

 private:
  int learner() const;
  int otherAction(int i);
  void observeLearner(std::span<float> obs) const;

  std::shared_ptr<const World> world_;
  Phase phase_;
  RewardConfig rewards_;
  SimState state_;
  std::optional<policy::Actor> hero_policy_;
  std::optional<policy::Actor> friend_policy_;
  std::optional<policy::Actor> adversary_policy_;
  policy::RouteFollower route_follower_;
  policy::PursuitInterceptor pursuit_;
  Rng scripted_rng_{1};
  std::vector<int> actions_;
  std::vector<float> scratch_;
};

}  // namespace utm::training
