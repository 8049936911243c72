// A model-predictive shield around a learned Hero: the clairvoyant planner
// (policy/clairvoyant_planner.h) with the drone's own network as its base policy, planning not
// against the opponents' real controllers (which a deployed drone does not know) but against a
// set of opponent models: every Adversary flying the scripted pursuit
// (policy/scripted_controllers.h) with one of several lead times, or one of the learned
// Adversary policies the checkpoint carries (known threat models, e.g. the paper's Adversary).
//
// Before each decision, while an Adversary flies, the shield copies the episode state and
// simulates, through the engine and to the episode's end, the network flying the drone and its
// partner (greedy) against each model. When the network reaches the goal against every model the
// drone flies the network's own action (greedy or sampled); otherwise the shield also simulates
// each of the six actions held for `macro_steps` steps followed by the network, and flies the
// first action of the plan with the best mean value over the models (goal sooner > timeout >
// collision later; policy/clairvoyant_planner.h). An optional model fit gate (min_fit) plans only
// against the models that predicted most of the Adversaries' observed moves; an optional belief
// (belief_sharpness) weights the mean by how many of those moves each model predicted.
//
// What it assumes: the drone sees the true state of the encounter (cooperative surveillance, as
// network Remote ID gives a UTM client), and its simulated futures draw the engine's own
// counter-based noise. What it does not assume: the opponents' controllers; an Adversary that is
// none of the models is only approximated by them.
//
// Cost: (1 + 6) x models rollouts of the rest of the episode per threatened decision, each step
// two network decisions; about 0.1-0.2 s of CPU per generated encounter with three models
// (docs/robust.md). It is for the three-agent game, not for fleets.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "policy/controller.h"
#include "policy/scripted_controllers.h"

namespace utm::policy {

/// A Hero checkpoint's predictive shield (policy/checkpoint.h; `utm shield --predictive`).
struct PredictiveShieldParams {
  /// Opponent models: lead times of the pursuit every Adversary flies in one model [s]; each in
  /// [0, 5].
  std::vector<double> pursuit_leads_s = {0.0, 0.5, 1.0};
  /// More opponent models: learned Adversary policies (serializeCheckpoint bytes of Adversary MLP
  /// checkpoints without shields), each flown greedy by every Adversary in one model. Pursuit
  /// and learned models together: 1 to kMaxModels.
  std::vector<std::string> opponent_checkpoints;
  int macro_steps = 10;  ///< steps an escape action is held before the network resumes, [1, 50]
  /// Model fit gate, [0, 1]: a model is planned against only when it predicted at least this
  /// share of the Adversaries' observed moves, the last `fit_window` of them (0: every model,
  /// always; before the first observed move every model passes).
  double min_fit = 0.0;
  int fit_window = 20;  ///< observed moves the fit is counted over, [1, 1000]
  /// Belief over the models, [0, 20]: a plan's value is its mean over the models weighted by
  /// exp(belief_sharpness * h_m), h_m the moves of the last `fit_window` that model m predicted
  /// (a likelihood with a per-move odds ratio of exp(belief_sharpness) for predicted moves);
  /// 0: equal weights (the plain mean).
  double belief_sharpness = 0.0;

  static constexpr int kMaxModels = 8;
};

/// Checks the ranges of `params`; throws std::invalid_argument naming the value.
void checkPredictiveShieldParams(const PredictiveShieldParams& params);

/// The predictive shield of one policy (see the file comment).
class PredictiveShield {
 public:
  /// `policy` flies the shielded drone and its Hero/Friend partner in the simulated futures
  /// (greedy, unshielded); it must outlive the shield. Checks `params`.
  PredictiveShield(const PredictiveShieldParams& params, Controller& policy);

  /// The action drone `self` flies: `own` (the policy's own choice in this state) when `self`
  /// is not the World's Hero (a Friend flying the same checkpoint is not shielded), no Adversary
  /// flies, no model passes the fit gate, or the greedy policy reaches the goal against every
  /// model that does; else the first action of the best plan against those models. Call it at
  /// every step of an episode for the fit gate to see every move.
  int act(const World& world, const SimState& state, int self, int own, Rng& rng);

 private:
  /// Records, per model, whether it predicted the Adversaries' moves from the previous decision's
  /// state to `state` (cleared when `state` does not follow it: a new episode). Called at every
  /// decision when the fit gate or the belief is on.
  void observe(const World& world, const SimState& state);

  PredictiveShieldParams params_;
  Controller& policy_;
  std::vector<std::unique_ptr<Controller>> owned_;  // the models' controllers
  std::vector<Controller*> models_;                 // pursuits, then learned policies
  SimState previous_;
  bool has_previous_ = false;
  std::vector<std::deque<std::uint8_t>> hits_;  // per model: 1 = predicted, newest last
};

}  // namespace utm::policy
