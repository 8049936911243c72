#include "tools/fcd_explainer.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "utm/actions.h"
#include "utm/fcd_writer.h"

namespace utm::tools {

ExplainingController::ExplainingController(std::unique_ptr<policy::PolicyController> inner,
                                           const policy::Checkpoint& checkpoint,
                                           std::vector<std::string>& attributes)
    : inner_(std::move(inner)), model_(checkpoint), attributes_(attributes) {
  const int n = checkpoint.obsDim();
  for (int j = 0; j < n; ++j) {
    names_.push_back(j < static_cast<int>(checkpoint.features.size()) ? checkpoint.features[j].name
                                                                      : fmt::format("f{}", j));
  }
  for (double v : checkpoint.normalizer.variance()) scale_.push_back(std::sqrt(v));
  grad_.resize(n);
}

std::vector<int> topThree(const std::vector<double>& saliency) {
  std::vector<int> idx(saliency.size());
  std::iota(idx.begin(), idx.end(), 0);
  const std::size_t k = std::min<std::size_t>(3, idx.size());
  std::partial_sort(idx.begin(), idx.begin() + k, idx.end(), [&](int a, int b) {
    return saliency[a] > saliency[b] || (saliency[a] == saliency[b] && a < b);
  });
  idx.resize(k);
  return idx;
}

int ExplainingController::act(const World& world, const SimState& state, int self, Rng& rng) {
  inner_->observe(world, state, self, obs_);
  const int action = inner_->act(world, state, self, rng);
  model_.logitGradient(obs_, action, grad_);
  std::vector<double> saliency(grad_.size());
  for (std::size_t j = 0; j < grad_.size(); ++j) {
    saliency[j] = std::abs(static_cast<double>(grad_[j])) * (j < scale_.size() ? scale_[j] : 1.0);
  }
  const std::vector<int> top = topThree(saliency);
  std::string attrs = fmt::format(" xai_action=\"{}\"", actionName(static_cast<Action>(action)));
  for (std::size_t r = 0; r < top.size(); ++r) {
    attrs += fmt::format(" xai_top{}=\"{}\"", r + 1, xmlEscape(names_[top[r]]));
  }
  attributes_[self] = std::move(attrs);
  return action;
}

}  // namespace utm::tools
