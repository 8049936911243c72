// Sanity check: model-parameter randomisation (Adebayo et al. style).
//
// The XAI library has no access to weights, so the caller supplies the randomised model(s):
// one fully re-initialised network, or a cascade (output layer re-initialised, then the next
// layer down, ...), each as a PolicyModel. For each randomised model R and the trained model T,
// saliency is computed on the same decisions with the same target and action, and reported:
//   spearman          Spearman of the per-feature mean |saliency| vectors of T and R (primary;
//                     a meaningful explanation gives |rho| well below 1, ideally near 0)
//   kendall           Kendall tau-b of the same vectors
//   mean_per_decision mean over decisions of the Spearman of the per-decision |saliency| rows
// One random draw of 36 features gives a Spearman with a null spread of about 1/sqrt(35) = 0.17,
// so the verdict uses every fully randomised model supplied (independent seeds): the mean and the
// largest |rho| over them.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "xai/attribution.h"
#include "xai/decision.h"
#include "xai/policy_model.h"

namespace utm::xai {

/// A model with a label, e.g. "full" or "cascade:output".
struct NamedModel {
  std::string name;
  const PolicyModel* model = nullptr;  ///< not owned; same shape as the trained model
  bool full = true;                    ///< every layer re-initialised (false: partial cascade)
};

struct RandomisationStage {
  std::string name;
  double spearman = 0.0;
  double kendall = 0.0;
  double mean_per_decision = 0.0;  ///< NaN if no decision row had non-constant saliency
  std::vector<double> mean_abs;    ///< mean |saliency| of the randomised model per feature
  bool full = true;                ///< copied from NamedModel::full
};

struct RandomisationCheck {
  int decisions = 0;
  std::vector<RandomisationStage> stages;  ///< in the order given
  int full_models = 0;                     ///< stages with full == true
  double full_spearman_mean = 0.0;         ///< mean Spearman over full stages (NaN if none)
  double full_spearman_max_abs = 0.0;      ///< largest |Spearman| over full stages (NaN if none)
};

/// Compares saliency of `trained` with each randomised model over a sample of `decisions`
/// (max_decisions >= 1, sampled with `seed`). `feature_scale` (obsDim() values, or empty for
/// raw gradients) multiplies both saliency maps per feature, as in saliency.h. Throws
/// std::invalid_argument on a null or mis-shaped model or a mis-sized scale.
RandomisationCheck randomisationCheck(const PolicyModel& trained,
                                      std::span<const NamedModel> randomised,
                                      std::span<const Decision> decisions, AttributionTarget target,
                                      std::span<const double> feature_scale = {},
                                      int max_decisions = 1000, std::uint64_t seed = 19);

}  // namespace utm::xai
