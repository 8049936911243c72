// Positive control of the randomisation check: an "attribution" computed from the data alone.
//
// Definition: A_ij = |x_ij - mean_j| / sigma_j, where mean_j and sigma_j are the mean and the
// sample standard deviation (n - 1) of raw feature j over `decisions` (A_ij = 0 when
// feature j is constant: sigma_j <= 1e-9 max(1, |mean_j|)): how unusual feature j is at decision i,
// in standard deviations. It looks like a saliency map (non-negative, one value per decision and
// feature, unit-free) but never reads the policy, so every network, trained or random, gets the
// same map. A randomisation check that is fit for purpose must judge it model-independent (fail
// it).
#pragma once

#include <span>

#include "xai/attribution.h"
#include "xai/decision.h"

namespace utm::xai {

/// decisions.size() x obs_dim matrix of A_ij (obs_dim >= 1; every obs must have obs_dim values,
/// std::invalid_argument otherwise).
AttributionMatrix dataDeviationAttribution(std::span<const Decision> decisions, int obs_dim);

}  // namespace utm::xai
