// "Who wins where" report of a density sweep (DIR/report.md of `utm sweep`), generated from the
// sweep's rows: per density and headline metric, the best controller by its mean over seeds and
// whether its 95 % interval is disjoint from every other controller's ("wins") or overlaps some
// ("tied with X, Y": the overlapping ones, best mean first).
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "tools/experiments/sweep.h"

namespace utm::experiments {

/// A metric the report ranks controllers by.
struct HeadlineMetric {
  std::string name;   ///< sweep metric name (sweepMetricNames())
  std::string label;  ///< column / row label in the report
  bool lower_is_better = true;
};

/// The report's headline metrics: collisions per flight and per cooperative flight, LoS events
/// per flight and per cooperative flight, NMAC per flight hour, goal rate (higher is better),
/// extra path %, delay %.
const std::vector<HeadlineMetric>& headlineMetrics();

/// The verdict for one density and metric.
struct Verdict {
  policy::AvoidanceMode best = policy::AvoidanceMode::kNone;  ///< best mean
  bool defined = false;  ///< some controller has a finite mean (else best is meaningless)
  /// Controllers whose interval overlaps best's, best mean first; empty = best wins.
  std::vector<policy::AvoidanceMode> tied;
  bool intervals = false;  ///< best and every other controller have a finite interval
};

/// Verdict on `metric` among the rows of `density` (rows with a NaN mean are skipped, and so is
/// `none` when another controller was flown: it is the reference, not a contender; with
/// one controller, or without intervals, nobody is tied and `intervals` says why).
Verdict verdict(const SweepResult& result, int density, const HeadlineMetric& metric);

/// Writes the Markdown report: the sweep's setup, a summary table with one row per density
/// (the verdict per headline metric), then per density a table with every controller's mean
/// and interval of the headline metrics and the domino effect parameter.
void writeSweepReport(const SweepResult& result, std::ostream& out);

}  // namespace utm::experiments
