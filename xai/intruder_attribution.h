// Per-intruder attribution of the dense-traffic fleet policy: which intruder drove a decision.
//
// Two explanations per decision, both over the K intruder slots of the observation (slot 0 is
// the most threatening intruder by time to loss of separation, utm/intruder_observation.h):
//  - attention: the set network's own pooling weights a_k (IntruderSetNet attention);
//  - gradient: G_k = sum over slot k's features j of |d z_{a*} / d x~_j|, with z_{a*} the logit
//    of the greedy action a* = argmax_a z_a and x~ the normalised input the network sees
//    (SetPolicyModel::normalizedLogitGradient), then normalised to sum 1 over the valid slots.
// The mask is the observation's own (utm::intruderMaskOf) and is held constant.
//
// Summary over decisions: how much attention the most threatening intruder receives, and how
// often the two explanations name the same intruder. Shares and means are taken over the
// decisions with at least one intruder (a decision without intruders has nothing to explain);
// they are NaN when there is none. A decision with exactly one intruder names slot 0 in both
// explanations trivially.
#pragma once

#include <span>
#include <vector>

#include "xai/decision.h"
#include "xai/set_policy_model.h"

namespace utm::xai {

/// Per-intruder explanation of one decision. K = SetPolicyModel::maxIntruders().
struct IntruderAttribution {
  int action = 0;                 ///< greedy action a* explained, in [0, numActions())
  int valid_slots = 0;            ///< real intruders in the observation, in [0, K]
  std::vector<double> attention;  ///< K attention weights in [0, 1]; 0 for padded slots, sum 1
                                  ///< over the valid slots (all 0 when valid_slots == 0)
  std::vector<double> gradient;   ///< K gradient shares G_k / sum_valid G in [0, 1]; 0 for
                                  ///< padded slots, sum 1 over the valid slots (all 0 when
                                  ///< valid_slots == 0 or the valid slots' gradient is all 0)
  int max_attention_slot = -1;    ///< argmax_k attention (first on ties), in [0, K); -1 when
                                  ///< valid_slots == 0
  int max_gradient_slot = -1;     ///< argmax_k gradient over the valid slots (first on ties), in
                                  ///< [0, K); -1 when all gradient shares are 0
};

/// Summary of per-intruder explanations over a set of decisions.
struct IntruderAttributionSummary {
  int decisions = 0;                    ///< decisions summarised, >= 0
  int decisions_with_intruders = 0;     ///< decisions with valid_slots >= 1, in [0, decisions]
  double mean_valid_slots = 0.0;        ///< mean valid_slots over all decisions, in [0, K]; NaN
                                        ///< when decisions == 0
  double mean_attention_slot0 = 0.0;    ///< mean attention[0] over decisions with intruders, in
                                        ///< [0, 1]; 1 = the most threatening intruder takes all
  double top_attention_is_slot0 = 0.0;  ///< share of decisions with intruders whose
                                        ///< max_attention_slot is 0, in [0, 1]
  double gradient_agrees_with_attention = 0.0;  ///< share of decisions with intruders whose
                                                ///< max_gradient_slot == max_attention_slot,
                                                ///< in [0, 1]
};

/// Explains every decision (its obs; Decision::action is not used, the greedy action is
/// explained). Throws std::invalid_argument naming the decision index when an observation does
/// not have model.obsDim() floats.
std::vector<IntruderAttribution> intruderAttributions(const SetPolicyModel& model,
                                                      std::span<const Decision> decisions);

/// Summarises per-decision explanations (see IntruderAttributionSummary for the ranges).
IntruderAttributionSummary summariseIntruderAttributions(
    std::span<const IntruderAttribution> attributions);

}  // namespace utm::xai
