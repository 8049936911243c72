#include "policy/clairvoyant_planner.h"

#include <algorithm>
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
    : controllers_(std::move(controllers)), params_(params) {
  checkClairvoyantParams(params_);
}

Controller& ClairvoyantPlanner::base(int self) {
  Controller* c = self < static_cast<int>(controllers_.size()) ? controllers_[self] : nullptr;
  return c != nullptr ? *c : follower_;
}

double ClairvoyantPlanner::rollout(const World& world, SimState state, int self, Rng rng,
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
        actions_[i] = controllers_[i]->act(world, state, i, rng);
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
  values[out.base_action] = rollout(world, state, self, rng, {});
  if (outcomeOf(values[out.base_action]) == 2) return out;
  int plans = 1;
  for (int d = 0; d < params_.depth; ++d) plans *= kNumActions;
  std::vector<int> plan(static_cast<std::size_t>(params_.depth));
  for (int code = 0; code < plans; ++code) {
    int rest = code;
    for (int& a : plan) {
      a = rest % kNumActions;
      rest /= kNumActions;
    }
    values[plan[0]] = std::max(values[plan[0]], rollout(world, state, self, rng, plan));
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
