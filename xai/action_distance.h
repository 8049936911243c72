// Method (3): action distribution versus adversary distance.
//
// Definition: decisions with a finite Decision::adversary_distance are binned by distance into
// half-open bins [edge_k, edge_{k+1}); the last edge may be +infinity. Per bin: the number of
// decisions, the frequency of each taken action (counts / bin count, sums to 1 for a non-empty
// bin) and the mean recorded pi(a|s). Decisions without a distance or outside all bins are
// counted as excluded.
#pragma once

#include <span>
#include <vector>

#include "xai/decision.h"

namespace utm::xai {

/// Default bin edges in metres: 0, 5, ..., 50, +inf (50 m = camera range).
std::vector<double> defaultDistanceEdges();

struct DistanceBin {
  double lo = 0.0;                  ///< m, inclusive
  double hi = 0.0;                  ///< m, exclusive (may be +inf)
  int count = 0;                    ///< decisions in the bin
  std::vector<double> action_freq;  ///< taken-action frequency per action (zeros if empty)
  std::vector<double> mean_prob;    ///< mean pi(a|s) per action (zeros if empty)
};

struct ActionDistance {
  std::vector<DistanceBin> bins;
  int excluded = 0;  ///< decisions without a finite distance or outside the bins
};

/// Bins `decisions`. `edges`: >= 2 strictly increasing values (last may be +inf), first finite;
/// num_actions >= 1. Throws std::invalid_argument otherwise.
ActionDistance actionVsDistance(std::span<const Decision> decisions, int num_actions,
                                std::span<const double> edges);

/// Index of the bin [edges[k], edges[k+1]) holding `x`, or -1.
int binIndex(std::span<const double> edges, double x);

}  // namespace utm::xai
