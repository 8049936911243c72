#include "policy/predictive_shield.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "policy/checkpoint.h"
#include "policy/clairvoyant_planner.h"
#include "policy/policy_controller.h"

namespace utm::policy {

void checkPredictiveShieldParams(const PredictiveShieldParams& params) {
  const auto models =
      static_cast<int>(params.pursuit_leads_s.size() + params.opponent_checkpoints.size());
  if (models < 1 || models > PredictiveShieldParams::kMaxModels) {
    throw std::invalid_argument(fmt::format(
        "predictive shield: {} opponent models ({} pursuit lead times, {} learned), need 1 to {}",
        models, params.pursuit_leads_s.size(), params.opponent_checkpoints.size(),
        PredictiveShieldParams::kMaxModels));
  }
  for (std::size_t k = 0; k < params.opponent_checkpoints.size(); ++k) {
    const std::string origin = fmt::format("predictive shield: opponent model {}", k);
    const Checkpoint ck = parseCheckpoint(params.opponent_checkpoints[k], origin);
    if (ck.role != PolicyRole::kAdversary || ck.isSetNetwork() || ck.shield ||
        ck.predictive_shield) {
      throw std::invalid_argument(origin + " is not an unshielded Adversary MLP policy");
    }
  }
  for (const double lead : params.pursuit_leads_s) {
    if (!(lead >= 0.0 && lead <= 5.0)) {
      throw std::invalid_argument(
          fmt::format("predictive shield: pursuit lead time {} s is outside [0, 5]", lead));
    }
  }
  checkClairvoyantParams({.depth = 1, .macro_steps = params.macro_steps});
  if (!(params.min_fit >= 0.0 && params.min_fit <= 1.0)) {
    throw std::invalid_argument(
        fmt::format("predictive shield: min_fit {} is outside [0, 1]", params.min_fit));
  }
  if (params.fit_window < 1 || params.fit_window > 1000) {
    throw std::invalid_argument(
        fmt::format("predictive shield: fit_window {} is outside [1, 1000]", params.fit_window));
  }
  if (!(params.belief_sharpness >= 0.0 && params.belief_sharpness <= 20.0)) {
    throw std::invalid_argument(fmt::format(
        "predictive shield: belief_sharpness {} is outside [0, 20]", params.belief_sharpness));
  }
}

PredictiveShield::PredictiveShield(const PredictiveShieldParams& params, Controller& policy)
    : params_(params), policy_(policy) {
  checkPredictiveShieldParams(params_);
  for (const double lead : params_.pursuit_leads_s) {
    owned_.push_back(std::make_unique<PursuitInterceptor>(lead));
  }
  for (const std::string& bytes : params_.opponent_checkpoints) {
    owned_.push_back(std::make_unique<PolicyController>(parseCheckpoint(bytes), true));
  }
  for (const auto& c : owned_) models_.push_back(c.get());
  hits_.resize(models_.size());
}

void PredictiveShield::observe(const World& world, const SimState& state) {
  const bool follows =
      has_previous_ && state.step == previous_.step + 1 && previous_.pos.size() == state.pos.size();
  if (!follows) {
    for (auto& h : hits_) h.clear();
  } else {
    Rng unused(0);
    for (int i = 0; i < world.size(); ++i) {
      if (world.agents[i].role != Role::kAdversary || !previous_.flying(i)) continue;
      const int flown = closestAction(world, previous_, i, state.pos[i]);
      for (std::size_t m = 0; m < models_.size(); ++m) {
        hits_[m].push_back(models_[m]->act(world, previous_, i, unused) == flown ? 1 : 0);
        if (static_cast<int>(hits_[m].size()) > params_.fit_window) hits_[m].pop_front();
      }
    }
  }
  previous_ = state;
  has_previous_ = true;
}

int PredictiveShield::act(const World& world, const SimState& state, int self, int own, Rng& rng) {
  if (self != world.hero) return own;
  if (params_.min_fit > 0.0 || params_.belief_sharpness > 0.0) observe(world, state);
  bool threatened = false;
  for (int i = 0; i < world.size(); ++i) {
    threatened = threatened || (world.agents[i].role == Role::kAdversary && state.flying(i));
  }
  if (!threatened) return own;
  std::vector<std::vector<Controller*>> models;
  std::vector<int> hits;  // per planned model
  for (std::size_t m = 0; m < models_.size(); ++m) {
    Controller* opponent = models_[m];
    int h = 0;
    for (const std::uint8_t hit : hits_[m]) h += hit;
    if (h < params_.min_fit * static_cast<double>(hits_[m].size())) continue;
    std::vector<Controller*> model;
    for (const AgentSpec& a : world.agents) {
      model.push_back(a.role == Role::kAdversary ? opponent : &policy_);
    }
    models.push_back(std::move(model));
    hits.push_back(h);
  }
  if (models.empty()) return own;
  std::vector<double> weights;  // empty: the plain mean
  if (params_.belief_sharpness > 0.0) {
    // Relative to the best-fitting model, so the largest weight is 1 and none overflows.
    const int best = *std::max_element(hits.begin(), hits.end());
    for (const int h : hits) weights.push_back(std::exp(params_.belief_sharpness * (h - best)));
  }
  ClairvoyantPlanner planner(std::move(models), {.depth = 1, .macro_steps = params_.macro_steps},
                             std::move(weights));
  const ClairvoyantPlanner::Search search = planner.firstActionValues(world, state, self, rng);
  if (!search.searched) return own;
  int best = search.base_action;
  for (int a = 0; a < kNumActions; ++a) {
    if (search.values[a] > search.values[best]) best = a;
  }
  return best;
}

}  // namespace utm::policy
