#include "policy/packed_mlp.h"

#include <algorithm>
#include <stdexcept>

#include "policy/avx2_tanh.h"
#include "policy/dense_kernel.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define UTM_PACKED_HAVE_AVX2 1
#endif

namespace utm::policy {
namespace {

constexpr int kLanes = 8;          // floats per AVX2 register
constexpr int kMaxRegs = 8;        // registers per panel: 64 rows
constexpr std::size_t kAlign = 8;  // floats: every offset is 32-byte aligned

std::size_t roundUp(std::size_t n, std::size_t m) { return (n + m - 1) / m * m; }

#ifdef UTM_PACKED_HAVE_AVX2

// One panel of R registers (8 R rows): y = act(w x + b), w packed k-major (8 R floats per k).
// Fewer than 8 registers would leave the FMA latency exposed, so the inputs are dealt
// round-robin to U = ceil(8 / R) partial sums (the first starts from the bias), added at the
// end.
template <int R, bool kTanh>
__attribute__((target("avx2,fma"))) void panel(const float* w, const float* b, int in,
                                               const float* x, float* y) {
  constexpr int U = (kMaxRegs + R - 1) / R;
  __m256 acc[U][R];
#pragma GCC unroll 8
  for (int r = 0; r < R; ++r) {
    acc[0][r] = _mm256_load_ps(b + r * kLanes);
#pragma GCC unroll 8
    for (int u = 1; u < U; ++u) acc[u][r] = _mm256_setzero_ps();
  }
  int k = 0;
  for (; k + U <= in; k += U) {
#pragma GCC unroll 8
    for (int u = 0; u < U; ++u) {
      const __m256 xk = _mm256_broadcast_ss(x + k + u);
      const float* wk = w + static_cast<long>(k + u) * R * kLanes;
#pragma GCC unroll 8
      for (int r = 0; r < R; ++r) {
        acc[u][r] = _mm256_fmadd_ps(_mm256_load_ps(wk + r * kLanes), xk, acc[u][r]);
      }
    }
  }
  for (; k < in; ++k) {
    const __m256 xk = _mm256_broadcast_ss(x + k);
    const float* wk = w + static_cast<long>(k) * R * kLanes;
#pragma GCC unroll 8
    for (int r = 0; r < R; ++r) {
      acc[0][r] = _mm256_fmadd_ps(_mm256_load_ps(wk + r * kLanes), xk, acc[0][r]);
    }
  }
#pragma GCC unroll 8
  for (int r = 0; r < R; ++r) {
#pragma GCC unroll 8
    for (int u = 1; u < U; ++u) acc[0][r] = _mm256_add_ps(acc[0][r], acc[u][r]);
    _mm256_store_ps(y + r * kLanes, kTanh ? tanh8(acc[0][r]) : acc[0][r]);
  }
}

using PanelFn = void (*)(const float*, const float*, int, const float*, float*);

template <bool kTanh>
PanelFn panelFn(int regs) {
  switch (regs) {
    case 1:
      return panel<1, kTanh>;
    case 2:
      return panel<2, kTanh>;
    case 3:
      return panel<3, kTanh>;
    case 4:
      return panel<4, kTanh>;
    case 5:
      return panel<5, kTanh>;
    case 6:
      return panel<6, kTanh>;
    case 7:
      return panel<7, kTanh>;
    default:
      return panel<8, kTanh>;
  }
}

#endif  // UTM_PACKED_HAVE_AVX2

}  // namespace

PackedMlp::PackedMlp(const Mlp<float>& net) : sizes_(net.sizes()) {
  if (!denseKernelAvailable(DenseKernel::kAvx2)) {
    throw std::invalid_argument("PackedMlp: this CPU has no AVX2 + FMA");
  }
  if (net.numLayers() < 1) throw std::invalid_argument("PackedMlp: empty network");
  // Offsets first, then one buffer.
  std::size_t size = 0;
  for (int l = 0; l < net.numLayers(); ++l) {
    Layer layer;
    layer.in = sizes_[l];
    layer.out = sizes_[l + 1];
    for (int row = 0; row < layer.out; row += kMaxRegs * kLanes) {
      const int regs =
          std::min(kMaxRegs, static_cast<int>((layer.out - row + kLanes - 1) / kLanes));
      layer.panels.push_back({row, regs, size});
      size += static_cast<std::size_t>(layer.in) * regs * kLanes;
    }
    const std::size_t padded = roundUp(static_cast<std::size_t>(layer.out), kAlign);
    layer.bias = size;
    layer.act = size + padded;
    size += 2 * padded;
    layers_.push_back(std::move(layer));
  }
  buffer_.assign((size + 15) / 16, Block{});
  for (int l = 0; l < net.numLayers(); ++l) {
    const Layer& layer = layers_[l];
    const auto w = net.weight(l);
    const auto b = net.bias(l);
    for (const Panel& p : layer.panels) {
      float* dst = at(p.weights);
      for (int k = 0; k < layer.in; ++k) {
        for (int i = 0; i < p.regs * kLanes; ++i) {
          const int row = p.row + i;
          *dst++ = row < layer.out ? w(row, k) : 0.0f;
        }
      }
    }
    std::copy(b.data(), b.data() + layer.out, at(layer.bias));
  }
}

void PackedMlp::forward(std::span<const float> in, std::span<float> out) {
#ifdef UTM_PACKED_HAVE_AVX2
  const float* x = in.data();
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    const Layer& layer = layers_[l];
    const bool hidden = l + 1 < layers_.size();
    float* y = at(layer.act);
    for (const Panel& p : layer.panels) {
      const PanelFn fn = hidden ? panelFn<true>(p.regs) : panelFn<false>(p.regs);
      fn(at(p.weights), at(layer.bias) + p.row, layer.in, x, y + p.row);
    }
    x = y;
  }
  std::copy(x, x + outputDim(), out.begin());
#else
  (void)in;
  (void)out;
#endif
}

}  // namespace utm::policy
