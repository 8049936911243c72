// A Hero controller that flies a checkpoint's policy and records every decision it takes as an
// xai::Decision (the input of the XAI pipeline): the observation exactly as the policy saw it
// (raw, before the normaliser), the action applied and the true Hero-to-Adversary distance.
#pragma once

#include <vector>

#include "policy/checkpoint.h"
#include "policy/controller.h"
#include "policy/policy_controller.h"
#include "xai/decision.h"

namespace utm::experiments {

class DecisionRecorder final : public policy::Controller {
 public:
  /// Flies `checkpoint` (greedy or sampled) and appends every decision to `out` (not owned;
  /// must outlive the recorder).
  DecisionRecorder(const policy::Checkpoint& checkpoint, bool greedy,
                   std::vector<xai::Decision>& out);
  /// Decision::episode of the decisions recorded from now on (>= 0).
  void setEpisode(int episode) { episode_ = episode; }
  int act(const World& world, const SimState& state, int self, Rng& rng) override;

 private:
  policy::PolicyController inner_;
  std::vector<xai::Decision>& out_;
  int episode_ = 0;
};

}  // namespace utm::experiments
