// The randomisation check as a significance test: does an attribution method's explanation
// depend on the model?
//
// Inputs: an attribution method (per-decision attributions of a model on decisions), the
// trained model T, N >= 1 independently re-initialised networks R_1..R_N of the same shape
// (seeded draws) and the decisions. Every model is attributed on the same decisions by the same
// method; the per-feature mean attribution m(M)_j = mean_i A_ij(M) summarises each.
//
// Statistic per draw: rho_k = Spearman(m(T), m(R_k)), the agreement of the feature rankings.
//
// Hypothesis H0, "the explanation does not depend on the model": a fresh random network
// reproduces the trained model's ranking, rho >= tau, with probability at least 1/2 (median rho
// over random draws >= tau). A data-only attribution gives rho = 1 for every draw; default
// tau = 0.5, three null standard deviations (1/sqrt(d - 1) = 0.16 for d = 39) above the
// agreement of two unrelated rankings.
//
// p-value: exact one-sided sign test. X = #{k : rho_k >= tau or rho_k is NaN} (a NaN, from a
// constant map, cannot be told apart from agreement and counts against the method). The draws are
// independent, so under H0 X is at least Binomial(N, 1/2) and
//   p = P(Binomial(N, 1/2) <= X) = sum_{i=0..X} C(N, i) / 2^N,
// the sign-flip (permutation) distribution of the count. The check passes (the explanation
// depends on the model) when p < alpha, default 0.05; with N = 20 draws that needs X <= 5.
// N < 5 can never pass (the smallest p is 2^-N).
//
// Also reported, as the reference level of agreement between unrelated models: the Spearman of
// every pair of random draws (N(N-1)/2 pairs), mean and sample std.
#pragma once

#include <functional>
#include <span>
#include <vector>

#include "xai/attribution.h"
#include "xai/decision.h"
#include "xai/policy_model.h"
#include "xai/stats.h"

namespace utm::xai {

/// An attribution method: the attribution matrix (decisions.size() x model.obsDim()) of `model`
/// on `decisions`.
using AttributionMethod =
    std::function<AttributionMatrix(const PolicyModel& model, std::span<const Decision> decisions)>;

struct ModelDependenceOptions {
  double threshold = 0.5;  ///< tau, in (-1, 1]
  double alpha = 0.05;     ///< significance level, in (0, 1)
};

struct ModelDependenceTest {
  int decisions = 0;
  int draws = 0;                                 ///< N
  std::vector<double> trained_mean;              ///< m(T), one value per feature
  std::vector<std::vector<double>> random_mean;  ///< m(R_k), [draw][feature]
  std::vector<double> similarity;                ///< rho_k per draw
  double similarity_mean = 0.0;                  ///< mean rho_k (NaN if any is NaN)
  double similarity_max = 0.0;                   ///< largest rho_k (NaN if any is NaN)
  MeanStd random_pairs;    ///< Spearman of every pair of draws (n = 0 for N = 1)
  double threshold = 0.0;  ///< tau used
  double alpha = 0.0;      ///< alpha used
  int agreeing = 0;        ///< X
  double p_value = 1.0;    ///< sign-test p in (0, 1]
  bool pass = false;       ///< p_value < alpha: the explanation depends on the model
};

/// P(Binomial(draws, 1/2) <= agreeing), exact (1 <= draws <= 1000, 0 <= agreeing <= draws;
/// std::invalid_argument otherwise).
double signTestPValue(int agreeing, int draws);

/// Runs the test. Throws std::invalid_argument on no draws or more than 1000, a null or mis-shaped
/// draw, options outside their ranges, fewer than 2 features, or a method returning a mis-sized
/// matrix.
ModelDependenceTest modelDependenceTest(const AttributionMethod& method, const PolicyModel& trained,
                                        std::span<const PolicyModel* const> draws,
                                        std::span<const Decision> decisions,
                                        const ModelDependenceOptions& options = {});

}  // namespace utm::xai
