// Writes an ExplainReport to a directory: metrics.json, one CSV per figure, the PNG figures
// (by running tools/plot_xai.py) and report.html. File formats: docs/xai.md.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "xai/explainer.h"

namespace utm::xai {

/// The paper's values for one scenario (Tables II and III); NaN when unknown.
struct PaperReference {
  double spearman_mean, spearman_std, transparency, confident_ratio, latency_mean_ms,
      latency_std_ms, decision_rate_hz;
};

/// Paper values for scenario 1 or 2; nullptr for any other scenario.
const PaperReference* paperReference(int scenario);

/// Every metric of the report as JSON (the content of metrics.json).
nlohmann::json reportJson(const ExplainReport& report);

/// The short summary printed by `utm explain --json`: spearman_mean, spearman_std,
/// transparency, confident_ratio, ig_completeness_error, randomisation_spearman (null without a
/// randomised model; the last stage, i.e. the fully randomised network), deletion_auc_saliency,
/// deletion_auc_random, plus a few identifiers.
nlohmann::json summaryJson(const ExplainReport& report);

/// Plain-text Table III (and Table II latency) of one or more reports, each column beside the
/// paper's value for its scenario, e.g. for `utm explain` to print on stdout.
std::string tableThreeText(const std::vector<const ExplainReport*>& reports);

/// Writes metrics.json and every CSV into `dir` (created if missing). Throws
/// std::runtime_error if a file cannot be written.
void writeReportData(const ExplainReport& report, const std::string& dir);

/// Finds a Python interpreter that can import matplotlib: $UTM_PYTHON, then python3 on PATH,
/// then /usr/bin/python3. Returns "" if none works.
std::string findPython();

/// Runs `python script --dir dir` (python from findPython() when empty). Returns the exit
/// status (0 = success), or -1 if no usable Python was found.
int runPlotScript(const std::string& script, const std::string& dir,
                  const std::string& python = "");

/// Writes `dir`/report.html: Table III beside the paper's values, latency, sanity checks,
/// saliency tables and every *.png found in `dir`. Call after runPlotScript().
void writeHtmlReport(const ExplainReport& report, const std::string& dir);

/// writeReportData, runPlotScript (if `script` is non-empty) and writeHtmlReport. Returns the
/// plot script's status (0 when it was not run).
int writeReport(const ExplainReport& report, const std::string& dir, const std::string& script);

}  // namespace utm::xai
