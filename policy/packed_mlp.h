// Batch-1 inference copy of an Mlp<float> for the AVX2 + FMA kernel: the single-decision path
// of policy::Actor.
//
// At construction every layer's weights are re-laid-out into row panels of up to 64 rows
// (eight 8-float registers; the last panel of a layer holds the remaining rows rounded up to a
// multiple of 8, zero-padded). A panel stores, for each input k in order, its rows' weights of
// column k contiguously, so forward() streams each weight exactly once, front to back, with no
// allocation. A panel of R registers accumulates w(r, k) * x(k) with one FMA each into
// ceil(8 / R) partial sums that take the inputs round-robin (eight independent FMA chains even
// for the 6-logit output layer; the first partial sum starts from the bias), adds them up, and
// for hidden layers applies tanh before storing. The tanh is Eigen 3.4's rational
// approximation as Eigen evaluates it with FMA (clamp at +-7.9988, identity below
// |x| < 4e-4).
//
// forward() agrees with Mlp::forward to float rounding (~1e-6 relative on the outputs; the
// summation order and the tanh's rounding differ). It needs
// denseKernelAvailable(DenseKernel::kAvx2); the constructor throws std::invalid_argument
// otherwise. A PackedMlp owns its copy of the weights: it does not see later changes to the
// source network.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "policy/mlp.h"

namespace utm::policy {

class PackedMlp {
 public:
  /// Packs `net` (numLayers() >= 1). Throws std::invalid_argument when the CPU lacks AVX2 + FMA.
  explicit PackedMlp(const Mlp<float>& net);

  int inputDim() const { return sizes_.front(); }
  int outputDim() const { return sizes_.back(); }

  /// out = net(in): in.size() == inputDim(), out.size() == outputDim(). Allocation-free;
  /// uses internal scratch, so one PackedMlp serves one thread at a time.
  void forward(std::span<const float> in, std::span<float> out);

 private:
  /// 64-byte aligned storage unit (operator new honours the alignment since C++17).
  struct alignas(64) Block {
    float v[16];
  };

  /// One panel: `regs` registers of 8 rows starting at row `row` of its layer.
  struct Panel {
    int row = 0;              ///< first row of the panel in its layer
    int regs = 0;             ///< 8-row registers, 1..8
    std::size_t weights = 0;  ///< offset of the panel's in x (8 * regs) weights in buffer_
  };

  /// One layer: panels, padded bias and padded output.
  struct Layer {
    int in = 0;                 ///< input width
    int out = 0;                ///< output width (unpadded)
    std::size_t bias = 0;       ///< offset of the bias (out rounded up to 8) in buffer_
    std::size_t act = 0;        ///< offset of the layer's output (same padding) in buffer_
    std::vector<Panel> panels;  ///< in row order
  };

  float* at(std::size_t offset) { return reinterpret_cast<float*>(buffer_.data()) + offset; }

  std::vector<int> sizes_;  ///< {in, h1, ..., out} as in Mlp::sizes()
  std::vector<Layer> layers_;
  std::vector<Block> buffer_;  ///< weights, biases and layer outputs, 32-byte aligned offsets
};

}  // namespace utm::policy
