// A non-learned reference evader for the Hero of the three-agent game: the yardstick of what
// the paper's six actions achieve against an interceptor of equal speed.
//
// Algorithm: the depth-limited minimax search of policy/evasion_search.h; the evader flies the
// search's best action.
//
// Cost per decision (Release, CPU time on the project's shared 2-core machine, the template in
// cruise with the Adversary 6 m ahead; tests/bench/reference_evader_bench.cc): depth 1 1.3 us,
// 2 10 us, 3 (default) 62 us, 4 0.51 ms, 5 4.3 ms; about x8 per ply after pruning.
#pragma once

#include "policy/controller.h"
#include "policy/evasion_search.h"

namespace utm::policy {

/// Hero/Friend controller: minimax evasion of the nearest Adversary along the nominal route.
class ReferenceEvader final : public Controller {
 public:
  /// Throws std::invalid_argument (naming the value) when a parameter is out of its range.
  explicit ReferenceEvader(const ReferenceEvaderParams& params = {});
  int act(const World& world, const SimState& state, int self, Rng& rng) override;

  /// The parameters in use.
  const ReferenceEvaderParams& params() const { return params_; }

 private:
  ReferenceEvaderParams params_;
};

}  // namespace utm::policy
