// Batch scenario regression (docs/corridors.md): every case file NAME.pbtxt in a folder is run
// and compared with its golden NAME.golden.json (tools/experiments/golden.h), and checked
// against the invariants (tools/experiments/invariants.h).
//   three-agent case (NAME.pbtxt): one episode with the scenario's own controllers and seed;
//     a case may fly policy checkpoints (`controller { policy { checkpoint: ... } }`), whose
//     checksums its golden stores. Phase 1 cases without obstacles flown by scripted
//     controllers only (scenarios/stock/phase1.pbtxt with the route follower) are checked
//     against phase1_landing.
//   corridor case (NAME.corridor.pbtxt): the fleet from the file's seed, once with MVP and once
//     with no avoidance, interceptors in pursuit (scripted, so goldens never depend on
//     retrained policies); checked against partners_clear and mvp_not_worse.
// A case whose golden lists other checkpoint checksums than the files on disk is STALE: it is
// not run, since its golden describes other policies, and must be regenerated with
// `utm regress DIR --update --reason TEXT`.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tools/experiments/golden.h"
#include "tools/experiments/invariants.h"

namespace utm::experiments {

/// What one case run produced.
struct CaseRun {
  Metrics metrics;
  /// Checkpoints the case flies: path relative to the case's folder -> fileChecksum.
  std::map<std::string, std::string> checkpoints;
  std::vector<InvariantCheck> invariants;  ///< the invariants that apply to the case
};

/// True when `file` is a corridor case, decided from its content (scenarios/file_kind.h); the
/// NAME.corridor.pbtxt naming is a convention only. Throws scenario::ScenarioError when the
/// file's kind cannot be decided (unreadable, no known top-level field).
bool isCorridorCase(const std::filesystem::path& file);

/// Checksums of the policy checkpoints `file` (a three-agent case) flies; empty for corridor
/// cases. Throws scenario::ScenarioError when the file does not load.
std::map<std::string, std::string> caseCheckpoints(const std::filesystem::path& file);

/// Checksums of every file `file` (a three-agent case) reads besides itself: its policy
/// checkpoints (as caseCheckpoints) and its OctoMap file, keyed by path; empty for corridor
/// cases, which read no other file. Throws scenario::ScenarioError when the file does not load.
std::map<std::string, std::string> caseInputs(const std::filesystem::path& file);

/// Runs one case (three-agent or corridor, by file name). Same file -> identical result.
/// Throws scenario::ScenarioError for a bad case file, std::runtime_error for a checkpoint that
/// cannot be loaded.
CaseRun runCase(const std::filesystem::path& file);

/// Result line kinds.
enum class CaseStatus {
  kPass,    ///< every golden metric within tolerance / the invariant holds
  kFail,    ///< a metric moved / the invariant is violated
  kNew,     ///< no golden file
  kStale,   ///< the golden was written for other checkpoints (not a metric failure)
  kUpdate,  ///< golden rewritten (--update)
  kError,   ///< the case could not be run
};

/// "PASS", "FAIL", "NEW", "STALE", "UPDATE", "ERROR".
const char* caseStatusName(CaseStatus s);

/// One result line: a case against its golden, or one invariant of a case (name
/// "CASE/INVARIANT").
struct CaseReport {
  std::string name;
  CaseStatus status = CaseStatus::kPass;
  double seconds = 0;  ///< wall time of the case run [s]; 0 when not run
  std::string detail;  ///< first moved metric, metric count, error or hint
};

/// Persistence of finished cases (tools/experiments/regress_journal.h). Either may be empty.
struct CaseStore {
  /// The result lines of a case finished earlier (given its file name), replayed instead of
  /// running the case; nullopt when it must be run.
  std::function<std::optional<std::vector<CaseReport>>(const std::string&)> find;
  /// Called after each case run (and its golden written, with `update`) with its lines.
  std::function<void(const std::string&, const std::vector<CaseReport>&)> save;
};

struct RegressionOptions {
  std::filesystem::path dir;  ///< folder of case files (not searched recursively)
  bool update = false;        ///< rewrite every golden from this run
  /// Stored in every golden written; `reason` must be non-empty when `update` is set.
  GoldenProvenance provenance;
  CaseStore store;  ///< finished cases of an interrupted run (`utm regress --resume`)
};

/// The case files of `dir` (NAME.pbtxt, not searched recursively), in file-name order.
std::vector<std::filesystem::path> caseFiles(const std::filesystem::path& dir);

struct RegressionSummary {
  int cases = 0;   ///< case files found
  int failed = 0;  ///< FAIL, NEW and ERROR lines (cases and invariants)
  int stale = 0;   ///< STALE cases
  bool ok() const { return failed == 0 && stale == 0; }
};

/// Runs every case of `options.dir` in file-name order, calling `report` for every line as it
/// is known (a case `options.store` finds is replayed, not run). Throws std::invalid_argument when
/// the folder holds no .pbtxt file or `update` is set without a reason.
RegressionSummary runRegression(const RegressionOptions& options,
                                const std::function<void(const CaseReport&)>& report);

}  // namespace utm::experiments
