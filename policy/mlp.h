// Multi-layer perceptron for the policy and value networks (Eigen, templated on the scalar type).
//
// Architecture: sizes = {in, h1, ..., out}; every hidden layer is affine + tanh, the output
// layer is affine only (logits for the policy, a scalar for the value). The paper's nets are
// {obs_dim, 256, 128, 6} (policy) and {obs_dim, 256, 128, 1} (value).
//
// All parameters live in ONE flat, 16-element-aligned buffer (per layer: weight block, then bias
// block, each starting on a 16-element boundary, padding kept at zero). Gradients, Adam moments
// and gradient-norm clipping therefore work on plain spans with the same layout as params().
// Weight l is a column-major (sizes[l+1] x sizes[l]) matrix: out = W * in + b.
//
// Mlp<float> is the production type; Mlp<double> exists for finite-difference gradient checks.
// Batched data is column-major, features by batch (one column per sample).
//
// Ownership: an Mlp normally owns its buffer. Mlp::view() instead makes a network whose
// parameters live in external memory with the same layout, so a composite network (e.g.
// IntruderSetNet) can keep several Mlps in slices of ONE flat buffer. Copying any Mlp (owning or
// view) makes an owning deep copy; moving keeps the kind.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace utm::policy {

template <typename Scalar>
class Mlp {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using WeightMap = Eigen::Map<Matrix, Eigen::Aligned16>;
  using ConstWeightMap = Eigen::Map<const Matrix, Eigen::Aligned16>;
  using BiasMap = Eigen::Map<Vector, Eigen::Aligned16>;
  using ConstBiasMap = Eigen::Map<const Vector, Eigen::Aligned16>;

  /// Scratch for batch-1 calls (forward(), inputGradient()). Sized on first use; reusing one
  /// workspace per thread makes those calls allocation-free.
  struct Workspace {
    std::vector<Vector> act;  ///< act[l] = output of layer l (post-tanh for hidden layers)
    std::vector<Vector> grad;
  };

  /// Cache of a batched forward pass, needed by backward(). Reuse across calls of the same
  /// batch size to avoid reallocation.
  struct BatchCache {
    std::vector<Matrix> act;  ///< act[0] = input (in x B); act[l] = layer l output
    Matrix delta;             ///< backward scratch
    Matrix delta_prev;        ///< backward scratch
  };

  /// Empty network (numLayers() == 0); only useful as a placeholder to assign to.
  Mlp() = default;

  /// Zero-initialised network. `sizes` has >= 2 entries, each >= 1; throws
  /// std::invalid_argument otherwise.
  explicit Mlp(std::vector<int> sizes);

  /// Non-owning network of `sizes` over `buffer`, which must hold exactly paramCount(sizes)
  /// elements in the params() layout and be 16-byte aligned; the buffer must outlive the view
  /// (and its moved-to objects). Throws std::invalid_argument on a bad size or alignment.
  static Mlp view(std::vector<int> sizes, std::span<Scalar> buffer);
  /// Length of params() for a network of `sizes` (a multiple of 16; same rules as the
  /// constructor).
  static std::size_t paramCount(const std::vector<int>& sizes);

  Mlp(const Mlp& other);
  Mlp& operator=(const Mlp& other);
  /// Moves leave `other` empty (numLayers() == 0, no parameters).
  Mlp(Mlp&& other) noexcept;
  Mlp& operator=(Mlp&& other) noexcept;

  /// Orthogonally initialised network (like torch.nn.init.orthogonal_): each weight matrix is
  /// the Q factor of a QR decomposition of a standard-normal matrix (sign-corrected so the
  /// result is Haar-distributed), scaled by `hidden_gain` for hidden layers and `output_gain`
  /// for the output layer; biases are zero. Gains > 0. The same seed gives the same weights for
  /// float and double (initialisation is computed in double and rounded).
  static Mlp orthogonal(std::vector<int> sizes, double hidden_gain, double output_gain,
                        std::uint64_t seed);

