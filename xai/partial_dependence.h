// Method (7): partial dependence (PD) and individual conditional expectation (ICE) of the
// action probabilities on one feature.
//
// Definition: for feature j, the grid is G equally spaced values from the q_lo-th to the
// q_hi-th percentile (default 5th to 95th) of feature j over the decisions. For each sampled
// decision i (up to max_samples, drawn without replacement with `seed`) and grid value v, the
// ICE value is ICE_i(v, a) = pi(a | s_i with s_ij := v). The PD curve is the mean of the ICE
// lines: PD(v, a) = mean_i ICE_i(v, a).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "xai/decision.h"
#include "xai/policy_model.h"

namespace utm::xai {

struct PartialDependenceOptions {
  int grid_points = 20;       ///< G >= 2
  double lo_quantile = 0.05;  ///< in [0, hi_quantile)
  double hi_quantile = 0.95;  ///< in (lo_quantile, 1]
  int max_samples = 200;      ///< ICE lines (>= 1); all decisions if fewer
  std::uint64_t seed = 7;     ///< sampling seed
};

struct PartialDependence {
  int feature = 0;
  std::vector<double> grid;                           ///< G values of the feature
  std::vector<std::vector<double>> pd;                ///< [g][a]
  std::vector<std::vector<std::vector<double>>> ice;  ///< [line][g][a]
  std::vector<int> sample;                            ///< decision index of each ICE line
};

/// PD + ICE of `feature` (0 <= feature < obsDim()). Throws std::invalid_argument on bad
/// options, an out-of-range feature or no decisions.
PartialDependence partialDependence(const PolicyModel& model, std::span<const Decision> decisions,
                                    int feature, const PartialDependenceOptions& options = {});

}  // namespace utm::xai
