#include "policy/intruder_set_net.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace utm::policy {
namespace {

void requirePositive(int value, const char* name) {
  if (value < 1) {
    throw std::invalid_argument(std::string("IntruderSetNet: ") + name + " is " +
                                std::to_string(value) + ", must be >= 1");
  }
}

std::vector<int> encoderSizes(const SetNetShape& s) { return {s.intruder_dim, s.embed, s.embed}; }
std::vector<int> attentionSizes(const SetNetShape& s) {
  return {s.embed + s.own_dim, s.attention_hidden, 1};
}
std::vector<int> trunkSizes(const SetNetShape& s) {
  std::vector<int> sizes{s.own_dim + s.embed};
  sizes.insert(sizes.end(), s.trunk.begin(), s.trunk.end());
  sizes.push_back(s.outputs);
  return sizes;
}

[[noreturn]] void badSize(const std::string& what, long rows, long cols, long want_rows,
                          long want_cols) {
  throw std::invalid_argument("IntruderSetNet: " + what + " is " + std::to_string(rows) + "x" +
                              std::to_string(cols) + ", expected " + std::to_string(want_rows) +
                              "x" + std::to_string(want_cols));
}

}  // namespace

template <typename Scalar>
IntruderSetNet<Scalar>::IntruderSetNet(SetNetShape shape) : shape_(std::move(shape)) {
  requirePositive(shape_.own_dim, "own_dim");
  requirePositive(shape_.intruder_dim, "intruder_dim");
  requirePositive(shape_.max_intruders, "max_intruders");
  requirePositive(shape_.embed, "embed");
  requirePositive(shape_.attention_hidden, "attention_hidden");
  requirePositive(shape_.outputs, "outputs");
  for (int w : shape_.trunk) requirePositive(w, "a trunk width");
  params_.assign(Mlp<Scalar>::paramCount(encoderSizes(shape_)) +
                     Mlp<Scalar>::paramCount(attentionSizes(shape_)) +
                     Mlp<Scalar>::paramCount(trunkSizes(shape_)),
                 Scalar(0));
  bindViews();
}

template <typename Scalar>
void IntruderSetNet<Scalar>::bindViews() {
  if (params_.empty()) {
    encoder_ = attention_ = trunk_ = Mlp<Scalar>();
    return;
  }
  const std::span<Scalar> all = params();
  const std::size_t ne = Mlp<Scalar>::paramCount(encoderSizes(shape_));
  const std::size_t na = Mlp<Scalar>::paramCount(attentionSizes(shape_));
  const std::size_t nt = Mlp<Scalar>::paramCount(trunkSizes(shape_));
  encoder_ = Mlp<Scalar>::view(encoderSizes(shape_), all.subspan(0, ne));
  attention_ = Mlp<Scalar>::view(attentionSizes(shape_), all.subspan(ne, na));
  trunk_ = Mlp<Scalar>::view(trunkSizes(shape_), all.subspan(ne + na, nt));
}

template <typename Scalar>
IntruderSetNet<Scalar>::IntruderSetNet(const IntruderSetNet& other)
    : shape_(other.shape_), params_(other.params_) {
  bindViews();
}

template <typename Scalar>
IntruderSetNet<Scalar>& IntruderSetNet<Scalar>::operator=(const IntruderSetNet& other) {
  if (this != &other) *this = IntruderSetNet(other);
  return *this;
}

template <typename Scalar>
IntruderSetNet<Scalar>::IntruderSetNet(IntruderSetNet&& other) noexcept {
  *this = std::move(other);
}

template <typename Scalar>
IntruderSetNet<Scalar>& IntruderSetNet<Scalar>::operator=(IntruderSetNet&& other) noexcept {
  if (this == &other) return *this;
  // Moving the vector transfers its buffer (stateless allocator), so the moved views stay valid.
  shape_ = std::exchange(other.shape_, SetNetShape{0, 0, 0, 0, 0, {}, 0});
  params_ = std::move(other.params_);
  encoder_ = std::move(other.encoder_);
  attention_ = std::move(other.attention_);
  trunk_ = std::move(other.trunk_);
  other.params_.clear();
  return *this;
}

