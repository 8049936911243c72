// One recorded Hero decision of an evaluation episode: the unit of data every XAI method reads.
#pragma once

#include <limits>
#include <span>
#include <vector>

namespace utm::xai {

class PolicyModel;

/// One decision (one control step of one evaluation episode).
struct Decision {
  int episode = 0;            ///< evaluation episode index (>= 0); episode splits group by this
  int step = 0;               ///< control step within the episode (>= 0)
  std::vector<float> obs;     ///< observation fed to the policy (obsDim() floats)
  int action = 0;             ///< action actually taken, in [0, numActions())
  std::vector<double> probs;  ///< pi(.|obs) at decision time (numActions() entries, sum 1);
                              ///< may be left empty and filled by fillProbabilities()
  /// Hero-to-Adversary distance at this step, m (>= 0); NaN when there is no active adversary.
  double adversary_distance = std::numeric_limits<double>::quiet_NaN();
};

/// Fills every empty Decision::probs with pi(.|obs) of `model`.
void fillProbabilities(const PolicyModel& model, std::vector<Decision>& decisions);

/// Throws std::invalid_argument (naming the offending decision index and value) unless every
/// decision has obs of model.obsDim() finite floats, an action in range, probs of
/// model.numActions() entries in [0,1] summing to 1 within 1e-3, and episode/step >= 0.
void validateDecisions(const PolicyModel& model, std::span<const Decision> decisions);

/// Feature-wise mean observation over `decisions` (obs_dim entries; zeros if empty). This is
/// the default baseline of integrated gradients and the deletion value of deletion curves.
std::vector<float> meanObservation(std::span<const Decision> decisions, int obs_dim);

}  // namespace utm::xai
