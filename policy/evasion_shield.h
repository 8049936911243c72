// A worst-case shield around a learned Hero: before the policy's action is flown, the reference
// evader's search (policy/evasion_search.h) scores all six actions against the nearest
// Adversary's worst replies; an action whose worst-case value falls more than `slack` below the
// best action's is vetoed, and the drone flies the policy's most preferred action that is not.
//
// slack trades the policy's intent for worst-case safety: 0 flies the evader's own choice
// wherever the policy disagrees with it (up to ties), and a slack of the order of kTerminal
// (1e6) vetoes only the actions that lose by force within the horizon while another does not.
// In between, the unit is the leaf's (metres of remaining route, and the squared shortfall of
// separation times separation_weight), so slack 2 allows about 2 m of worst-case route
// progress to be given up for the policy's choice.
//
// Without a flying Adversary that can collide with the drone (nearestThreat < 0) the policy
// flies unshielded. Cost: one EvasionSearch::nearBest per shielded decision, about 2-3x the
// evader's own decision (policy/reference_evader.h).
#pragma once

#include <span>

#include "policy/evasion_search.h"
#include "utm/rng.h"

namespace utm::policy {

/// A Hero checkpoint's shield (policy/checkpoint.h; `utm shield` attaches one).
struct EvasionShieldParams {
  ReferenceEvaderParams search;  ///< the worst-case search (depth, margin, weight)
  double slack = 2.0;            ///< allowed worst-case shortfall from the best action, >= 0
};

/// Checks the ranges of `params`; throws std::invalid_argument naming the value.
void checkShieldParams(const EvasionShieldParams& params);

/// The shielded action of drone `self` given the policy's `logits` (kNumActions values):
/// greedy = the highest-logit action the shield keeps (lowest index among equal logits);
/// otherwise sampled from the policy's distribution restricted to the kept actions, with `rng`.
int shieldedAction(const World& world, const SimState& state, int self,
                   std::span<const float> logits, const EvasionShieldParams& params, bool greedy,
                   Rng& rng);

}  // namespace utm::policy