  /// Layer widths {in, ..., out}.
  const std::vector<int>& sizes() const { return sizes_; }
  int inputDim() const { return sizes_.empty() ? 0 : sizes_.front(); }
  int outputDim() const { return sizes_.empty() ? 0 : sizes_.back(); }
  /// Number of affine layers (sizes().size() - 1).
  int numLayers() const { return sizes_.empty() ? 0 : static_cast<int>(sizes_.size()) - 1; }

  /// All parameters in the flat aligned layout described above (padding included).
  std::span<Scalar> params() { return {data_, size_}; }
  std::span<const Scalar> params() const { return {data_, size_}; }
  std::size_t numParams() const { return size_; }

  /// Weight matrix of layer l (sizes[l+1] x sizes[l]); 0 <= l < numLayers().
  WeightMap weight(int l) { return weightIn(data_, l); }
  ConstWeightMap weight(int l) const { return constWeightIn(data_, l); }
  /// Bias vector of layer l (sizes[l+1]).
  BiasMap bias(int l) { return biasIn(data_, l); }
  ConstBiasMap bias(int l) const { return constBiasIn(data_, l); }

  /// Views of layer l inside any buffer with the params() layout (e.g. a gradient buffer).
  WeightMap weightIn(Scalar* buffer, int l) const;
  ConstWeightMap constWeightIn(const Scalar* buffer, int l) const;
  BiasMap biasIn(Scalar* buffer, int l) const;
  ConstBiasMap constBiasIn(const Scalar* buffer, int l) const;

  /// Batch-1 forward: out = f(in). in.size() == inputDim(), out.size() == outputDim().
  /// Allocation-free once `ws` has been used with this network.
  void forward(std::span<const Scalar> in, std::span<Scalar> out, Workspace& ws) const;

  /// Batched forward of `in` (inputDim() x B, B >= 1); returns the output (outputDim() x B),
  /// which lives in `cache` until the next call with it.
  const Matrix& forwardBatch(const Eigen::Ref<const Matrix>& in, BatchCache& cache) const;

  /// Backward pass of the batch last run through forwardBatch(cache): given dL/dout
  /// (outputDim() x B), ADDS dL/dparams to `grad` (size numParams(), params() layout). If
  /// `grad_in` is non-null it receives dL/din (inputDim() x B).
  void backward(BatchCache& cache, const Eigen::Ref<const Matrix>& grad_out, std::span<Scalar> grad,
                Matrix* grad_in = nullptr) const;

  /// Input gradient for explainability: grad_in = d(sum_k w_k * out_k)/d(in) at `in`.
  /// With w = e_k this is d(out_k)/d(in); with w = e_a - softmax(out) it is
  /// d(log pi(a|in))/d(in). Sizes: in = inputDim(), out_weights = outputDim(),
  /// grad_in = inputDim(). Allocation-free once `ws` has been used.
  void inputGradient(std::span<const Scalar> in, std::span<const Scalar> out_weights,
                     std::span<Scalar> grad_in, Workspace& ws) const;

  /// Copy with another scalar type (e.g. float -> double for gradient checks).
  template <typename Other>
  Mlp<Other> cast() const {
    Mlp<Other> out(sizes_);
    for (int l = 0; l < numLayers(); ++l) {
      out.weight(l) = weight(l).template cast<Other>();
      out.bias(l) = bias(l).template cast<Other>();
    }
    return out;
  }

 private:
  void prepare(Workspace& ws) const;
  // Validates sizes_ and fills the offsets; returns the buffer length.
  std::size_t layOut();

  std::vector<int> sizes_;
  std::vector<std::size_t> weight_offset_;
  std::vector<std::size_t> bias_offset_;
  std::vector<Scalar, Eigen::aligned_allocator<Scalar>> params_;  ///< empty for a view
  Scalar* data_ = nullptr;  ///< params_.data() when owning, the external buffer for a view
  std::size_t size_ = 0;
};

extern template class Mlp<float>;
extern template class Mlp<double>;

/// The paper's hidden widths: obs -> 256 -> 128 -> out.
inline std::vector<int> paperSizes(int obs_dim, int out_dim) {
  return {obs_dim, 256, 128, out_dim};
}

}  // namespace utm::policy