template <typename Scalar>
IntruderSetNet<Scalar> IntruderSetNet<Scalar>::orthogonal(SetNetShape shape, double hidden_gain,
                                                          double output_gain, std::uint64_t seed) {
  IntruderSetNet net(std::move(shape));
  // One seed per part, spread by the golden-ratio increment so nearby seeds do not overlap.
  constexpr std::uint64_t kSpread = 0x9E3779B97F4A7C15ull;
  const auto fill = [](std::span<Scalar> dst, const Mlp<Scalar>& src) {
    std::copy(src.params().begin(), src.params().end(), dst.begin());
  };
  fill(net.encoderIn(net.params()),
       Mlp<Scalar>::orthogonal(encoderSizes(net.shape_), hidden_gain, hidden_gain, seed));
  fill(net.attentionIn(net.params()),
       Mlp<Scalar>::orthogonal(attentionSizes(net.shape_), hidden_gain, hidden_gain,
                               seed + kSpread));
  fill(net.trunkIn(net.params()), Mlp<Scalar>::orthogonal(trunkSizes(net.shape_), hidden_gain,
                                                          output_gain, seed + 2 * kSpread));
  return net;
}

template <typename Scalar>
const typename IntruderSetNet<Scalar>::Matrix& IntruderSetNet<Scalar>::forwardBatch(
    const Eigen::Ref<const Matrix>& in, const Eigen::Ref<const Matrix>& mask,
    BatchCache& cache) const {
  const int own = shape_.own_dim;
  const int idim = shape_.intruder_dim;
  const int k_max = shape_.max_intruders;
  const int embed = shape_.embed;
  const auto batch = in.cols();
  if (outputDim() == 0) throw std::invalid_argument("IntruderSetNet: empty network");
  if (in.rows() != inputDim() || batch < 1) {
    badSize("input", in.rows(), in.cols(), inputDim(), std::max<long>(batch, 1));
  }
  if (mask.rows() != k_max || mask.cols() != batch) {
    badSize("mask", mask.rows(), mask.cols(), k_max, batch);
  }
  const auto slots = k_max * batch;

  // Encoder: one batch over every slot of every sample (column k + K * b).
  cache.slots.resize(idim, slots);
  for (Eigen::Index b = 0; b < batch; ++b) {
    for (int k = 0; k < k_max; ++k) {
      auto col = cache.slots.col(b * k_max + k);
      if (mask(k, b) > Scalar(0.5)) {
        col = in.col(b).segment(own + k * idim, idim);
      } else {
        col.setZero();
      }
    }
  }
  cache.embed = encoder_.forwardBatch(cache.slots, cache.encoder).array().tanh();

  // Attention scores over [e_k ; own].
  cache.attention_in.resize(embed + own, slots);
  cache.attention_in.topRows(embed) = cache.embed;
  for (Eigen::Index b = 0; b < batch; ++b) {
    cache.attention_in.bottomRows(own).middleCols(b * k_max, k_max) =
        in.col(b).head(own).replicate(1, k_max);
  }
  const Matrix& score = attention_.forwardBatch(cache.attention_in, cache.attention);

  // Masked softmax and pooling, then the trunk over [own ; pooled].
  cache.weights.resize(k_max, batch);
  cache.trunk_in.resize(own + embed, batch);
  cache.trunk_in.topRows(own) = in.topRows(own);
  for (Eigen::Index b = 0; b < batch; ++b) {
    Scalar top = -std::numeric_limits<Scalar>::infinity();
    for (int k = 0; k < k_max; ++k) {
      if (mask(k, b) > Scalar(0.5)) top = std::max(top, score(0, b * k_max + k));
    }
    Scalar sum = 0;
    for (int k = 0; k < k_max; ++k) {
      const Scalar w = mask(k, b) > Scalar(0.5) ? std::exp(score(0, b * k_max + k) - top) : 0;
      cache.weights(k, b) = w;
      sum += w;
    }
    if (sum > 0) cache.weights.col(b) /= sum;
    cache.trunk_in.col(b).tail(embed).noalias() =
        cache.embed.middleCols(b * k_max, k_max) * cache.weights.col(b);
  }
  return trunk_.forwardBatch(cache.trunk_in, cache.trunk);
}

