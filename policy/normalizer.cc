#include "policy/normalizer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace utm::policy {

Normalizer::Normalizer(int dim, double clip, double eps) : clip_(clip), eps_(eps) {
  if (dim < 1)
    throw std::invalid_argument("Normalizer: dim must be >= 1, got " + std::to_string(dim));
  if (!(clip > 0.0))
    throw std::invalid_argument("Normalizer: clip must be > 0, got " + std::to_string(clip));
  if (!(eps > 0.0))
    throw std::invalid_argument("Normalizer: eps must be > 0, got " + std::to_string(eps));
  mean_.assign(static_cast<std::size_t>(dim), 0.0);
  m2_.assign(static_cast<std::size_t>(dim), 0.0);
  refreshCache();
}

std::vector<double> Normalizer::variance() const {
  std::vector<double> var(mean_.size(), 1.0);
  if (count_ >= 2.0) {
    for (std::size_t i = 0; i < var.size(); ++i) var[i] = m2_[i] / count_;
  }
  return var;
}

void Normalizer::update(std::span<const float> x) {
  if (frozen_) return;
  count_ += 1.0;
  for (std::size_t i = 0; i < mean_.size(); ++i) {
    const double v = x[i];
    const double d = v - mean_[i];
    mean_[i] += d / count_;
    m2_[i] += d * (v - mean_[i]);
  }
  refreshCache();
}

void Normalizer::merge(double count, std::span<const double> mean, std::span<const double> m2) {
  if (frozen_ || count <= 0.0) return;
  const double total = count_ + count;
  for (std::size_t i = 0; i < mean_.size(); ++i) {
    const double d = mean[i] - mean_[i];
    mean_[i] += d * count / total;
    m2_[i] += m2[i] + d * d * count_ * count / total;
  }
  count_ = total;
  refreshCache();
}

void Normalizer::refreshCache() {
  const std::vector<double> var = variance();
  shift_.resize(mean_.size());
  scale_.resize(mean_.size());
  for (std::size_t i = 0; i < mean_.size(); ++i) {
    shift_[i] = static_cast<float>(mean_[i]);
    scale_[i] = static_cast<float>(1.0 / std::sqrt(var[i] + eps_));
  }
}

void Normalizer::normalize(std::span<const float> x, std::span<float> out) const {
  const auto c = static_cast<float>(clip_);
  for (std::size_t i = 0; i < shift_.size(); ++i) {
    out[i] = std::clamp((x[i] - shift_[i]) * scale_[i], -c, c);
  }
}

void Normalizer::chainGradient(std::span<const float> x, std::span<const float> grad_normalized,
                               std::span<float> out) const {
  const auto c = static_cast<float>(clip_);
  for (std::size_t i = 0; i < shift_.size(); ++i) {
    const float z = (x[i] - shift_[i]) * scale_[i];
    out[i] = (z > c || z < -c) ? 0.0f : grad_normalized[i] * scale_[i];
  }
}

void Normalizer::setState(double count, std::vector<double> mean, std::vector<double> m2,
                          double clip, double eps, bool frozen) {
  if (mean.size() != m2.size()) {
    throw std::invalid_argument("Normalizer: mean has " + std::to_string(mean.size()) +
                                " entries but m2 has " + std::to_string(m2.size()));
  }
  if (!(count >= 0.0) || !std::isfinite(count)) {
    throw std::invalid_argument("Normalizer: count must be finite and >= 0, got " +
                                std::to_string(count));
  }
  if (!(clip > 0.0) || !(eps > 0.0)) {
    throw std::invalid_argument("Normalizer: clip and eps must be > 0, got " +
                                std::to_string(clip) + ", " + std::to_string(eps));
  }
  for (std::size_t i = 0; i < mean.size(); ++i) {
    if (!std::isfinite(mean[i]) || !std::isfinite(m2[i]) || m2[i] < 0.0) {
      throw std::invalid_argument("Normalizer: feature " + std::to_string(i) +
                                  " has invalid statistics (mean " + std::to_string(mean[i]) +
                                  ", m2 " + std::to_string(m2[i]) + ")");
    }
  }
  count_ = count;
  mean_ = std::move(mean);
  m2_ = std::move(m2);
  clip_ = clip;
  eps_ = eps;
  frozen_ = frozen;
  refreshCache();
}

}  // namespace utm::policy
