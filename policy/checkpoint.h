// Policy checkpoints: the in-memory form (Checkpoint) and binary protobuf files
// (policy/checkpoint.proto). Files are written atomically (temporary file in the same directory,
// fsync, rename, fsync of the directory) and verified on load (magic, version, FNV-1a 64
// checksum of the payload, layer shapes, dimension chain, finite numbers).
//
// A checkpoint holds either an MLP policy/value pair (the paper's networks) or a set-network
// pair (IntruderSetNet, the fleet policy over K masked intruders); isSetNetwork() tells which.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "policy/evasion_shield.h"
#include "policy/intruder_set_net.h"
#include "policy/mlp.h"
#include "policy/normalizer.h"
#include "policy/predictive_shield.h"
#include "utm/observation_layout.h"

namespace utm::policy {

/// Which agent a policy flies.
enum class PolicyRole : std::uint8_t { kHero, kAdversary };

/// One observation feature (order = network input order).
struct FeatureInfo {
  std::string name;   ///< e.g. "adv_rel_x"
  std::string group;  ///< e.g. "adversary"
  std::string unit;   ///< e.g. "m"
  double lo = 0.0;    ///< nominal lower bound [unit]
  double hi = 0.0;    ///< nominal upper bound [unit], >= lo
};

/// Where a policy came from.
struct Provenance {
  std::string command_line;
  std::uint64_t seed = 0;
  std::string git_commit;
  std::uint64_t episodes_trained = 0;
  std::map<std::string, double> final_metrics;
  std::string phase;                ///< "1", "2", "s1", "s2", ...
  std::string created_utc;          ///< ISO 8601; filled by saveCheckpoint() when empty
  std::vector<std::string> rounds;  ///< multi-round curricula: one line per round, in order
};

/// Adam state of one network, moments in the network's params() layout (Mlp or IntruderSetNet).
struct AdamMoments {
  std::uint64_t step = 0;
  std::vector<float> m;
  std::vector<float> v;
};

/// Optional state to resume training bit-for-bit.
struct ResumeState {
  AdamMoments policy_adam;
  AdamMoments value_adam;
  std::string rng_state;  ///< textual std::mt19937_64 state
  std::uint64_t updates = 0;
};

/// Everything a trained policy needs to act, be explained, and be trained further.
struct Checkpoint {
  PolicyRole role = PolicyRole::kHero;
  ObservationLayout layout = ObservationLayout::kPaper;  ///< what the network reads
  Mlp<float> policy;  ///< obs_dim -> ... -> act_dim logits; empty for a set network
  Mlp<float> value;   ///< obs_dim -> ... -> 1; empty for a set network
  /// Set-network (fleet) pair instead of policy/value: both present or both absent; the same
  /// own/intruder/slot dims; set_value has 1 output.
  std::optional<IntruderSetNet<float>> set_policy;  ///< obs_dim -> act_dim logits
  std::optional<IntruderSetNet<float>> set_value;   ///< obs_dim -> 1
  Normalizer normalizer;                            ///< dim == obs_dim
  std::vector<FeatureInfo> features;                ///< empty or obs_dim entries
  Provenance provenance;
  std::optional<ResumeState> resume;  ///< moments in the params() layout of the networks held
  /// Worst-case shield flown with the policy (Hero MLP policies only; `utm shield`).
  std::optional<EvasionShieldParams> shield;
  /// Model-predictive shield flown with the policy (Hero MLP policies only, not with `shield`;
  /// `utm shield --predictive`).
  std::optional<PredictiveShieldParams> predictive_shield;

  bool isSetNetwork() const { return set_policy.has_value() || set_value.has_value(); }
  /// Network input dim (set network: own_dim + max_intruders * intruder_dim).
  int obsDim() const { return set_policy ? set_policy->inputDim() : policy.inputDim(); }
  int actDim() const { return set_policy ? set_policy->outputDim() : policy.outputDim(); }
};

/// Checks internal consistency (dims chain, value output 1, normaliser/feature sizes, Adam
/// moment sizes, finite weights). Throws std::invalid_argument naming the problem.
void validateCheckpoint(const Checkpoint& ckpt);

/// Throws std::invalid_argument "<origin> is a set-network (fleet) policy; this command needs an
/// MLP policy" when `ckpt` holds set networks: for loaders that feed ckpt.policy to an Actor.
void requireMlpPolicy(const Checkpoint& ckpt, const std::string& origin);

/// Serialises (validating first) to the file format's bytes.
std::string serializeCheckpoint(const Checkpoint& ckpt);
/// Parses and validates file bytes; `origin` names the source in error messages.
/// Throws std::runtime_error for format/checksum problems, std::invalid_argument for invalid
/// content.
Checkpoint parseCheckpoint(const std::string& bytes, const std::string& origin = "<memory>");

/// Writes atomically to `path` (temp file in the same directory + fsync + rename). Throws
/// std::runtime_error on I/O failure (the previous file, if any, is left untouched).
void saveCheckpoint(const std::string& path, const Checkpoint& ckpt);
/// Largest checkpoint file loadCheckpoint reads [bytes] (256 MiB; shipped ones are ~1 MB).
inline constexpr std::uintmax_t kMaxCheckpointBytes = std::uintmax_t{256} << 20;

/// Reads and validates `path`. Throws std::runtime_error (missing/unreadable, not a regular
/// file, larger than kMaxCheckpointBytes — both checked before reading —, not a checkpoint,
/// truncated, checksum mismatch) or std::invalid_argument (shapes, non-finite values), each
/// message starting with the path.
Checkpoint loadCheckpoint(const std::string& path);

/// FNV-1a 64-bit hash of `bytes`.
std::uint64_t fnv1a64(std::span<const char> bytes);

}  // namespace utm::policy
