// Generalised advantage estimation, GAE(lambda) (Schulman et al. 2016), over one episode.
//
// For steps t = T-1 down to 0, with V(s_T) = bootstrap_value:
//   delta_t = r_t + gamma * V(s_{t+1}) - V(s_t)
//   A_t     = delta_t + gamma * lambda * A_{t+1}     (A_T = 0)
//   R_t     = A_t + V(s_t)                           (the value target)
// lambda = 0 gives the one-step TD error A_t = delta_t; lambda = 1 gives the discounted
// Monte-Carlo return (bootstrapped from V(s_T)) minus V(s_t).
//
// Arithmetic is in float with gamma and gamma * lambda each rounded once from double, in the
// order written above (PpoTrainer::update relies on this for bit-identical training).
#pragma once

#include <span>

namespace utm::training {

/// Advantages and value targets of one episode of T = rewards.size() steps (T >= 0).
///   rewards[t]      reward of step t (env units after any reward scaling), finite
///   values[t]       V(s_t), the value estimate of the state step t acted in; size T
///   bootstrap_value V(s_T) of the state after the last step: 0 when the episode terminated
///                   (no future reward), V(final observation) when it was truncated by a
///                   time limit
///   gamma           discount factor, in [0, 1]
///   lambda          GAE lambda, in [0, 1]
///   advantages[t]   out: A_t; size T
///   returns[t]      out: R_t = A_t + V(s_t); size T
/// Sizes and ranges are the caller's contract (not checked). The outputs must not alias the
/// inputs.
void computeGae(std::span<const float> rewards, std::span<const float> values,
                float bootstrap_value, double gamma, double lambda, std::span<float> advantages,
                std::span<float> returns);

}  // namespace utm::training
