// Inference-only forward pass of an IntruderSetNet<float> for fleet decisions: the same
// function as IntruderSetNet::forwardBatch (to float rounding), at a fraction of the cost.
//
// What it saves over forwardBatch (which training keeps, because backward needs its cache):
// - only the valid slots run through the encoder and the attention scorer (forwardBatch runs
//   all K slots of every sample, padding included);
// - the attention scorer's first layer is split, W [e ; own] = W_e e + W_o own, so the own-state
//   part is computed once per sample instead of once per slot;
// - every affine layer goes through policy::denseAffine, or denseAffineTanh for the tanh layers
//   (the AVX2 + FMA kernel where the CPU has it, tanh fused before the store), into buffers kept
//   in a SetNetWorkspace, so a warm call allocates nothing.
//
// Determinism: each output column depends on its own input column only, computed in the same
// order whatever the batch size and the column's position in it, with the AVX2 kernel. With the
// portable (Eigen) kernel the rounding can depend on the batch size, so callers that split a
// batch (FleetActor's chunks) keep the split fixed to stay identical at any thread count.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "policy/dense_kernel.h"
#include "policy/intruder_set_net.h"

namespace utm::policy {

/// Scratch of setNetInfer; one per thread. Buffers grow to the largest batch seen and stay.
struct SetNetWorkspace {
  Eigen::MatrixXf slots;         ///< I x V gathered valid slot features (V = valid slots)
  std::vector<int> owner;        ///< V: the sample of each valid slot
  std::vector<int> slot_index;   ///< V: its slot k
  Eigen::MatrixXf hidden;        ///< E x V, encoder hidden layer
  Eigen::MatrixXf embed;         ///< E x V, e_k
  Eigen::MatrixXf own;           ///< O x B own features
  Eigen::MatrixXf own_score;     ///< H x B, W_o own + b of the scorer's first layer
  Eigen::MatrixXf score_hidden;  ///< H x V
  Eigen::MatrixXf score;         ///< 1 x V
  Eigen::MatrixXf trunk_in;      ///< (O + E) x B, [own ; pooled]
  Eigen::MatrixXf ping, pong;    ///< trunk hidden layers
  Eigen::VectorXf zero_bias;     ///< H zeros (the split layer's embed part has no bias)
};

/// Forward of `net` on `in` (inputDim() x B, already normalised) with `mask` (maxIntruders() x
/// B, a slot is valid where > 0.5), B >= 1. Writes `logits` (outputDim() x B) and `attention`
/// (maxIntruders() x B: the softmax weights, 0 for padded slots, each column summing to 1 or all
/// 0 without a valid slot). Padded slots' features are never read, so NaN padding is harmless.
/// `kernel` must be available (denseAffine). Throws std::invalid_argument on mismatched sizes
/// or an empty network.
void setNetInfer(const IntruderSetNet<float>& net, const Eigen::Ref<const Eigen::MatrixXf>& in,
                 const Eigen::Ref<const Eigen::MatrixXf>& mask, Eigen::Ref<Eigen::MatrixXf> logits,
                 Eigen::Ref<Eigen::MatrixXf> attention, SetNetWorkspace& ws,
                 DenseKernel kernel = bestDenseKernel());

}  // namespace utm::policy
