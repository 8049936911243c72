#include "training/utm_env.h"

#include <algorithm>
#include <stdexcept>

#include "utm/actions.h"
#include "utm/rng.h"
#include "utm/step.h"

namespace utm::training {

namespace {
constexpr std::uint64_t kOpponentSalt = 0x0990'0e47'0000'0001ull;

// A frozen Hero policy's greedy network flying a Hero or Friend drone (the futures of its
// predictive shield).
class GreedyHero final : public policy::Controller {
 public:
  explicit GreedyHero(FrozenPolicy& policy) : policy_(policy) {}
  int act(const World& world, const SimState& state, int self, Rng& /*rng*/) override {
    obs_.resize(heroObsDim(policy_.layout));
    const int partner = self == world.hero ? world.friend_ : world.hero;
    buildHeroObservation(policy_.layout, world, state, self, world.adversary, partner, obs_);
    return policy_.actor.greedy(obs_);
  }

 private:
  FrozenPolicy& policy_;
  std::vector<float> obs_;
};
}  // namespace

UtmEnv::UtmEnv(std::shared_ptr<const World> world, Phase phase, RewardConfig rewards,
               ObservationLayout layout)
    : world_(std::move(world)), phase_(phase), rewards_(rewards), layout_(layout) {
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
  rewards_.time_observed = layout_ == ObservationLayout::kEgo;
  actions_.assign(world_->size(), 0);
  population_.push_back(Opponent{});
  state_ = resetState(*world_, 1);
}

int UtmEnv::learner() const { return phase_ == Phase::kPhase2 ? world_->adversary : world_->hero; }

int UtmEnv::obsDim() const {
  return phase_ == Phase::kPhase2 ? adversaryObsDim(layout_) : heroObsDim(layout_);
}

int UtmEnv::numActions() const { return kNumActions; }

void UtmEnv::setWorldSampler(WorldSampler sampler) { sampler_ = std::move(sampler); }
void UtmEnv::setHeroPolicy(FrozenPolicy hero) {
  hero_policy_.emplace(std::move(hero));
  hero_shield_.reset();
  hero_flyer_.reset();
  if (hero_policy_->predictive_shield) {
    hero_flyer_ = std::make_unique<GreedyHero>(*hero_policy_);
    hero_shield_ =
        std::make_unique<policy::PredictiveShield>(*hero_policy_->predictive_shield, *hero_flyer_);
  }
}
void UtmEnv::setFriendPolicy(const policy::Actor& actor) { friend_policy_.emplace(actor); }
void UtmEnv::setAdversaryPolicy(FrozenPolicy adversary) {
  setAdversaryPopulation({Opponent{std::move(adversary), 0.5}});
}
void UtmEnv::setAdversaryPopulation(std::vector<Opponent> population) {
  if (population.empty()) throw std::invalid_argument("UtmEnv: empty adversary population");
  population_ = std::move(population);
}
void UtmEnv::setFixedEncounterPopulation(std::vector<std::shared_ptr<const World>> worlds,
                                         std::vector<Opponent> population) {
  if (population.empty()) throw std::invalid_argument("UtmEnv: empty fixed-encounter population");
  fixed_worlds_ = std::move(worlds);
  fixed_population_ = std::move(population);
}

void UtmEnv::observeLearner(std::span<float> obs) const {
  const World& w = *world_;
  if (phase_ == Phase::kPhase2) {
    buildAdversaryObservation(layout_, w, state_, w.adversary, w.adversaryTarget(w.adversary), obs);
  } else {
    buildHeroObservation(layout_, w, state_, w.hero, w.adversary, w.friend_, obs);
  }
}

int UtmEnv::otherAction(int i) {
  const World& w = *world_;
  const Role role = w.agents[i].role;
  if (role == Role::kAdversary) {
    Opponent& o =
        (fixed_episode_ ? fixed_population_ : population_)[static_cast<std::size_t>(opponent_)];
    if (!o.policy)
      return policy::PursuitInterceptor(o.pursuit_lead_s).act(w, state_, i, scripted_rng_);
    scratch_.resize(adversaryObsDim(o.policy->layout));
    buildAdversaryObservation(o.policy->layout, w, state_, i, w.adversaryTarget(i), scratch_);
    return o.policy->actor.greedy(scratch_);
  }
  // Hero (phase 2) or a Friend: the Hero observation from the drone's own point of view.
  const int partner = i == w.hero ? w.friend_ : w.hero;
  if (role == Role::kHero || phase_ == Phase::kPhase2) {
    if (!hero_policy_) return route_follower_.act(w, state_, i, scripted_rng_);
    scratch_.resize(heroObsDim(hero_policy_->layout));
    buildHeroObservation(hero_policy_->layout, w, state_, i, w.adversary, partner, scratch_);
    if (hero_shield_) {
      return hero_shield_->act(w, state_, i, hero_policy_->actor.greedy(scratch_), scripted_rng_);
    }
    if (!hero_policy_->shield) return hero_policy_->actor.greedy(scratch_);
    return policy::shieldedAction(w, state_, i, hero_policy_->actor.logits(scratch_),
                                  *hero_policy_->shield, true, scripted_rng_);
  }
  if (!friend_policy_) return route_follower_.act(w, state_, i, scripted_rng_);
  scratch_.resize(heroObsDim(layout_));
  buildHeroObservation(layout_, w, state_, i, w.adversary, partner, scratch_);
  return friend_policy_->greedy(scratch_);
}

void UtmEnv::reset(std::uint64_t seed, std::span<float> obs) {
  if (sampler_) world_ = sampler_(seed);
  actions_.assign(world_->size(), 0);
  fixed_episode_ =
      std::find(fixed_worlds_.begin(), fixed_worlds_.end(), world_) != fixed_worlds_.end();
  const auto size = static_cast<int>((fixed_episode_ ? fixed_population_ : population_).size());
  const double u = counterUniform(seed ^ kOpponentSalt, 0);
  opponent_ = std::min(size - 1, static_cast<int>(u * static_cast<double>(size)));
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
  const bool timeout = state_.outcome == EpisodeStatus::kTimeout;
  r.terminated = state_.outcome == EpisodeStatus::kGoalReached ||
                 state_.outcome == EpisodeStatus::kCollision || (timeout && rewards_.time_observed);
  r.truncated = timeout && !rewards_.time_observed;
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
  info.values["fixed_encounter"] = fixed_episode_ ? 1.0 : 0.0;
  info.values["opponent"] = opponent_;
  return info;
}

}  // namespace utm::training
