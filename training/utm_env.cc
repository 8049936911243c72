#include "training/utm_env.h"

#include <stdexcept>

#include "utm/actions.h"
#include "utm/feature_schema.h"
#include "utm/observation.h"
#include "utm/step.h"

namespace utm::training {

UtmEnv::UtmEnv(std::shared_ptr<const World> world, Phase phase, RewardConfig rewards)
    : world_(std::move(world)), phase_(phase), rewards_(rewards) {
  if (!world_ || world_->hero < 0) {
    throw std::invalid_argument("training environment needs a scenario with a HERO agent");
  }
  if (phase_ == Phase::kCorridor) {
    throw std::invalid_argument("UtmEnv: the corridor phase trains in CorridorEnv");
  }
  if (phase_ != Phase::kPhase1 && world_->adversary < 0) {
    throw std::invalid_argument(std::string("phase ") + phaseName(phase_) +
                                " needs a scenario with an ADVERSARY agent");
  }
  actions_.assign(world_->size(), 0);
  scratch_.assign(kHeroObsDim, 0.0f);
  state_ = resetState(*world_, 1);
}

int UtmEnv::learner() const { return phase_ == Phase::kPhase2 ? world_->adversary : world_->hero; }

int UtmEnv::obsDim() const { return phase_ == Phase::kPhase2 ? kAdversaryObsDim : kHeroObsDim; }

int UtmEnv::numActions() const { return kNumActions; }

void UtmEnv::setHeroPolicy(const policy::Actor& actor) { hero_policy_.emplace(actor); }
void UtmEnv::setFriendPolicy(const policy::Actor& actor) { friend_policy_.emplace(actor); }
void UtmEnv::setAdversaryPolicy(const policy::Actor& actor) { adversary_policy_.emplace(actor); }

void UtmEnv::observeLearner(std::span<float> obs) const {
  const World& w = *world_;
  if (phase_ == Phase::kPhase2) {
    buildAdversaryObservation(w, state_, w.adversary, w.adversaryTarget(w.adversary), obs);
  } else {
    buildHeroObservation(w, state_, w.hero, w.adversary, w.friend_, obs);
  }
}

int UtmEnv::otherAction(int i) {
  const World& w = *world_;
  const Role role = w.agents[i].role;
  if (role == Role::kAdversary) {
    if (!adversary_policy_) return pursuit_.act(w, state_, i, scripted_rng_);
    scratch_.resize(kAdversaryObsDim);
    buildAdversaryObservation(w, state_, i, w.adversaryTarget(i), scratch_);
    return adversary_policy_->greedy(scratch_);
  }
  // Hero (phase 2) or a Friend: the Hero observation from the drone's own point of view.
  std::optional<policy::Actor>& actor =
      (role == Role::kHero || phase_ == Phase::kPhase2) ? hero_policy_ : friend_policy_;
  if (!actor) return route_follower_.act(w, state_, i, scripted_rng_);
  const int partner = i == w.hero ? w.friend_ : w.hero;
  scratch_.resize(kHeroObsDim);
  buildHeroObservation(w, state_, i, w.adversary, partner, scratch_);
  return actor->greedy(scratch_);
}

void UtmEnv::reset(std::uint64_t seed, std::span<float> obs) {
  state_ = resetState(*world_, seed);
  observeLearner(obs);
}

StepResult UtmEnv::step(int action, std::span<float> obs) {
  const World& w = *world_;
  const int me = learner();
  const RewardMemo before = rewardMemo(w, state_);
  for (int i = 0; i < w.size(); ++i) {
    if (!state_.flying(i)) continue;
    actions_[i] = i == me ? action : otherAction(i);
  }
  utm::step(w, state_, actions_);
  StepResult r;
  r.reward = static_cast<float>(stepReward(phase_, rewards_, w, before, state_));
  r.terminated =
      state_.outcome == EpisodeStatus::kGoalReached || state_.outcome == EpisodeStatus::kCollision;
  r.truncated = state_.outcome == EpisodeStatus::kTimeout;
  observeLearner(obs);
  return r;
}

EpisodeInfo UtmEnv::episodeInfo() const {
  EpisodeInfo info;
  info.outcome = static_cast<int>(state_.outcome);
  info.values["steps"] = state_.step;
  info.values["min_sep_adversary"] = state_.min_sep_adversary;
  info.values["min_sep_friend"] = state_.min_sep_friend;
  info.values["engaged"] = state_.engaged ? 1.0 : 0.0;
  int passes = 0;
  for (int p : state_.passes) passes += p;
  info.values["passes"] = passes;
  info.values["geofence"] = state_.geofence_hits[world_->hero];
  return info;
}

}  // namespace utm::training
