#include "policy/packed_mlp.h"

#include <algorithm>
#include <stdexcept>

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

// Eigen 3.4's generic_fast_tanh_float as Eigen evaluates it with FMA (clamp at +-7.9988),
// eight lanes at once.
__attribute__((target("avx2,fma"))) inline __m256 tanh8(__m256 a) {
  const __m256 clamp = _mm256_set1_ps(7.99881172180175781f);
  const __m256 x =
      _mm256_max_ps(_mm256_min_ps(a, clamp), _mm256_sub_ps(_mm256_setzero_ps(), clamp));
  const __m256 abs_a = _mm256_andnot_ps(_mm256_set1_ps(-0.0f), a);
  const __m256 tiny = _mm256_cmp_ps(abs_a, _mm256_set1_ps(0.0004f), _CMP_LT_OQ);
  const __m256 x2 = _mm256_mul_ps(x, x);
  __m256 p = _mm256_fmadd_ps(x2, _mm256_set1_ps(-2.76076847742355e-16f),
                             _mm256_set1_ps(2.00018790482477e-13f));
  p = _mm256_fmadd_ps(x2, p, _mm256_set1_ps(-8.60467152213735e-11f));
  p = _mm256_fmadd_ps(x2, p, _mm256_set1_ps(5.12229709037114e-08f));
  p = _mm256_fmadd_ps(x2, p, _mm256_set1_ps(1.48572235717979e-05f));
  p = _mm256_fmadd_ps(x2, p, _mm256_set1_ps(6.37261928875436e-04f));
  p = _mm256_fmadd_ps(x2, p, _mm256_set1_ps(4.89352455891786e-03f));
  p = _mm256_mul_ps(x, p);
  __m256 q = _mm256_fmadd_ps(x2, _mm256_set1_ps(1.19825839466702e-06f),
                             _mm256_set1_ps(1.18534705686654e-04f));
  q = _mm256_fmadd_ps(x2, q, _mm256_set1_ps(2.26843463243900e-03f));
  q = _mm256_fmadd_ps(x2, q, _mm256_set1_ps(4.89352518554385e-03f));
  return _mm256_blendv_ps(_mm256_div_ps(p, q), x, tiny);
}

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
