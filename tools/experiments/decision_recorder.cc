#include "tools/experiments/decision_recorder.h"

#include <utility>

namespace utm::experiments {

DecisionRecorder::DecisionRecorder(const policy::Checkpoint& checkpoint, bool greedy,
                                   std::vector<xai::Decision>& out)
    : inner_(checkpoint, greedy), out_(out) {}

int DecisionRecorder::act(const World& world, const SimState& state, int self, Rng& rng) {
  xai::Decision d;
  d.episode = episode_;
  d.step = state.step;
  inner_.observe(world, state, self, d.obs);
  d.action = inner_.act(world, state, self, rng);
  const int a = world.adversary;
  if (a >= 0 && state.flying(a)) d.adversary_distance = (state.pos[a] - state.pos[self]).norm();
  out_.push_back(std::move(d));
  return out_.back().action;
}

}  // namespace utm::experiments
