// Running observation normaliser: per-feature mean and variance (parallel/Welford merge, kept in
// double), normalised value (x - mean) / sqrt(var + eps) clipped to +-clip. Training updates the
// statistics; freeze() stops updates so a shipped policy always sees the same transform (the
// frozen statistics are stored in the checkpoint).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace utm::policy {

class Normalizer {
 public:
  /// Empty normaliser (dim() == 0); normalize() is then invalid.
  Normalizer() = default;
  /// `dim` >= 1 features; `clip` > 0 bounds the normalised value; `eps` > 0 is added to the
  /// variance. Starts with count 0, mean 0, variance 1 (identity transform).
  explicit Normalizer(int dim, double clip = 10.0, double eps = 1e-8);

  int dim() const { return static_cast<int>(mean_.size()); }
  double clip() const { return clip_; }
  double eps() const { return eps_; }
  /// Number of samples merged so far.
  double count() const { return count_; }
  const std::vector<double>& mean() const { return mean_; }
  /// Population variance per feature (1 for every feature until count() >= 2).
  std::vector<double> variance() const;
  /// Sum of squared deviations per feature (Welford's M2).
  const std::vector<double>& m2() const { return m2_; }
  bool frozen() const { return frozen_; }

  /// Stops (true) or resumes (false) statistics updates.
  void setFrozen(bool frozen) { frozen_ = frozen; }
  void freeze() { frozen_ = true; }

  /// Merges one sample (x.size() == dim()); no-op while frozen.
  void update(std::span<const float> x);
  /// Merges a batch summarised by (count, mean, m2) (Chan et al. parallel merge); no-op while
  /// frozen. Sizes == dim(), count >= 0.
  void merge(double count, std::span<const double> mean, std::span<const double> m2);

  /// out = clip((x - mean) / sqrt(var + eps)); sizes == dim(); out may alias x.
  void normalize(std::span<const float> x, std::span<float> out) const;
  /// Chain rule through normalize(): given dF/d(normalised) at raw input x, writes dF/dx
  /// (0 for features clipped at +-clip). Sizes == dim(); out may alias grad_normalized.
  void chainGradient(std::span<const float> x, std::span<const float> grad_normalized,
                     std::span<float> out) const;

  /// Replaces the whole state (used by checkpoint loading). Sizes == dim of the new state;
  /// counts/m2 >= 0, clip > 0, eps > 0; throws std::invalid_argument otherwise.
  void setState(double count, std::vector<double> mean, std::vector<double> m2, double clip,
                double eps, bool frozen);

 private:
  void refreshCache();

  double count_ = 0.0;
  std::vector<double> mean_;
  std::vector<double> m2_;
  double clip_ = 10.0;
  double eps_ = 1e-8;
  bool frozen_ = false;
  // float copies for the per-step transform.
  std::vector<float> shift_;
  std::vector<float> scale_;
};

}  // namespace utm::policy
