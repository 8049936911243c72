// Permutation-invariant policy/value network over a padded, masked set of intruders (Eigen,
// templated on the scalar type like Mlp). A dense-traffic drone observes its own state plus up
// to K intruders; the network's output does not depend on the order of the intruder slots.
//
// Input (one column per sample, column-major, like Mlp batches):
//   in   D x B, D = own_dim + K * intruder_dim: rows [0, own_dim) are the drone's own features,
//        slot k (0 <= k < K) occupies rows [own_dim + k * intruder_dim, own_dim + (k+1) *
//        intruder_dim);
//   mask K x B, 1 where the slot holds a real intruder, 0 for padding (an entry > 0.5 counts as
//        valid). Valid slots need not be contiguous; an all-zero column (no intruder) is legal.
//   Padded slots' features are ignored (replaced by zeros before the encoder, so even NaN
//   padding is harmless).
//
// Architecture (O = own_dim, I = intruder_dim, E = embed, x_k = slot k's features):
//   encoder     e_k = tanh(phi(x_k)), phi = Mlp {I, E, E} (tanh hidden, affine output), the
//               same weights for every slot, so e_k in (-1, 1)^E;
//   attention   s_k = att([e_k ; own]), att = Mlp {E + O, attention_hidden, 1};
//               a = masked softmax of s over the valid slots (a_k = 0 for padded slots, sum 1
//               when at least one slot is valid, all 0 when none);
//               pooled = sum_k a_k e_k (E; 0 when no slot is valid);
//   trunk       out = trunk([own ; pooled]), trunk = Mlp {O + E, trunk..., outputs} (tanh
//               hidden, affine output: logits or the value).
// Permuting the valid slots (with the mask) permutes a and leaves pooled and out unchanged.
//
// Parameters: ONE flat buffer, params() = [encoder | attention | trunk], each part in its Mlp's
// params() layout (16-element aligned blocks, padding zero). The three Mlps are non-owning views
// (Mlp::view) over their slices, so Adam, gradient clipping and gradients work on one span with
// no copying per step; copying an IntruderSetNet copies the buffer and rebinds the views.
//
// Cost: forwardBatch runs the encoder and the attention net each as ONE Mlp batch over K * B
// columns and the trunk over B columns; the per-sample work (gather, softmax, pooling) is
// allocation-free once a BatchCache has seen the batch size.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "policy/mlp.h"

namespace utm::policy {

/// Sizes of an IntruderSetNet.
struct SetNetShape {
  int own_dim = 0;                      ///< O, own-state features, >= 1
  int intruder_dim = 0;                 ///< I, features per intruder slot, >= 1
  int max_intruders = 0;                ///< K, intruder slots, >= 1
  int embed = 64;                       ///< E, per-intruder embedding width, >= 1
  int attention_hidden = 32;            ///< hidden width of the attention scorer, >= 1
  std::vector<int> trunk = {256, 128};  ///< trunk hidden widths (may be empty), each >= 1
  int outputs = 0;                      ///< logits (policy) or 1 (value), >= 1

  /// Input rows D = own_dim + max_intruders * intruder_dim.
  int inputDim() const { return own_dim + max_intruders * intruder_dim; }
  bool operator==(const SetNetShape&) const = default;
};

template <typename Scalar>
class IntruderSetNet {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

  /// Cache of one forwardBatch, needed by backward() and attention(). Reuse it across calls to
  /// avoid reallocation (one per thread). K = max_intruders, KB = K * B; column k + K * b of the
  /// K * B matrices is slot k of sample b.
  struct BatchCache {
    Matrix slots;                                ///< I x KB gathered slot features (padded = 0)
    typename Mlp<Scalar>::BatchCache encoder;    ///< phi over the KB slots
    Matrix embed;                                ///< E x KB, e_k = tanh(phi(x_k))
    Matrix attention_in;                         ///< (E + O) x KB, [e_k ; own]
    typename Mlp<Scalar>::BatchCache attention;  ///< scorer over the KB slots
    Matrix weights;                              ///< K x B attention weights a
    Matrix trunk_in;                             ///< (O + E) x B, [own ; pooled]
    typename Mlp<Scalar>::BatchCache trunk;      ///< trunk over the B samples
    Matrix grad_trunk_in;                        ///< backward scratch, (O + E) x B
    Matrix grad_score;                           ///< backward scratch, 1 x KB
    Matrix grad_attention_in;                    ///< backward scratch, (E + O) x KB
    Matrix grad_embed;                           ///< backward scratch, E x KB
    Matrix grad_slots;                           ///< backward scratch, I x KB
  };

