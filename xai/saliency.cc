#include "xai/saliency.h"

#include <cmath>

#include "xai/stats.h"

namespace utm::xai {

std::string scaleName(AttributionScale scale) {
  switch (scale) {
    case AttributionScale::kFeatureStd:
      return "feature_std";
    case AttributionScale::kInputScale:
      return "input_scale";
    case AttributionScale::kRaw:
      break;
  }
  return "raw";
}

std::vector<double> featureStd(std::span<const Decision> decisions, int obs_dim) {
  std::vector<double> mean(obs_dim, 0.0), ss(obs_dim, 0.0), out(obs_dim, 0.0);
  const double n = static_cast<double>(decisions.size());
  if (decisions.size() < 2) return out;
  for (const auto& d : decisions) {
    for (int j = 0; j < obs_dim; ++j) mean[j] += d.obs[j];
  }
  for (double& m : mean) m /= n;
  for (const auto& d : decisions) {
    for (int j = 0; j < obs_dim; ++j) ss[j] += (d.obs[j] - mean[j]) * (d.obs[j] - mean[j]);
  }
  for (int j = 0; j < obs_dim; ++j) out[j] = std::sqrt(ss[j] / (n - 1.0));
  return out;
}

void scaleColumns(AttributionMatrix& m, std::span<const double> scale) {
  for (int i = 0; i < m.rows; ++i) {
    auto r = m.row(i);
    for (int j = 0; j < m.cols; ++j) r[j] *= scale[j];
  }
}

void targetGradient(const PolicyModel& model, std::span<const float> obs, int action,
                    AttributionTarget target, std::span<double> out) {
  std::vector<float> g(model.obsDim());
  if (target == AttributionTarget::kLogProb) {
    model.logProbGradient(obs, action, g);
  } else {
    model.logitGradient(obs, action, g);
  }
  for (std::size_t j = 0; j < g.size(); ++j) out[j] = g[j];
}

void saliency(const PolicyModel& model, std::span<const float> obs, int action,
              AttributionTarget target, std::span<double> out) {
  targetGradient(model, obs, action, target, out);
  for (std::size_t j = 0; j < static_cast<std::size_t>(model.obsDim()); ++j) {
    out[j] = std::abs(out[j]);
  }
}

double targetValue(const PolicyModel& model, std::span<const float> obs, int action,
                   AttributionTarget target) {
  std::vector<float> z(model.numActions());
  model.logits(obs, z);
  if (target == AttributionTarget::kChosenLogit) return z[action];
  std::vector<double> lp(z.size());
  logSoftmax(z, lp);
  return lp[action];
}

AttributionMatrix saliencyMatrix(const PolicyModel& model, std::span<const Decision> decisions,
                                 AttributionTarget target) {
  AttributionMatrix m(static_cast<int>(decisions.size()), model.obsDim());
  for (int i = 0; i < m.rows; ++i) {
    saliency(model, decisions[i].obs, decisions[i].action, target, m.row(i));
  }
  return m;
}

SaliencySummary summariseSaliency(const AttributionMatrix& m) {
  SaliencySummary s;
  s.mean_abs = m.columnMeans();
  s.std_abs = m.columnStds();
  s.order = descendingOrder(s.mean_abs);
  s.rank.assign(m.cols, 0);
  for (int p = 0; p < m.cols; ++p) s.rank[s.order[p]] = p + 1;
  return s;
}

}  // namespace utm::xai
