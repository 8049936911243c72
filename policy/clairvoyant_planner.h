// A clairvoyant rollout planner for the Hero of the three-agent game: a yardstick of what the
// paper's six actions can achieve against a *known* opponent. It complements the reference
// evader (which assumes a worst-case Adversary) and any learned Hero (which sees only
// observations).
//
// It is given every drone's real controller, its own drone's entry being the base policy (for
// example the learned Hero it stands in for). Before each decision it copies the episode state
// and simulates plans through the engine itself (utm::step) to the episode's end, the other
// drones flying their controllers: the base policy alone, then each plan of `depth` macro
// actions (one of the six actions held for `macro_steps` steps) followed by the base policy. The
// engine's noise is counter-based (drawn from the drone, step and seed), so against
// deterministic opponents (pursuit, greedy policies) every simulated future is the real one.
// The planner flies the first action of the best plan and plans again at the next step; when
// the base policy alone reaches the goal it flies the base policy without searching.
//
// Against deterministic opponents this is the rollout algorithm of dynamic programming: the
// base policy's own future is always a candidate, so the planner never ends worse than its base
// policy would from the same state (goal before timeout before collision), and every episode it
// wins shows a way the encounter can be won with the paper's action set.
//
// Plan value, best first: the goal (sooner is better); a timeout; a collision (later is
// better).
//
// Cost: up to 1 + 6^depth simulations of the rest of the episode per decision, each step with
// every drone's controller, so it is for evaluation, not for fleets.
#pragma once

#include <array>
#include <vector>

#include "policy/controller.h"
#include "policy/scripted_controllers.h"
#include "utm/actions.h"

namespace utm::policy {

/// Search settings of the clairvoyant planner.
struct ClairvoyantParams {
  int depth = 1;        ///< macro actions per plan before the base policy, [1, 3]
  int macro_steps = 5;  ///< steps each macro action is held, [1, 50]
};

/// Throws std::invalid_argument naming the parameter when one is out of its range.
void checkClairvoyantParams(const ClairvoyantParams& params);

/// Hero controller that plans against the drones' real controllers (see the file comment).
class ClairvoyantPlanner final : public Controller {
 public:
  /// `controllers[i]` drives drone i in the simulated futures; the planner's own drone's entry
  /// is the base policy (null: the route follower). Non-null entries must outlive the planner.
  explicit ClairvoyantPlanner(std::vector<Controller*> controllers,
                              const ClairvoyantParams& params = {});
  /// Plans against several models of the other drones at once: `models[m][i]` drives drone i
  /// in model m's futures (the planner's own drone's entry of model 0 is the base policy); a
  /// plan's value is its mean over the models weighted by `weights` (one finite weight >= 0 per
  /// model, not all 0; empty: equal weights), so a plan that wins against more (or heavier)
  /// models ranks higher. At least one model.
  explicit ClairvoyantPlanner(std::vector<std::vector<Controller*>> models,
                              const ClairvoyantParams& params = {},
                              std::vector<double> weights = {});
  int act(const World& world, const SimState& state, int self, Rng& rng) override;

  /// The search of one decision.
  struct Search {
    int base_action = 0;    ///< the base policy's action in this state
    bool searched = false;  ///< false: the base policy reached the goal in every model's future
    /// Value of the best plan found for each first action (-infinity: not searched).
    std::array<double, kNumActions> values{};
  };

  /// The base policy's own future is simulated first; when it reaches the goal in every model's
  /// future nothing else is searched.
  Search firstActionValues(const World& world, const SimState& state, int self, Rng& rng);

  /// Outcome of a plan value: 2 goal, 1 timeout, 0 collision, -1 not searched.
  static int outcomeOf(double value);
  /// Steps from the decision to the collision of a collision value (outcomeOf 0), else -1.
  static int stepsToCollision(double value);

 private:
  /// Simulates from `state` to the episode's end with drone `self` on `plan` (macro actions,
  /// then the base policy); returns the plan's value.
  double rollout(const std::vector<Controller*>& controllers, const World& world, SimState state,
                 int self, Rng rng, const std::vector<int>& plan);
  /// The weighted mean rollout value of `plan` over the models; `all_goals` (when non-null) is
  /// set to whether it reaches the goal in every model's future.
  double meanRollout(const World& world, const SimState& state, int self, const Rng& rng,
                     const std::vector<int>& plan, bool* all_goals);
  Controller& base(int self);

  std::vector<std::vector<Controller*>> models_;
  std::vector<double> weights_;  // one per model, summing to 1; empty: the plain mean
  ClairvoyantParams params_;
  RouteFollower follower_;
  std::vector<int> actions_;  // scratch: one action per drone
};

}  // namespace utm::policy
