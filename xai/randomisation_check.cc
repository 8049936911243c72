#include "xai/randomisation_check.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "xai/saliency.h"
#include "xai/sampling.h"
#include "xai/stats.h"

namespace utm::xai {

RandomisationCheck randomisationCheck(const PolicyModel& trained,
                                      std::span<const NamedModel> randomised,
                                      std::span<const Decision> decisions, AttributionTarget target,
                                      std::span<const double> feature_scale, int max_decisions,
                                      std::uint64_t seed) {
  if (max_decisions < 1) throw std::invalid_argument("randomisationCheck: max_decisions < 1");
  const bool scaled = !feature_scale.empty();
  if (scaled && static_cast<int>(feature_scale.size()) != trained.obsDim()) {
    throw std::invalid_argument("randomisationCheck: feature scale has " +
                                std::to_string(feature_scale.size()) + " values");
  }
  const auto idx = sampleIndices(static_cast<int>(decisions.size()), max_decisions, seed);
  std::vector<Decision> sample;
  sample.reserve(idx.size());
  for (int i : idx) sample.push_back(decisions[i]);
  RandomisationCheck r;
  r.decisions = static_cast<int>(sample.size());
  AttributionMatrix st = saliencyMatrix(trained, sample, target);
  if (scaled) scaleColumns(st, feature_scale);
  const auto mt = st.columnMeans();
  for (const auto& nm : randomised) {
    if (nm.model == nullptr)
      throw std::invalid_argument("randomisationCheck: null model " + nm.name);
    if (nm.model->obsDim() != trained.obsDim() || nm.model->numActions() != trained.numActions()) {
      throw std::invalid_argument("randomisationCheck: model '" + nm.name + "' has another shape");
    }
    AttributionMatrix sr = saliencyMatrix(*nm.model, sample, target);
    if (scaled) scaleColumns(sr, feature_scale);
    RandomisationStage s;
    s.name = nm.name;
    s.full = nm.full;
    s.mean_abs = sr.columnMeans();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    s.spearman = mt.size() >= 2 ? spearman(mt, s.mean_abs) : nan;
    s.kendall = mt.size() >= 2 ? kendallTauB(mt, s.mean_abs) : nan;
    double acc = 0.0;
    int used = 0;
    for (int i = 0; i < st.rows && st.cols >= 2; ++i) {
      const double rho = spearman(st.row(i), sr.row(i));
      if (std::isfinite(rho)) {
        acc += rho;
        ++used;
      }
    }
    s.mean_per_decision = used > 0 ? acc / used : nan;
    r.stages.push_back(std::move(s));
  }
  double sum = 0.0;
  double max_abs = 0.0;
  for (const auto& s : r.stages) {
    if (!s.full) continue;
    ++r.full_models;
    sum += s.spearman;
    max_abs = std::max(max_abs, std::abs(s.spearman));
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.full_spearman_mean = r.full_models > 0 ? sum / r.full_models : nan;
  r.full_spearman_max_abs = r.full_models > 0 ? max_abs : nan;
  return r;
}

}  // namespace utm::xai
