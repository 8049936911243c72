#include "policy/predictive_shield.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "policy/clairvoyant_planner.h"

namespace utm::policy {

void checkPredictiveShieldParams(const PredictiveShieldParams& params) {
  const auto models = static_cast<int>(params.pursuit_leads_s.size());
  if (models < 1 || models > PredictiveShieldParams::kMaxModels) {
    throw std::invalid_argument(
        fmt::format("predictive shield: {} pursuit lead times, need 1 to {}", models,
                    PredictiveShieldParams::kMaxModels));
  }
  for (const double lead : params.pursuit_leads_s) {
    if (!(lead >= 0.0 && lead <= 5.0)) {
      throw std::invalid_argument(
          fmt::format("predictive shield: pursuit lead time {} s is outside [0, 5]", lead));
    }
  }
  checkClairvoyantParams({.depth = 1, .macro_steps = params.macro_steps});
}

PredictiveShield::PredictiveShield(const PredictiveShieldParams& params, Controller& policy)
    : params_(params), policy_(policy) {
  checkPredictiveShieldParams(params_);
  for (const double lead : params_.pursuit_leads_s) {
    pursuers_.push_back(std::make_unique<PursuitInterceptor>(lead));
  }
}

int PredictiveShield::act(const World& world, const SimState& state, int self, int own, Rng& rng) {
  if (self != world.hero) return own;
  bool threatened = false;
  for (int i = 0; i < world.size(); ++i) {
    threatened = threatened || (world.agents[i].role == Role::kAdversary && state.flying(i));
  }
  if (!threatened) return own;
  std::vector<std::vector<Controller*>> models;
  for (const auto& pursuer : pursuers_) {
    std::vector<Controller*> model;
    for (const AgentSpec& a : world.agents) {
      model.push_back(a.role == Role::kAdversary ? static_cast<Controller*>(pursuer.get())
                                                 : &policy_);
    }
    models.push_back(std::move(model));
  }
  ClairvoyantPlanner planner(std::move(models), {.depth = 1, .macro_steps = params_.macro_steps});
  const ClairvoyantPlanner::Search search = planner.firstActionValues(world, state, self, rng);
  if (!search.searched) return own;
  int best = search.base_action;
  for (int a = 0; a < kNumActions; ++a) {
    if (search.values[a] > search.values[best]) best = a;
  }
  return best;
}

}  // namespace utm::policy
