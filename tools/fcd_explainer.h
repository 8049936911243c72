// Per-decision explanation attributes for FCD output (`utm run --fcd-explain`): every drone
// flown by a policy gets the action it chose and its three most salient features,
//   xai_action="forward-level" xai_top1="cl_left" xai_top2="..." xai_top3="..."
// Saliency of feature j = |d logit_a / d z_j|, the gradient of the chosen action's logit with
// respect to the normalised feature z_j = (x_j - mean_j) / std_j, i.e. |d logit_a / d x_j| *
// std_j: unit-free, so features measured in metres and in flags compare fairly.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "policy/checkpoint.h"
#include "policy/controller.h"
#include "policy/policy_controller.h"
#include "xai/mlp_policy_model.h"

namespace utm::tools {

/// Wraps a PolicyController and writes the attributes of its latest decision into
/// `attributes[self]` (an FcdWriter extra-attribute string).
class ExplainingController final : public policy::Controller {
 public:
  /// `inner` flies the drone; `checkpoint` is the policy it runs (for gradients and feature
  /// names); `attributes` must outlive the controller and have one entry per drone.
  ExplainingController(std::unique_ptr<policy::PolicyController> inner,
                       const policy::Checkpoint& checkpoint, std::vector<std::string>& attributes);
  int act(const World& world, const SimState& state, int self, Rng& rng) override;

 private:
  std::unique_ptr<policy::PolicyController> inner_;
  xai::MlpPolicyModel model_;
  std::vector<std::string> names_;
  std::vector<double> scale_;
  std::vector<std::string>& attributes_;
  std::vector<float> obs_;
  std::vector<float> grad_;
};

/// Indices of the three largest entries of `saliency` (ties: lower index first).
std::vector<int> topThree(const std::vector<double>& saliency);

}  // namespace utm::tools
