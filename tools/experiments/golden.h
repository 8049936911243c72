// Golden files of the scenario regression: NAME.golden.json beside the case NAME.pbtxt, with
// the metrics of one reference run, the comparison tolerances, the checksums of the policy
// checkpoints the case flies and why/where the golden was written:
//   {"format_version": 1, "scenario": "NAME.pbtxt", "tolerance": {"abs": 1e-9, "rel": 1e-6},
//    "metrics": {"steps": 65.0, ...},
//    "checkpoints": {"../../policy/hero_robust.ckpt": "fnv1a64:...", ...},   (optional)
//    "provenance": {"reason": "...", "commit": "abc1234", "command": "utm regress ..."}}
//                                                                               (optional)
// Goldens written before checkpoints/provenance were recorded have neither; both read fine.
// "format_version" (kGoldenFormatVersion) is written by writeGolden; absent means version 1.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>

namespace utm::experiments {

/// Newest golden file format this build reads and the one writeGolden writes.
inline constexpr int kGoldenFormatVersion = 1;

/// Metric name -> value (counts and enums as doubles).
using Metrics = std::map<std::string, double>;

/// Why and from which source a golden was written (`utm regress --update --reason TEXT`).
struct GoldenProvenance {
  std::string reason;   ///< the --reason text, non-empty
  std::string commit;   ///< short git commit of the source tree, or "unknown"
  std::string command;  ///< the command line that wrote the golden
};

/// One golden file.
struct Golden {
  std::string scenario;   ///< case file name (NAME.pbtxt)
  double abs_tol = 1e-9;  ///< absolute tolerance, >= 0 (same unit as each metric)
  double rel_tol = 1e-6;  ///< relative tolerance, >= 0 (fraction of |golden|)
  Metrics metrics;        ///< reference values
  /// Policy checkpoints flown by the case: path relative to the case's folder -> fileChecksum.
  std::map<std::string, std::string> checkpoints;
  std::optional<GoldenProvenance> provenance;  ///< absent in older goldens
};

/// Reads a golden file. Throws std::runtime_error (naming `file`) when it cannot be read, is
/// not JSON, has a format_version newer than kGoldenFormatVersion (or not >= 1; located
/// `FILE:LINE:COL: error: ...`, json_format_version.h) or has no "metrics" object.
Golden readGolden(const std::filesystem::path& file);

/// Writes `golden` as indented JSON, atomically (tools/experiments/atomic_file.h). Throws
/// std::runtime_error when the file cannot be written.
void writeGolden(const std::filesystem::path& file, const Golden& golden);

/// Result of comparing a run with a golden.
struct MetricComparison {
  int moved = 0;      ///< golden metrics that are missing or outside tolerance
  std::string first;  ///< the first of them, e.g. "steps: 65 -> 66" or "steps: missing"
};

/// A metric passes when |actual - golden| <= abs_tol + rel_tol * |golden| (so counts compare
/// exactly with the default tolerances). Metrics present only in `actual` are ignored.
MetricComparison compareMetrics(const Golden& golden, const Metrics& actual);

}  // namespace utm::experiments
