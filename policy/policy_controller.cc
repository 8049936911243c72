#include "policy/policy_controller.h"

#include <fmt/format.h>

#include <stdexcept>

#include "utm/actions.h"
#include "utm/observation_layout.h"

namespace utm::policy {

PolicyController::PolicyController(const Checkpoint& checkpoint, bool greedy)
    : actor_(checkpoint.policy, checkpoint.normalizer),
      role_(checkpoint.role),
      layout_(checkpoint.layout),
      greedy_(greedy),
      shield_(checkpoint.shield) {
  const int want = role_ == PolicyRole::kHero ? heroObsDim(layout_) : adversaryObsDim(layout_);
  if (checkpoint.obsDim() != want || checkpoint.actDim() != kNumActions) {
    throw std::invalid_argument(fmt::format(
        "policy checkpoint has {} inputs and {} actions; a {} policy on the {} layout needs {} "
        "and {}",
        checkpoint.obsDim(), checkpoint.actDim(), role_ == PolicyRole::kHero ? "hero" : "adversary",
        layoutName(layout_), want, kNumActions));
  }
  obs_.resize(want);
  if (checkpoint.predictive_shield) {
    Checkpoint bare = checkpoint;
    bare.predictive_shield.reset();
    base_ = std::make_unique<PolicyController>(bare, true);
    predictive_ = std::make_unique<PredictiveShield>(*checkpoint.predictive_shield, *base_);
  }
}

void PolicyController::observe(const World& world, const SimState& state, int self,
                               std::vector<float>& obs) const {
  if (role_ == PolicyRole::kAdversary) {
    obs.resize(adversaryObsDim(layout_));
    buildAdversaryObservation(layout_, world, state, self, world.adversaryTarget(self), obs);
    return;
  }
  obs.resize(heroObsDim(layout_));
  const int partner = self == world.hero ? world.friend_ : world.hero;
  buildHeroObservation(layout_, world, state, self, world.adversary, partner, obs);
}

int PolicyController::act(const World& world, const SimState& state, int self, Rng& rng) {
  observe(world, state, self, obs_);
  if (shield_)
    return shieldedAction(world, state, self, actor_.logits(obs_), *shield_, greedy_, rng);
  const int own = greedy_ ? actor_.greedy(obs_) : actor_.sample(obs_, rng);
  return predictive_ ? predictive_->act(world, state, self, own, rng) : own;
}

}  // namespace utm::policy
