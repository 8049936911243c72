#include "policy/dense_kernel.h"

#include <Eigen/Core>
#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <stdexcept>
#include <string>

#include "policy/avx2_tanh.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define UTM_DENSE_HAVE_AVX2 1
#endif

namespace utm::policy {
namespace {

void affinePortable(const float* w, const float* b, int out, int in, const float* x, int batch,
                    float* y, bool tanh_out) {
  const Eigen::Map<const Eigen::MatrixXf> wm(w, out, in);
  const Eigen::Map<const Eigen::VectorXf> bm(b, out);
  const Eigen::Map<const Eigen::MatrixXf> xm(x, in, batch);
  Eigen::Map<Eigen::MatrixXf> ym(y, out, batch);
  ym.noalias() = wm * xm;
  ym.colwise() += bm;
  if (tanh_out) ym = ym.array().tanh();
}

#ifdef UTM_DENSE_HAVE_AVX2

constexpr int kRows = 16;  // rows per full block: two 8-float registers
constexpr int kCols = 6;   // columns per block: 12 accumulators + 2 weights + 1 broadcast <= 16

// Rows [0, 16) of NC columns: w, b, y point at the block's first row, x at its first column.
// kTanh: y = tanh(w x + b).
template <int NC, bool kTanh>
__attribute__((target("avx2,fma"))) void block16(const float* w, const float* b, int out, int in,
                                                 const float* x, float* y) {
  __m256 lo[NC], hi[NC];
  const __m256 b_lo = _mm256_loadu_ps(b), b_hi = _mm256_loadu_ps(b + 8);
#pragma GCC unroll 6
  for (int c = 0; c < NC; ++c) {
    lo[c] = b_lo;
    hi[c] = b_hi;
  }
  for (int k = 0; k < in; ++k) {
    const float* wk = w + static_cast<long>(k) * out;
    const __m256 w_lo = _mm256_loadu_ps(wk), w_hi = _mm256_loadu_ps(wk + 8);
#pragma GCC unroll 6
    for (int c = 0; c < NC; ++c) {
      const __m256 xv = _mm256_broadcast_ss(x + static_cast<long>(c) * in + k);
      lo[c] = _mm256_fmadd_ps(w_lo, xv, lo[c]);
      hi[c] = _mm256_fmadd_ps(w_hi, xv, hi[c]);
    }
  }
#pragma GCC unroll 6
  for (int c = 0; c < NC; ++c) {
    _mm256_storeu_ps(y + static_cast<long>(c) * out, kTanh ? tanh8(lo[c]) : lo[c]);
    _mm256_storeu_ps(y + static_cast<long>(c) * out + 8, kTanh ? tanh8(hi[c]) : hi[c]);
  }
}

// Rows [0, rows) (1 <= rows <= 8) of NC columns, through masked loads and stores.
template <int NC, bool kTanh>
__attribute__((target("avx2,fma"))) void block8Masked(const float* w, const float* b, int out,
                                                      int in, const float* x, float* y, int rows) {
  alignas(32) int lanes[8];
  for (int r = 0; r < 8; ++r) lanes[r] = r < rows ? -1 : 0;
  const __m256i mask = _mm256_load_si256(reinterpret_cast<const __m256i*>(lanes));
  __m256 acc[NC];
  const __m256 bv = _mm256_maskload_ps(b, mask);
#pragma GCC unroll 6
  for (int c = 0; c < NC; ++c) acc[c] = bv;
  for (int k = 0; k < in; ++k) {
    const __m256 wv = _mm256_maskload_ps(w + static_cast<long>(k) * out, mask);
#pragma GCC unroll 6
    for (int c = 0; c < NC; ++c) {
      acc[c] = _mm256_fmadd_ps(wv, _mm256_broadcast_ss(x + static_cast<long>(c) * in + k), acc[c]);
    }
  }
#pragma GCC unroll 6
  for (int c = 0; c < NC; ++c) {
    _mm256_maskstore_ps(y + static_cast<long>(c) * out, mask, kTanh ? tanh8(acc[c]) : acc[c]);
  }
}

// All rows of NC columns.
template <int NC, bool kTanh>
__attribute__((target("avx2,fma"))) void columns(const float* w, const float* b, int out, int in,
                                                 const float* x, float* y) {
  int r = 0;
  for (; r + kRows <= out; r += kRows) block16<NC, kTanh>(w + r, b + r, out, in, x, y + r);
  for (; r < out; r += 8) {
    block8Masked<NC, kTanh>(w + r, b + r, out, in, x, y + r, std::min(8, out - r));
  }
}

template <bool kTanh>
void affineAvx2(const float* w, const float* b, int out, int in, const float* x, int batch,
                float* y) {
  for (int j = 0; j < batch; j += kCols) {
    const float* xj = x + static_cast<long>(j) * in;
    float* yj = y + static_cast<long>(j) * out;
    switch (std::min(kCols, batch - j)) {
      case 6:
        columns<6, kTanh>(w, b, out, in, xj, yj);
        break;
      case 5:
        columns<5, kTanh>(w, b, out, in, xj, yj);
        break;
      case 4:
        columns<4, kTanh>(w, b, out, in, xj, yj);
        break;
      case 3:
        columns<3, kTanh>(w, b, out, in, xj, yj);
        break;
      case 2:
        columns<2, kTanh>(w, b, out, in, xj, yj);
        break;
      default:
        columns<1, kTanh>(w, b, out, in, xj, yj);
        break;
    }
  }
}

#endif  // UTM_DENSE_HAVE_AVX2

}  // namespace

bool denseKernelAvailable(DenseKernel kernel) {
  switch (kernel) {
    case DenseKernel::kPortable:
      return true;
    case DenseKernel::kAvx2:
#ifdef UTM_DENSE_HAVE_AVX2
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
      return false;
#endif
  }
  return false;
}

DenseKernel bestDenseKernel() {
  static const DenseKernel best = [] {
    const DenseKernel fastest =
        denseKernelAvailable(DenseKernel::kAvx2) ? DenseKernel::kAvx2 : DenseKernel::kPortable;
    const char* env = std::getenv("UTM_DENSE_KERNEL");
    if (env == nullptr || *env == '\0') return fastest;
    const std::string want(env);
    if (want == "portable") return DenseKernel::kPortable;
    if (want == "avx2" && denseKernelAvailable(DenseKernel::kAvx2)) return DenseKernel::kAvx2;
    std::cerr << "warning: UTM_DENSE_KERNEL=" << want << " is not an available kernel "
              << "(portable, avx2 with AVX2 + FMA); using " << denseKernelName(fastest) << "\n";
    return fastest;
  }();
  return best;
}

const char* denseKernelName(DenseKernel kernel) {
  return kernel == DenseKernel::kAvx2 ? "avx2" : "portable";
}

namespace {

void checkedAffine(const float* w, const float* b, int out, int in, const float* x, int batch,
                   float* y, DenseKernel kernel, bool tanh_out) {
  if (out < 1 || in < 1 || batch < 1) {
    throw std::invalid_argument("denseAffine: sizes must be >= 1");
  }
  if (!denseKernelAvailable(kernel)) {
    throw std::invalid_argument(std::string("denseAffine: kernel ") + denseKernelName(kernel) +
                                " is not available on this CPU");
  }
#ifdef UTM_DENSE_HAVE_AVX2
  if (kernel == DenseKernel::kAvx2) {
    if (tanh_out) {
      affineAvx2<true>(w, b, out, in, x, batch, y);
    } else {
      affineAvx2<false>(w, b, out, in, x, batch, y);
    }
    return;
  }
#endif
  affinePortable(w, b, out, in, x, batch, y, tanh_out);
}

}  // namespace

void denseAffine(const float* w, const float* b, int out, int in, const float* x, int batch,
                 float* y, DenseKernel kernel) {
  checkedAffine(w, b, out, in, x, batch, y, kernel, false);
}

void denseAffineTanh(const float* w, const float* b, int out, int in, const float* x, int batch,
                     float* y, DenseKernel kernel) {
  checkedAffine(w, b, out, in, x, batch, y, kernel, true);
}

}  // namespace utm::policy
