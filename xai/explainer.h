// The explainability pipeline: runs the ten methods, the Table III metrics and the sanity checks
// on recorded evaluation decisions of one policy, and gathers everything into an ExplainReport
// (written to disk by report_writer.h).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "xai/action_distance.h"
#include "xai/consistency.h"
#include "xai/decision.h"
#include "xai/deletion_curve.h"
#include "xai/entropy_metrics.h"
#include "xai/feature_info.h"
#include "xai/grouped_saliency.h"
#include "xai/integrated_gradients.h"
#include "xai/kl_divergence.h"
#include "xai/latency.h"
#include "xai/partial_dependence.h"
#include "xai/permutation_importance.h"
#include "xai/policy_model.h"
#include "xai/randomisation_check.h"
#include "xai/saliency.h"
#include "xai/training_curves.h"
#include "xai/trajectory.h"

namespace utm::xai {

/// Every tunable of the pipeline; the defaults are the documented ones (docs/xai.md).
struct ExplainOptions {
  AttributionTarget target = AttributionTarget::kChosenLogit;  ///< saliency / IG target
  /// Saliency scaling used by every saliency-based result (ranking, groups, consistency,
  /// deletion order, randomisation, agreement statistics); see saliency.h.
  AttributionScale saliency_scale = AttributionScale::kInputScale;
  int num_splits = 5;                                         ///< consistency episode splits
  double confidence_threshold = kDefaultConfidenceThreshold;  ///< Table III confident ratio
  std::vector<double> confidence_thresholds = defaultConfidenceThresholds();
  std::vector<double> distance_edges = defaultDistanceEdges();  ///< m
  PartialDependenceOptions partial_dependence;
  std::vector<int> pd_features;  ///< features for PD/ICE; empty -> the pd_top_k most salient
  int pd_top_k = 4;
  IgOptions ig;
  DeletionOptions deletion;
  PermutationOptions permutation;
  int randomisation_max_decisions = 1000;
  int latency_warmup = 100;
  int latency_trials = 1000;
  int training_window = 100;  ///< episodes in the moving averages of Fig. 1
  /// Master seed: when non-zero it replaces the seeds of PD, IG, deletion, permutation and
  /// randomisation sampling with values derived from it.
  std::uint64_t seed = 0;
};

/// What the pipeline explains. Pointers are not owned and must outlive explain().
struct ExplainInput {
  const PolicyModel* policy = nullptr;        ///< the explained (Phase 3) policy; required
  std::string policy_name;                    ///< label in the report
  const PolicyModel* baseline = nullptr;      ///< Phase 1 policy for KL; optional
  std::vector<NamedModel> randomised;         ///< randomised copies of `policy`; optional
  std::vector<FeatureInfo> features;          ///< obsDim() entries; empty -> generic names
  std::vector<std::string> action_names;      ///< numActions() entries; empty -> "a0", "a1", ...
  std::vector<Decision> decisions;            ///< evaluation decisions (probs may be empty)
  std::vector<TrajectoryPoint> trajectory;    ///< episodes to draw in 3D; optional
  std::vector<TrainingEpisode> training_log;  ///< training episodes for Fig. 1; optional
  int scenario = 0;                           ///< 1 or 2 to print the paper's values beside ours
  std::map<std::string, int> outcomes;        ///< evaluation outcome counts, e.g. {"goal", 181}
};

/// Everything the methods produced, plus the metadata needed to write the report.
struct ExplainReport {
  // Metadata.
  std::string policy_name;
  int scenario = 0;
  std::vector<FeatureInfo> features;
  std::vector<std::string> action_names;
  AttributionTarget target = AttributionTarget::kChosenLogit;
  AttributionScale saliency_scale = AttributionScale::kInputScale;
  int episodes = 0;
  int decisions = 0;
  std::map<std::string, int> outcomes;
  // (1), (2) saliency.
  SaliencySummary saliency;          ///< with saliency_scale applied (the reported ranking)
  std::vector<double> raw_mean_abs;  ///< mean |gradient| without scaling, per feature
  std::vector<double> feature_std;   ///< sigma_j of the evaluation observations
  std::vector<GroupSaliency> groups;
  // (3) action vs distance.
  ActionDistance action_distance;
  // (4) KL from the baseline (absent without a baseline policy).
  std::optional<PolicyDivergence> kl;
  // (5), (6) trajectories and training curves (inputs passed through / analysed).
  std::vector<TrajectoryPoint> trajectory;
  std::vector<TrainingEpisode> training_log;
  std::vector<TrainingCurves> training;
  // (7) PD / ICE.
  std::vector<PartialDependence> partial_dependence;
  // (8) entropy.
  std::vector<EntropyAtStep> entropy_steps;
  double mean_entropy = 0.0;  ///< nats
  // (9) latency.
  Latency latency;
  // (10) and Table III.
  Consistency consistency;
  double transparency = 0.0;
  double confidence_threshold = kDefaultConfidenceThreshold;
  double confident_ratio = 0.0;
  std::vector<ConfidencePoint> confident_curve;
  // Sanity checks.
  IgSummary ig;
  std::optional<RandomisationCheck> randomisation;
  DeletionCurve deletion;
  PermutationImportance permutation;
};

/// Runs every method. Throws std::invalid_argument on invalid input (null policy, mis-sized
/// features or action names, invalid decisions, fewer episodes than splits, bad options).
ExplainReport explain(const ExplainInput& input, const ExplainOptions& options = {});

}  // namespace utm::xai
