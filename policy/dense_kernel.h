// Affine layer of batched policy inference, y = W x + b over a batch of columns, in float.
//
// Two kernels compute it. kPortable is Eigen's matrix product in the build's instruction set
// (SSE2 on the portable x86-64 default). kAvx2 is a register-blocked AVX2 + FMA kernel (16
// rows x 6 columns per block, 8-row masked tails) compiled for that target only, so the binary
// still runs on any x86-64; bestDenseKernel() picks it at run time when the CPU has AVX2 and
// FMA. Both are deterministic (a fixed summation order per kernel), but they round differently:
// the same inputs give the same outputs on machines that pick the same kernel, and outputs that
// agree to float rounding (~1e-6 relative) otherwise.
#pragma once

namespace utm::policy {

enum class DenseKernel {
  kPortable,  ///< Eigen, the build's instruction set
  kAvx2,      ///< AVX2 + FMA; only where denseKernelAvailable(kAvx2)
};

/// True when `kernel` can run on this CPU (kPortable always; kAvx2 on x86-64 CPUs with AVX2
/// and FMA).
bool denseKernelAvailable(DenseKernel kernel);

/// The kernel batched inference uses, chosen once per process: the fastest available one, or
/// the one the environment variable UTM_DENSE_KERNEL names ("portable" or "avx2"; e.g.
/// "portable" to get the same policy outputs as a machine without AVX2). An unknown or
/// unavailable name is ignored with a warning on stderr.
DenseKernel bestDenseKernel();

/// Name of a kernel ("portable", "avx2").
const char* denseKernelName(DenseKernel kernel);

/// y = w x + b for every column: w is out x in, x is in x batch, y is out x batch, all
/// column-major and contiguous; b has `out` entries. out, in, batch >= 1; y must not overlap
/// w, b or x. `kernel` must be available (std::invalid_argument otherwise).
void denseAffine(const float* w, const float* b, int out, int in, const float* x, int batch,
                 float* y, DenseKernel kernel = bestDenseKernel());

/// y = tanh(w x + b), as denseAffine followed by an elementwise tanh: the kAvx2 kernel applies
/// policy::tanh8 (policy/avx2_tanh.h) before storing, kPortable Eigen's tanh afterwards (the
/// two agree to float rounding).
void denseAffineTanh(const float* w, const float* b, int out, int in, const float* x, int batch,
                     float* y, DenseKernel kernel = bestDenseKernel());

}  // namespace utm::policy
