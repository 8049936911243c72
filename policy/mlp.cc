#include "policy/mlp.h"

#include <Eigen/QR>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>

#include "utm/rng.h"

namespace utm::policy {
namespace {

constexpr std::size_t kAlign = 16;  // elements

std::size_t roundUp(std::size_t n) { return (n + kAlign - 1) / kAlign * kAlign; }

// Orthogonal (rows x cols) matrix with the given gain, computed in double.
Eigen::MatrixXd orthogonalMatrix(int rows, int cols, double gain, utm::Rng& rng) {
  const bool transpose = rows < cols;
  const int r = transpose ? cols : rows;
  const int c = transpose ? rows : cols;
  Eigen::MatrixXd a(r, c);
  for (int j = 0; j < c; ++j) {
    for (int i = 0; i < r; ++i) a(i, j) = rng.normal();
  }
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(r, c);
  const Eigen::MatrixXd rmat = qr.matrixQR().topRows(c).template triangularView<Eigen::Upper>();
  for (int j = 0; j < c; ++j) {
    if (rmat(j, j) < 0.0) q.col(j) *= -1.0;
  }
  Eigen::MatrixXd w = transpose ? Eigen::MatrixXd(q.transpose()) : q;
  return gain * w;
}

}  // namespace

template <typename Scalar>
std::size_t Mlp<Scalar>::layOut() {
  if (sizes_.size() < 2) {
    throw std::invalid_argument("Mlp: need at least 2 layer sizes, got " +
                                std::to_string(sizes_.size()));
  }
  std::size_t offset = 0;
  for (std::size_t l = 0; l < sizes_.size(); ++l) {
    if (sizes_[l] < 1) {
      throw std::invalid_argument("Mlp: layer size " + std::to_string(l) + " is " +
                                  std::to_string(sizes_[l]) + ", must be >= 1");
    }
  }
  weight_offset_.clear();
  bias_offset_.clear();
  for (std::size_t l = 0; l + 1 < sizes_.size(); ++l) {
    const auto in = static_cast<std::size_t>(sizes_[l]);
    const auto out = static_cast<std::size_t>(sizes_[l + 1]);
    weight_offset_.push_back(offset);
    offset = roundUp(offset + in * out);
    bias_offset_.push_back(offset);
    offset = roundUp(offset + out);
  }
  return offset;
}

template <typename Scalar>
Mlp<Scalar>::Mlp(std::vector<int> sizes) : sizes_(std::move(sizes)) {
  params_.assign(layOut(), Scalar(0));
  data_ = params_.data();
  size_ = params_.size();
}

template <typename Scalar>
Mlp<Scalar> Mlp<Scalar>::view(std::vector<int> sizes, std::span<Scalar> buffer) {
  Mlp net;
  net.sizes_ = std::move(sizes);
  const std::size_t need = net.layOut();
  if (buffer.size() != need) {
    throw std::invalid_argument("Mlp::view: buffer has " + std::to_string(buffer.size()) +
                                " elements, the network needs " + std::to_string(need));
  }
  if (reinterpret_cast<std::uintptr_t>(buffer.data()) % 16 != 0) {
    throw std::invalid_argument("Mlp::view: buffer is not 16-byte aligned");
  }
  net.data_ = buffer.data();
  net.size_ = need;
  return net;
}

template <typename Scalar>
std::size_t Mlp<Scalar>::paramCount(const std::vector<int>& sizes) {
  Mlp net;
  net.sizes_ = sizes;
  return net.layOut();
}

template <typename Scalar>
Mlp<Scalar>::Mlp(const Mlp& other)
    : sizes_(other.sizes_),
      weight_offset_(other.weight_offset_),
      bias_offset_(other.bias_offset_),
      params_(other.data_, other.data_ + other.size_),
      data_(params_.data()),
      size_(params_.size()) {}

template <typename Scalar>
Mlp<Scalar>& Mlp<Scalar>::operator=(const Mlp& other) {
  if (this != &other) *this = Mlp(other);
  return *this;
}

template <typename Scalar>
Mlp<Scalar>::Mlp(Mlp&& other) noexcept {
  *this = std::move(other);
}

template <typename Scalar>
Mlp<Scalar>& Mlp<Scalar>::operator=(Mlp&& other) noexcept {
  if (this == &other) return *this;
  sizes_ = std::move(other.sizes_);
  weight_offset_ = std::move(other.weight_offset_);
  bias_offset_ = std::move(other.bias_offset_);
  params_ = std::move(other.params_);  // transfers the buffer: the allocator is stateless
  data_ = params_.empty() ? other.data_ : params_.data();
  size_ = other.size_;
  other.sizes_.clear();
  other.weight_offset_.clear();
  other.bias_offset_.clear();
  other.params_.clear();
  other.data_ = nullptr;
  other.size_ = 0;
  return *this;
}

template <typename Scalar>
Mlp<Scalar> Mlp<Scalar>::orthogonal(std::vector<int> sizes, double hidden_gain, double output_gain,
                                    std::uint64_t seed) {
  if (!(hidden_gain > 0.0) || !(output_gain > 0.0)) {
    throw std::invalid_argument("Mlp::orthogonal: gains must be > 0, got " +
                                std::to_string(hidden_gain) + " and " +
                                std::to_string(output_gain));
  }
  Mlp net(std::move(sizes));
  utm::Rng rng(seed);
  for (int l = 0; l < net.numLayers(); ++l) {
    const double gain = (l + 1 == net.numLayers()) ? output_gain : hidden_gain;
    net.weight(l) =
        orthogonalMatrix(net.sizes_[l + 1], net.sizes_[l], gain, rng).template cast<Scalar>();
  }
  return net;
}

template <typename Scalar>
typename Mlp<Scalar>::WeightMap Mlp<Scalar>::weightIn(Scalar* buffer, int l) const {
  return WeightMap(buffer + weight_offset_[l], sizes_[l + 1], sizes_[l]);
}
template <typename Scalar>
typename Mlp<Scalar>::ConstWeightMap Mlp<Scalar>::constWeightIn(const Scalar* buffer, int l) const {
  return ConstWeightMap(buffer + weight_offset_[l], sizes_[l + 1], sizes_[l]);
}
template <typename Scalar>
typename Mlp<Scalar>::BiasMap Mlp<Scalar>::biasIn(Scalar* buffer, int l) const {
  return BiasMap(buffer + bias_offset_[l], sizes_[l + 1]);
}
template <typename Scalar>
typename Mlp<Scalar>::ConstBiasMap Mlp<Scalar>::constBiasIn(const Scalar* buffer, int l) const {
  return ConstBiasMap(buffer + bias_offset_[l], sizes_[l + 1]);
}

template <typename Scalar>
void Mlp<Scalar>::prepare(Workspace& ws) const {
  const auto n = static_cast<std::size_t>(numLayers());
  bool fits = ws.act.size() == n + 1 && ws.grad.size() == n + 1;
  for (std::size_t l = 0; fits && l <= n; ++l) fits = ws.act[l].size() == sizes_[l];
  if (fits) return;
  ws.act.resize(n + 1);
  ws.grad.resize(n + 1);
  for (std::size_t l = 0; l <= n; ++l) {
    ws.act[l].setZero(sizes_[l]);
    ws.grad[l].setZero(sizes_[l]);
  }
}

template <typename Scalar>
void Mlp<Scalar>::forward(std::span<const Scalar> in, std::span<Scalar> out, Workspace& ws) const {
  prepare(ws);
  const int n = numLayers();
  Eigen::Map<const Vector> x(in.data(), sizes_[0]);
  Eigen::Map<Vector> y(out.data(), sizes_[n]);
  if (n == 1) {
    y.noalias() = weight(0) * x;
    y += bias(0);
    return;
  }
  // Bias added first, tanh in a separate pass: measured ~3x faster than the fused expression.
  ws.act[1].noalias() = weight(0) * x;
  ws.act[1] += bias(0);
  ws.act[1] = ws.act[1].array().tanh();
  for (int l = 1; l + 1 < n; ++l) {
    ws.act[l + 1].noalias() = weight(l) * ws.act[l];
    ws.act[l + 1] += bias(l);
    ws.act[l + 1] = ws.act[l + 1].array().tanh();
  }
  y.noalias() = weight(n - 1) * ws.act[n - 1];
  y += bias(n - 1);
}

template <typename Scalar>
const typename Mlp<Scalar>::Matrix& Mlp<Scalar>::forwardBatch(const Eigen::Ref<const Matrix>& in,
                                                              BatchCache& cache) const {
  const int n = numLayers();
  cache.act.resize(static_cast<std::size_t>(n) + 1);
  cache.act[0] = in;
  for (int l = 0; l < n; ++l) {
    Matrix& a = cache.act[l + 1];
    a.resize(sizes_[l + 1], in.cols());
    a.noalias() = weight(l) * cache.act[l];
    a.colwise() += bias(l);
    if (l + 1 < n) a = a.array().tanh();
  }
  return cache.act[n];
}

template <typename Scalar>
void Mlp<Scalar>::backward(BatchCache& cache, const Eigen::Ref<const Matrix>& grad_out,
                           std::span<Scalar> grad, Matrix* grad_in) const {
  const int n = numLayers();
  cache.delta = grad_out;
  for (int l = n - 1; l >= 0; --l) {
    weightIn(grad.data(), l).noalias() += cache.delta * cache.act[l].transpose();
    biasIn(grad.data(), l) += cache.delta.rowwise().sum();
    if (l == 0 && grad_in == nullptr) break;
    cache.delta_prev.resize(sizes_[l], cache.delta.cols());
    cache.delta_prev.noalias() = weight(l).transpose() * cache.delta;
    if (l > 0) {
      // tanh'(z) = 1 - tanh(z)^2, with act[l] = tanh(z).
      cache.delta_prev.array() *= Scalar(1) - cache.act[l].array().square();
    }
    cache.delta.swap(cache.delta_prev);
  }
  if (grad_in != nullptr) *grad_in = cache.delta;
}

template <typename Scalar>
void Mlp<Scalar>::inputGradient(std::span<const Scalar> in, std::span<const Scalar> out_weights,
                                std::span<Scalar> grad_in, Workspace& ws) const {
  prepare(ws);
  const int n = numLayers();
  // Forward, keeping every activation.
  ws.act[0] = Eigen::Map<const Vector>(in.data(), sizes_[0]);
  for (int l = 0; l < n; ++l) {
    ws.act[l + 1].noalias() = weight(l) * ws.act[l];
    ws.act[l + 1] += bias(l);
    if (l + 1 < n) ws.act[l + 1] = ws.act[l + 1].array().tanh();
  }
  // Backward of the scalar sum_k w_k out_k.
  ws.grad[n] = Eigen::Map<const Vector>(out_weights.data(), sizes_[n]);
  for (int l = n - 1; l >= 0; --l) {
    ws.grad[l].noalias() = weight(l).transpose() * ws.grad[l + 1];
    if (l > 0) ws.grad[l].array() *= Scalar(1) - ws.act[l].array().square();
  }
  Eigen::Map<Vector>(grad_in.data(), sizes_[0]) = ws.grad[0];
}

template class Mlp<float>;
template class Mlp<double>;

}  // namespace utm::policy