  /// Empty network (outputDim() == 0); only useful as a placeholder to assign to.
  IntruderSetNet() = default;
  /// Zero-initialised network of `shape`; throws std::invalid_argument for a size < 1.
  explicit IntruderSetNet(SetNetShape shape);

  IntruderSetNet(const IntruderSetNet& other);
  IntruderSetNet& operator=(const IntruderSetNet& other);
  /// Moves leave `other` empty.
  IntruderSetNet(IntruderSetNet&& other) noexcept;
  IntruderSetNet& operator=(IntruderSetNet&& other) noexcept;

  /// Orthogonally initialised network (Mlp::orthogonal for each part, biases zero): every
  /// layer gets `hidden_gain` except the trunk's last layer, which gets `output_gain`. Gains
  /// > 0. Deterministic per seed, and the same for float and double.
  static IntruderSetNet orthogonal(SetNetShape shape, double hidden_gain, double output_gain,
                                   std::uint64_t seed);

  const SetNetShape& shape() const { return shape_; }
  /// D = own_dim + max_intruders * intruder_dim (0 for an empty network).
  int inputDim() const { return shape_.inputDim(); }
  int outputDim() const { return shape_.outputs; }
  int maxIntruders() const { return shape_.max_intruders; }

  /// All parameters, [encoder | attention | trunk] (see the file comment).
  std::span<Scalar> params() { return {params_.data(), params_.size()}; }
  std::span<const Scalar> params() const { return {params_.data(), params_.size()}; }
  std::size_t numParams() const { return params_.size(); }

  /// The three parts (views over slices of params()), e.g. for serialisation.
  const Mlp<Scalar>& encoder() const { return encoder_; }
  const Mlp<Scalar>& attentionNet() const { return attention_; }
  const Mlp<Scalar>& trunk() const { return trunk_; }
  /// Slices of any buffer with the params() layout (e.g. params() or a gradient) holding one
  /// part, in that part's Mlp params() layout. buffer.size() == numParams().
  template <typename T>
  std::span<T> encoderIn(std::span<T> buffer) const {
    return buffer.subspan(0, encoder_.numParams());
  }
  template <typename T>
  std::span<T> attentionIn(std::span<T> buffer) const {
    return buffer.subspan(encoder_.numParams(), attention_.numParams());
  }
  template <typename T>
  std::span<T> trunkIn(std::span<T> buffer) const {
    return buffer.subspan(encoder_.numParams() + attention_.numParams(), trunk_.numParams());
  }

  /// Batched forward: `in` is inputDim() x B, `mask` is maxIntruders() x B (B >= 1). Returns the
  /// output (outputDim() x B), which lives in `cache` until its next use.
  const Matrix& forwardBatch(const Eigen::Ref<const Matrix>& in,
                             const Eigen::Ref<const Matrix>& mask, BatchCache& cache) const;

  /// Attention weights of the last forwardBatch(cache) (maxIntruders() x B): which intruder drove
  /// each decision. 0 for padded slots; each column sums to 1 (or is all 0 without intruders).
  const Matrix& attention(const BatchCache& cache) const { return cache.weights; }

  /// Backward pass of the batch last run through forwardBatch(cache): given dL/dout
  /// (outputDim() x B), ADDS dL/dparams to `grad` (size numParams(), params() layout). If
  /// `grad_in` is non-null it receives dL/din (inputDim() x B); padded slots' rows are 0.
  void backward(BatchCache& cache, const Eigen::Ref<const Matrix>& grad_out, std::span<Scalar> grad,
                Matrix* grad_in = nullptr) const;

  /// Copy with another scalar type (e.g. float -> double for gradient checks).
  template <typename Other>
  IntruderSetNet<Other> cast() const {
    IntruderSetNet<Other> out(shape_);
    const auto src = params();
    const auto dst = out.params();
    for (std::size_t i = 0; i < src.size(); ++i) dst[i] = static_cast<Other>(src[i]);
    return out;
  }

 private:
  void bindViews();

  SetNetShape shape_{0, 0, 0, 0, 0, {}, 0};
  std::vector<Scalar, Eigen::aligned_allocator<Scalar>> params_;
  Mlp<Scalar> encoder_;    ///< view, {I, E, E}
  Mlp<Scalar> attention_;  ///< view, {E + O, attention_hidden, 1}
  Mlp<Scalar> trunk_;      ///< view, {O + E, trunk..., outputs}
};

extern template class IntruderSetNet<float>;
extern template class IntruderSetNet<double>;

}  // namespace utm::policy
