// Method (8) policy entropy over the flight episode, and the Table III metrics decision
// transparency score and confident decision ratio.
//
// Definitions (natural logarithms, K = number of actions, pi_i = recorded action distribution
// of decision i, N decisions):
//   entropy H_i = -sum_a pi_i(a) ln pi_i(a)   (0 ln 0 = 0), in [0, ln K]
//   decision transparency T = 1 - (mean_i H_i) / ln K, in [0, 1]; 1 = every decision one-hot,
//     0 = every decision uniform
//   confident decision ratio C(t) = #{i : max_a pi_i(a) >= t} / N, threshold t in (0, 1];
//     default t = 0.9
#pragma once

#include <span>
#include <vector>

#include "xai/decision.h"

namespace utm::xai {

/// Default confidence threshold on max_a pi(a|s).
inline constexpr double kDefaultConfidenceThreshold = 0.9;

/// Thresholds over which the confident ratio is reported by default.
std::vector<double> defaultConfidenceThresholds();

/// Shannon entropy (nats) of a probability vector (entries >= 0, sum 1).
double entropy(std::span<const double> probs);

/// 1 - mean entropy / ln(num_actions) over `decisions` (their probs); num_actions >= 2.
/// Returns NaN for an empty span.
double decisionTransparency(std::span<const Decision> decisions, int num_actions);

/// Fraction of decisions with max pi >= threshold (NaN for an empty span). Throws
/// std::invalid_argument unless 0 < threshold <= 1.
double confidentRatio(std::span<const Decision> decisions, double threshold);

/// One point of the confident-ratio curve.
struct ConfidencePoint {
  double threshold = 0.0;
  double ratio = 0.0;
};

/// confidentRatio() at each threshold.
std::vector<ConfidencePoint> confidentRatioCurve(std::span<const Decision> decisions,
                                                 std::span<const double> thresholds);

/// Entropy statistics of all decisions taken at one control step index.
struct EntropyAtStep {
  int step = 0;
  int count = 0;              ///< decisions (episodes still flying) at this step
  double mean_entropy = 0.0;  ///< nats
  double std_entropy = 0.0;   ///< sample std, nats
  double mean_max_prob = 0.0;
};

/// Entropy over the flight episode: decisions grouped by Decision::step, ascending steps.
std::vector<EntropyAtStep> entropyOverEpisode(std::span<const Decision> decisions);

}  // namespace utm::xai