template <typename Scalar>
void IntruderSetNet<Scalar>::backward(BatchCache& cache, const Eigen::Ref<const Matrix>& grad_out,
                                      std::span<Scalar> grad, Matrix* grad_in) const {
  const int own = shape_.own_dim;
  const int idim = shape_.intruder_dim;
  const int k_max = shape_.max_intruders;
  const int embed = shape_.embed;
  const auto batch = cache.weights.cols();
  const auto slots = k_max * batch;
  if (grad_out.rows() != outputDim() || grad_out.cols() != batch) {
    badSize("grad_out", grad_out.rows(), grad_out.cols(), outputDim(), batch);
  }
  if (grad.size() != numParams()) {
    throw std::invalid_argument("IntruderSetNet: grad has " + std::to_string(grad.size()) +
                                " values, the network has " + std::to_string(numParams()));
  }

  trunk_.backward(cache.trunk, grad_out, trunkIn(grad), &cache.grad_trunk_in);

  // Through pooled = sum_k a_k e_k and the softmax: dL/de_k = a_k g, dL/da_k = e_k . g,
  // dL/ds_k = a_k (dL/da_k - sum_j a_j dL/da_j) (0 for padded slots, whose a_k is 0).
  cache.grad_embed.resize(embed, slots);
  cache.grad_score.resize(1, slots);
  for (Eigen::Index b = 0; b < batch; ++b) {
    const auto g = cache.grad_trunk_in.col(b).tail(embed);
    Scalar mean = 0;
    for (int k = 0; k < k_max; ++k) {
      const Eigen::Index j = b * k_max + k;
      cache.grad_score(0, j) = cache.embed.col(j).dot(g);
      mean += cache.weights(k, b) * cache.grad_score(0, j);
    }
    for (int k = 0; k < k_max; ++k) {
      const Eigen::Index j = b * k_max + k;
      const Scalar a = cache.weights(k, b);
      cache.grad_score(0, j) = a * (cache.grad_score(0, j) - mean);
      cache.grad_embed.col(j) = a * g;
    }
  }
  attention_.backward(cache.attention, cache.grad_score, attentionIn(grad),
                      &cache.grad_attention_in);
  cache.grad_embed += cache.grad_attention_in.topRows(embed);
  cache.grad_embed.array() *= Scalar(1) - cache.embed.array().square();  // through tanh
  encoder_.backward(cache.encoder, cache.grad_embed, encoderIn(grad),
                    grad_in != nullptr ? &cache.grad_slots : nullptr);
  if (grad_in == nullptr) return;

  grad_in->resize(inputDim(), batch);
  grad_in->topRows(own) = cache.grad_trunk_in.topRows(own);
  for (Eigen::Index b = 0; b < batch; ++b) {
    grad_in->col(b).head(own) +=
        cache.grad_attention_in.bottomRows(own).middleCols(b * k_max, k_max).rowwise().sum();
    // Padded slots: a_k = 0 and dL/ds_k = 0, so their columns of grad_slots are exactly 0.
    for (int k = 0; k < k_max; ++k) {
      grad_in->col(b).segment(own + k * idim, idim) = cache.grad_slots.col(b * k_max + k);
    }
  }
}

template class IntruderSetNet<float>;
template class IntruderSetNet<double>;

}  // namespace utm::policy
