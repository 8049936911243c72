#include "xai/model_dependence.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace utm::xai {
namespace {

constexpr int kMaxDraws = 1000;  // C(1000, i) < 2^1000 stays finite in a double

std::vector<double> meanAttribution(const AttributionMethod& method, const PolicyModel& model,
                                    std::span<const Decision> decisions) {
  const AttributionMatrix m = method(model, decisions);
  if (m.rows != static_cast<int>(decisions.size()) || m.cols != model.obsDim()) {
    throw std::invalid_argument("modelDependenceTest: the method returned a " +
                                std::to_string(m.rows) + " x " + std::to_string(m.cols) +
                                " matrix");
  }
  return m.columnMeans();
}

}  // namespace

double signTestPValue(int agreeing, int draws) {
  if (draws < 1 || draws > kMaxDraws || agreeing < 0 || agreeing > draws) {
    throw std::invalid_argument("signTestPValue: " + std::to_string(agreeing) + " of " +
                                std::to_string(draws));
  }
  double binom = 1.0;  // C(draws, i)
  double sum = 0.0;
  for (int i = 0; i <= agreeing; ++i) {
    sum += binom;
    binom = binom * (draws - i) / (i + 1);
  }
  return std::min(1.0, std::ldexp(sum, -draws));
}

ModelDependenceTest modelDependenceTest(const AttributionMethod& method, const PolicyModel& trained,
                                        std::span<const PolicyModel* const> draws,
                                        std::span<const Decision> decisions,
                                        const ModelDependenceOptions& options) {
  if (draws.empty() || draws.size() > kMaxDraws) {
    throw std::invalid_argument("modelDependenceTest: " + std::to_string(draws.size()) +
                                " draws (1.." + std::to_string(kMaxDraws) + ")");
  }
  if (!(options.threshold > -1.0 && options.threshold <= 1.0)) {
    throw std::invalid_argument("modelDependenceTest: threshold " +
                                std::to_string(options.threshold));
  }
  if (!(options.alpha > 0.0 && options.alpha < 1.0)) {
    throw std::invalid_argument("modelDependenceTest: alpha " + std::to_string(options.alpha));
  }
  if (trained.obsDim() < 2) throw std::invalid_argument("modelDependenceTest: < 2 features");
  for (std::size_t k = 0; k < draws.size(); ++k) {
    if (draws[k] == nullptr || draws[k]->obsDim() != trained.obsDim() ||
        draws[k]->numActions() != trained.numActions()) {
      throw std::invalid_argument("modelDependenceTest: draw " + std::to_string(k) +
                                  " is null or has another shape");
    }
  }
  ModelDependenceTest t;
  t.decisions = static_cast<int>(decisions.size());
  t.draws = static_cast<int>(draws.size());
  t.threshold = options.threshold;
  t.alpha = options.alpha;
  t.trained_mean = meanAttribution(method, trained, decisions);
  double max_rho = -std::numeric_limits<double>::infinity();
  for (const PolicyModel* r : draws) {
    t.random_mean.push_back(meanAttribution(method, *r, decisions));
    const double rho = spearman(t.trained_mean, t.random_mean.back());
    t.similarity.push_back(rho);
    if (std::isnan(rho) || rho >= t.threshold) ++t.agreeing;
    max_rho = std::isnan(rho) || std::isnan(max_rho) ? std::numeric_limits<double>::quiet_NaN()
                                                     : std::max(max_rho, rho);
  }
  t.similarity_mean = mean(t.similarity);
  t.similarity_max = max_rho;
  std::vector<double> pairs;
  for (int a = 0; a < t.draws; ++a) {
    for (int b = a + 1; b < t.draws; ++b)
      pairs.push_back(spearman(t.random_mean[a], t.random_mean[b]));
  }
  t.random_pairs = meanStd(pairs);
  t.p_value = signTestPValue(t.agreeing, t.draws);
  t.pass = t.p_value < t.alpha;
  return t;
}

}  // namespace utm::xai
