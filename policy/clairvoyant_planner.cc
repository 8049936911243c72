#include "policy/clairvoyant_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "utm/actions.h"
#include "utm/step.h"

namespace utm::policy {
namespace {

constexpr double kGoalValue = 1e6;
constexpr double kTimeoutValue = 0.0;
constexpr double kCollisionValue = -1e6;

void checkRange(const char* name, int value, int lo, int hi) {
  if (value < lo || value > hi) {
    throw std::invalid_argument("clairvoyant planner: " + std::string(name) + " " +
                                std::to_string(value) + " is outside [" + std::to_string(lo) +
                                ", " + std::to_string(hi) + "]");
  }
}

}  // namespace

void checkClairvoyantParams(const ClairvoyantParams& p) {
  checkRange("depth", p.depth, 1, 3);
  checkRange("macro_steps", p.macro_steps, 1, 50);
}

ClairvoyantPlanner::ClairvoyantPlanner(std::vector<Controller*> controllers,
                                       const ClairvoyantParams& params)
    : ClairvoyantPlanner(std::vector<std::vector<Controller*>>{std::move(controllers)}, params) {}

ClairvoyantPlanner::ClairvoyantPlanner(std::vector<std::vector<Controller*>> models,
                                       const ClairvoyantParams& params, std::vector<double> weights)
    : models_(std::move(models)), weights_(std::move(weights)), params_(params) {
  checkClairvoyantParams(params_);
  if (models_.empty()) throw std::invalid_argument("clairvoyant planner: no model to plan against");
  if (weights_.empty()) return;  // equal weights: the plain mean
  if (weights_.size() != models_.size()) {
    throw std::invalid_argument("clairvoyant planner: " + std::to_string(weights_.size()) +
                                " weights for " + std::to_string(models_.size()) + " models");
  }
  double sum = 0.0;
  for (const double w : weights_) {
    if (!(std::isfinite(w) && w >= 0.0)) {
      throw std::invalid_argument("clairvoyant planner: model weight " + std::to_string(w) +
                                  " is not finite and >= 0");
    }
    sum += w;
  }
  if (!(sum > 0.0)) throw std::invalid_argument("clairvoyant planner: every model weight is 0");
  for (double& w : weights_) w /= sum;
}

Controller& ClairvoyantPlanner::base(int self) {
  const std::vector<Controller*>& first = models_.front();
  Controller* c = self < static_cast<int>(first.size()) ? first[self] : nullptr;
  return c != nullptr ? *c : follower_;
}

double ClairvoyantPlanner::rollout(const std::vector<Controller*>& controllers, const World& world,
                                   SimState state, int self, Rng rng,
                                   const std::vector<int>& plan) {
  const int start = state.step;
  const std::size_t planned = plan.size() * static_cast<std::size_t>(params_.macro_steps);
  actions_.assign(world.size(), 0);
  while (state.outcome == EpisodeStatus::kRunning) {
    const auto t = static_cast<std::size_t>(state.step - start);
    for (int i = 0; i < world.size(); ++i) {
      if (!state.flying(i)) {
        actions_[i] = 0;
      } else if (i == self) {
        actions_[i] =
            t < planned ? plan[t / params_.macro_steps] : base(self).act(world, state, i, rng);
      } else {
        actions_[i] = controllers[i]->act(world, state, i, rng);
      }
    }
    step(world, state, actions_);
  }
  const double steps = state.step - start;
  switch (state.outcome) {
    case EpisodeStatus::kGoalReached:
      return kGoalValue - steps;
    case EpisodeStatus::kCollision:
      return kCollisionValue + steps;
    default:
      return kTimeoutValue;
  }
}

double ClairvoyantPlanner::meanRollout(const World& world, const SimState& state, int self,
                                       const Rng& rng, const std::vector<int>& plan,
                                       bool* all_goals) {
  double total = 0.0;
  bool wins = true;
  for (std::size_t m = 0; m < models_.size(); ++m) {
    const double v = rollout(models_[m], world, state, self, rng, plan);
    wins = wins && outcomeOf(v) == 2;
    total += weights_.empty() ? v : weights_[m] * v;
  }
  if (all_goals != nullptr) *all_goals = wins;
  return weights_.empty() ? total / static_cast<double>(models_.size()) : total;
}

int ClairvoyantPlanner::outcomeOf(double value) {
  if (value > kTimeoutValue) return 2;
  if (value == kTimeoutValue) return 1;
  return value > -std::numeric_limits<double>::infinity() ? 0 : -1;
}

int ClairvoyantPlanner::stepsToCollision(double value) {
  return outcomeOf(value) == 0 ? static_cast<int>(value - kCollisionValue) : -1;
}

ClairvoyantPlanner::Search ClairvoyantPlanner::firstActionValues(const World& world,
                                                                 const SimState& state, int self,
                                                                 Rng& rng) {
  Search out;
  std::array<double, kNumActions>& values = out.values;
  values.fill(-std::numeric_limits<double>::infinity());
  Rng copy = rng;
  out.base_action = base(self).act(world, state, self, copy);
  bool base_wins = false;
  values[out.base_action] = meanRollout(world, state, self, rng, {}, &base_wins);
  out.searched = !base_wins;
  if (base_wins) return out;
  int plans = 1;
  for (int d = 0; d < params_.depth; ++d) plans *= kNumActions;
  std::vector<int> plan(static_cast<std::size_t>(params_.depth));
  for (int code = 0; code < plans; ++code) {
    int rest = code;
    for (int& a : plan) {
      a = rest % kNumActions;
      rest /= kNumActions;
    }
    values[plan[0]] =
        std::max(values[plan[0]], meanRollout(world, state, self, rng, plan, nullptr));
  }
  return out;
}

int ClairvoyantPlanner::act(const World& world, const SimState& state, int self, Rng& rng) {
  const Search search = firstActionValues(world, state, self, rng);
  int best = search.base_action;
  for (int a = 0; a < kNumActions; ++a) {
    if (search.values[a] > search.values[best]) best = a;
  }
  return best;
}

}  // namespace utm::policy
