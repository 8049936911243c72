#include "xai/report_writer.h"

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "xai/csv.h"

namespace utm::xai {

namespace fs = std::filesystem;

const PaperReference* paperReference(int scenario) {
  static const PaperReference s1{0.998, 0.002, 1.000, 1.000, 0.064, 0.046, 15732.0};
  static const PaperReference s2{0.995, 0.002, 0.794, 0.719, 0.056, 0.014, 17951.0};
  if (scenario == 1) return &s1;
  if (scenario == 2) return &s2;
  return nullptr;
}

namespace {

double finalIgError(const ExplainReport& r) {
  return r.ig.errors.empty() ? std::numeric_limits<double>::quiet_NaN()
                             : r.ig.errors.back().pooled_error;
}

// Mean Spearman over the fully randomised networks, or NaN.
double randomisationSpearman(const ExplainReport& r) {
  return r.randomisation ? r.randomisation->full_spearman_mean
                         : std::numeric_limits<double>::quiet_NaN();
}

// Largest |Spearman| over the fully randomised networks, or NaN.
double randomisationMaxAbs(const ExplainReport& r) {
  return r.randomisation ? r.randomisation->full_spearman_max_abs
                         : std::numeric_limits<double>::quiet_NaN();
}

nlohmann::json numberOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json vec(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (double x : v) a.push_back(numberOrNull(x));
  return a;
}

}  // namespace

nlohmann::json reportJson(const ExplainReport& r) {
  using nlohmann::json;
  json j;
  j["policy"] = r.policy_name;
  j["scenario"] = r.scenario;
  j["episodes"] = r.episodes;
  j["decisions"] = r.decisions;
  j["outcomes"] = r.outcomes;
  j["attribution_target"] = targetName(r.target);
  j["saliency_scale"] = scaleName(r.saliency_scale);
  json feats = json::array();
  for (std::size_t f = 0; f < r.features.size(); ++f) {
    feats.push_back({{"name", r.features[f].name},
                     {"group", r.features[f].group},
                     {"mean_abs_saliency", numberOrNull(r.saliency.mean_abs[f])},
                     {"std_abs_saliency", numberOrNull(r.saliency.std_abs[f])},
                     {"raw_mean_abs_gradient", numberOrNull(r.raw_mean_abs[f])},
                     {"feature_std", numberOrNull(r.feature_std[f])},
                     {"rank", r.saliency.rank[f]},
                     {"ig_mean_abs", numberOrNull(r.ig.mean_abs_attribution[f])},
                     {"permutation_kl", numberOrNull(r.permutation.kl_mean[f])},
                     {"permutation_flip", numberOrNull(r.permutation.flip_mean[f])}});
  }
  j["saliency"]["features"] = feats;
  json top = json::array();
  for (std::size_t p = 0; p < std::min<std::size_t>(10, r.saliency.order.size()); ++p) {
    top.push_back(r.features[r.saliency.order[p]].name);
  }
  j["saliency"]["top10"] = top;
  json groups = json::array();
  for (const auto& g : r.groups) {
    groups.push_back({{"group", g.group},
                      {"num_features", g.num_features},
                      {"sum", g.sum},
                      {"mean", g.mean},
                      {"share", g.share}});
  }
  j["grouped_saliency"] = groups;
  json bins = json::array();
  for (const auto& b : r.action_distance.bins) {
    bins.push_back({{"lo", numberOrNull(b.lo)},
                    {"hi", numberOrNull(b.hi)},
                    {"count", b.count},
                    {"action_freq", vec(b.action_freq)},
                    {"mean_prob", vec(b.mean_prob)}});
  }
  j["action_distance"] = {
      {"actions", r.action_names}, {"bins", bins}, {"excluded", r.action_distance.excluded}};
  if (r.kl) {
    j["kl_divergence"] = {{"states", r.kl->states},
                          {"mean", r.kl->mean},
                          {"std", r.kl->std},
                          {"median", r.kl->median},
                          {"max", r.kl->max},
                          {"greedy_disagreement", r.kl->greedy_disagreement},
                          {"by_distance", vec(r.kl->by_distance)},
                          {"by_distance_count", r.kl->by_distance_count}};
  } else {
    j["kl_divergence"] = nullptr;
  }
  json training = json::array();
  for (const auto& c : r.training) {
    training.push_back({{"scenario", c.scenario},
                        {"episodes", c.episode.size()},
                        {"window", c.window},
                        {"final_goal_rate", c.final_goal_rate},
                        {"final_collision_rate", c.final_collision_rate},
                        {"final_evasion_rate", c.final_evasion_rate},
                        {"final_mean_reward", c.final_mean_reward},
                        {"final_closest_approach", c.final_closest_approach},
                        {"min_closest_approach", c.min_closest_approach},
                        {"fraction_above_collision_radius", c.fraction_above_radius},
                        {"episodes_to_goal_threshold", c.episodes_to_goal_threshold}});
  }
  j["training_curves"] = training;
  json pd = json::array();
  for (const auto& p : r.partial_dependence) {
    pd.push_back(
        {{"feature", r.features[p.feature].name}, {"grid", p.grid}, {"ice_lines", p.ice.size()}});
  }
  j["partial_dependence"] = pd;
  j["entropy"] = {{"mean_nats", r.mean_entropy},
                  {"max_nats", std::log(static_cast<double>(r.action_names.size()))},
                  {"steps", r.entropy_steps.size()}};
  j["latency"] = {{"warmup", r.latency.warmup},
                  {"trials", r.latency.trials},
                  {"mean_us", r.latency.mean_us},
                  {"std_us", r.latency.std_us},
                  {"min_us", r.latency.min_us},
                  {"median_us", r.latency.median_us},
                  {"p99_us", r.latency.p99_us},
                  {"max_us", r.latency.max_us},
                  {"decision_rate_hz", r.latency.decision_rate_hz},
                  {"real_time", r.latency.real_time}};
  json pairs = json::array();
  for (const auto& p : r.consistency.pairs) {
    pairs.push_back({{"a", p.a}, {"b", p.b}, {"spearman", numberOrNull(p.spearman)}});
  }
  j["consistency"] = {{"splits", r.consistency.num_splits},
                      {"split_episodes", r.consistency.split_episodes},
                      {"split_decisions", r.consistency.split_decisions},
                      {"pairs", pairs},
                      {"spearman_mean", numberOrNull(r.consistency.mean)},
                      {"spearman_std", numberOrNull(r.consistency.std)}};
  json curve = json::array();
  for (const auto& c : r.confident_curve) {
    curve.push_back({{"threshold", c.threshold}, {"ratio", numberOrNull(c.ratio)}});
  }
  j["table3"] = {{"spearman_mean", numberOrNull(r.consistency.mean)},
                 {"spearman_std", numberOrNull(r.consistency.std)},
                 {"transparency", numberOrNull(r.transparency)},
                 {"confidence_threshold", r.confidence_threshold},
                 {"confident_ratio", numberOrNull(r.confident_ratio)},
                 {"confident_ratio_curve", curve}};
  if (const PaperReference* p = paperReference(r.scenario)) {
    j["paper"] = {{"spearman_mean", p->spearman_mean},      {"spearman_std", p->spearman_std},
                  {"transparency", p->transparency},        {"confident_ratio", p->confident_ratio},
                  {"latency_mean_ms", p->latency_mean_ms},  {"latency_std_ms", p->latency_std_ms},
                  {"decision_rate_hz", p->decision_rate_hz}};
  }
  json ig_err = json::array();
  for (const auto& e : r.ig.errors) {
    ig_err.push_back({{"steps", e.steps},
                      {"pooled_error", e.pooled_error},
                      {"mean_error", e.mean_error},
                      {"max_error", e.max_error}});
  }
  j["integrated_gradients"] = {{"baseline", baselineName(r.ig.baseline_kind)},
                               {"decisions", r.ig.decisions},
                               {"completeness", ig_err},
                               {"completeness_error", numberOrNull(finalIgError(r))},
                               {"spearman_vs_saliency", numberOrNull(r.ig.spearman_vs_saliency)}};
  if (r.randomisation) {
    json st = json::array();
    for (const auto& s : r.randomisation->stages) {
      st.push_back({{"name", s.name},
                    {"spearman", numberOrNull(s.spearman)},
                    {"kendall", numberOrNull(s.kendall)},
                    {"mean_per_decision", numberOrNull(s.mean_per_decision)},
                    {"full", s.full}});
    }
    j["randomisation"] = {{"decisions", r.randomisation->decisions},
                          {"stages", st},
                          {"full_models", r.randomisation->full_models},
                          {"full_spearman_mean", numberOrNull(randomisationSpearman(r))},
                          {"full_spearman_max_abs", numberOrNull(randomisationMaxAbs(r))}};
  } else {
    j["randomisation"] = nullptr;
  }
  j["deletion"] = {{"decisions", r.deletion.decisions},
                   {"baseline", "mean_observation"},
                   {"auc_saliency", r.deletion.auc_saliency},
                   {"auc_random", r.deletion.auc_random},
                   {"auc_saliency_agreement", r.deletion.auc_saliency_agreement},
                   {"auc_random_agreement", r.deletion.auc_random_agreement}};
  j["permutation_importance"] = {
      {"decisions", r.permutation.decisions},
      {"kendall_vs_saliency", numberOrNull(r.permutation.kendall_vs_saliency)},
      {"spearman_vs_saliency", numberOrNull(r.permutation.spearman_vs_saliency)}};
  j["summary"] = summaryJson(r);
  return j;
}

nlohmann::json summaryJson(const ExplainReport& r) {
  return {{"policy", r.policy_name},
          {"scenario", r.scenario},
          {"episodes", r.episodes},
          {"decisions", r.decisions},
          {"spearman_mean", numberOrNull(r.consistency.mean)},
          {"spearman_std", numberOrNull(r.consistency.std)},
          {"transparency", numberOrNull(r.transparency)},
          {"confident_ratio", numberOrNull(r.confident_ratio)},
          {"confidence_threshold", r.confidence_threshold},
          {"ig_completeness_error", numberOrNull(finalIgError(r))},
          {"randomisation_spearman", numberOrNull(randomisationSpearman(r))},
          {"randomisation_spearman_max_abs", numberOrNull(randomisationMaxAbs(r))},
          {"deletion_auc_saliency", r.deletion.auc_saliency},
          {"deletion_auc_random", r.deletion.auc_random},
          {"permutation_kendall", numberOrNull(r.permutation.kendall_vs_saliency)},
          {"latency_mean_us", r.latency.mean_us},
          {"decision_rate_hz", r.latency.decision_rate_hz}};
}

namespace {

std::string safeName(const std::string& s) {
  std::string out = s;
  for (char& c : out) {
    if (c == ',' || c == '\n' || c == '\r' || c == ' ') c = '_';
  }
  return out;
}

std::string actionColumns(const std::string& prefix, const std::vector<std::string>& names) {
  std::string h;
  for (const auto& n : names) h += "," + prefix + safeName(n);
  return h;
}

void writeCsvs(const ExplainReport& r, const fs::path& dir) {
  {
    CsvWriter w((dir / "saliency.csv").string(),
                "feature,group,mean_abs_saliency,std_abs_saliency,rank,ig_mean_abs,"
                "permutation_kl,permutation_flip,raw_mean_abs_gradient,feature_std");
    for (std::size_t f = 0; f < r.features.size(); ++f) {
      w.row(safeName(r.features[f].name), safeName(r.features[f].group), r.saliency.mean_abs[f],
            r.saliency.std_abs[f], r.saliency.rank[f], r.ig.mean_abs_attribution[f],
            r.permutation.kl_mean[f], r.permutation.flip_mean[f], r.raw_mean_abs[f],
            r.feature_std[f]);
    }
    w.close();
  }
  {
    CsvWriter w((dir / "grouped_saliency.csv").string(), "group,num_features,sum,mean,share");
    for (const auto& g : r.groups) w.row(safeName(g.group), g.num_features, g.sum, g.mean, g.share);
    w.close();
  }
  {
    CsvWriter w((dir / "action_distance.csv").string(), "bin_lo,bin_hi,count" +
                                                            actionColumns("freq_", r.action_names) +
                                                            actionColumns("prob_", r.action_names));
    for (const auto& b : r.action_distance.bins) {
      std::vector<std::string> f{formatNumber(b.lo), formatNumber(b.hi), std::to_string(b.count)};
      for (double v : b.action_freq) f.push_back(formatNumber(v));
      for (double v : b.mean_prob) f.push_back(formatNumber(v));
      w.rowFields(f);
    }
    w.close();
  }
  {
    CsvWriter w((dir / "entropy_episode.csv").string(),
                "step,count,mean_entropy,std_entropy,mean_max_prob");
    for (const auto& e : r.entropy_steps) {
      w.row(e.step, e.count, e.mean_entropy, e.std_entropy, e.mean_max_prob);
    }
    w.close();
  }
  {
    CsvWriter w((dir / "confident_ratio.csv").string(), "threshold,ratio");
    for (const auto& c : r.confident_curve) w.row(c.threshold, c.ratio);
    w.close();
  }
  {
    CsvWriter w((dir / "partial_dependence.csv").string(),
                "feature,grid_index,value,line" + actionColumns("prob_", r.action_names));
    for (const auto& p : r.partial_dependence) {
      const std::string name = safeName(r.features[p.feature].name);
      for (std::size_t g = 0; g < p.grid.size(); ++g) {
        std::vector<std::string> f{name, std::to_string(g), formatNumber(p.grid[g]), "-1"};
        for (double v : p.pd[g]) f.push_back(formatNumber(v));
        w.rowFields(f);
      }
      for (std::size_t l = 0; l < p.ice.size(); ++l) {
        for (std::size_t g = 0; g < p.grid.size(); ++g) {
          std::vector<std::string> f{name, std::to_string(g), formatNumber(p.grid[g]),
                                     std::to_string(l)};
          for (double v : p.ice[l][g]) f.push_back(formatNumber(v));
          w.rowFields(f);
        }
      }
    }
    w.close();
  }
  {
    CsvWriter w((dir / "deletion_curve.csv").string(),
                "k,fraction,saliency_prob,random_prob,saliency_agreement,random_agreement");
    for (std::size_t k = 0; k < r.deletion.fraction.size(); ++k) {
      w.row(static_cast<int>(k), r.deletion.fraction[k], r.deletion.saliency_prob[k],
            r.deletion.random_prob[k], r.deletion.saliency_agreement[k],
            r.deletion.random_agreement[k]);
    }
    w.close();
  }
  {
    CsvWriter w((dir / "ig_completeness.csv").string(), "steps,pooled_error,mean_error,max_error");
    for (const auto& e : r.ig.errors) w.row(e.steps, e.pooled_error, e.mean_error, e.max_error);
    w.close();
  }
  {
    CsvWriter w((dir / "consistency.csv").string(), "split_a,split_b,spearman");
    for (const auto& p : r.consistency.pairs) w.row(p.a, p.b, p.spearman);
    w.close();
  }
  if (r.kl) {
    CsvWriter w((dir / "kl_distance.csv").string(), "bin_lo,bin_hi,count,mean_kl");
    for (std::size_t b = 0; b < r.kl->by_distance.size(); ++b) {
      w.row(r.kl->bin_edges[b], r.kl->bin_edges[b + 1], r.kl->by_distance_count[b],
            r.kl->by_distance[b]);
    }
    w.close();
  }
  if (r.randomisation) {
    CsvWriter w((dir / "randomisation.csv").string(), "stage,spearman,kendall,mean_per_decision");
    for (const auto& s : r.randomisation->stages) {
      w.row(safeName(s.name), s.spearman, s.kendall, s.mean_per_decision);
    }
    w.close();
  }
  if (!r.trajectory.empty()) writeTrajectoryCsv((dir / "trajectory.csv").string(), r.trajectory);
  if (!r.training_log.empty()) {
    writeTrainingLogCsv((dir / "training_log.csv").string(), r.training_log);
  }
}

}  // namespace

std::string tableThreeText(const std::vector<const ExplainReport*>& reports) {
  const auto fmt = [](double v, int digits) {
    if (!std::isfinite(v)) return std::string("-");
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
    return std::string(buf);
  };
  std::ostringstream o;
  char line[512];
  std::snprintf(line, sizeof(line), "%-46s", "Metric");
  o << line;
  for (const ExplainReport* r : reports) {
    const std::string head = "S" + std::to_string(r->scenario) + " ours";
    std::snprintf(line, sizeof(line), " | %-17s | %-17s", head.c_str(), "paper");
    o << line;
  }
  o << "\n";
  const auto row = [&](const char* name, auto ours, auto paper) {
    std::snprintf(line, sizeof(line), "%-46s", name);
    o << line;
    for (const ExplainReport* r : reports) {
      const PaperReference* p = paperReference(r->scenario);
      std::snprintf(line, sizeof(line), " | %-17s | %-17s", ours(*r).c_str(),
                    p ? paper(*p).c_str() : "-");
      o << line;
    }
    o << "\n";
  };
  row(
      "Feature attribution consistency (Spearman rho)",
      [&](const ExplainReport& r) {
        return fmt(r.consistency.mean, 3) + " +- " + fmt(r.consistency.std, 3);
      },
      [&](const PaperReference& p) {
        return fmt(p.spearman_mean, 3) + " +- " + fmt(p.spearman_std, 3);
      });
  row(
      "Decision transparency score", [&](const ExplainReport& r) { return fmt(r.transparency, 3); },
      [&](const PaperReference& p) { return fmt(p.transparency, 3); });
  row(
      "Confident decision ratio",
      [&](const ExplainReport& r) {
        return fmt(100 * r.confident_ratio, 1) + "% (t=" + fmt(r.confidence_threshold, 2) + ")";
      },
      [&](const PaperReference& p) { return fmt(100 * p.confident_ratio, 1) + "%"; });
  row(
      "Mean inference latency (ms)",
      [&](const ExplainReport& r) {
        return fmt(r.latency.mean_us / 1000, 4) + " +- " + fmt(r.latency.std_us / 1000, 4);
      },
      [&](const PaperReference& p) {
        return fmt(p.latency_mean_ms, 3) + " +- " + fmt(p.latency_std_ms, 3);
      });
  row(
      "Max decision rate (Hz)",
      [&](const ExplainReport& r) { return fmt(r.latency.decision_rate_hz, 0); },
      [&](const PaperReference& p) { return fmt(p.decision_rate_hz, 0); });
  return o.str();
}

void writeReportData(const ExplainReport& report, const std::string& dir) {
  fs::create_directories(dir);
  writeCsvs(report, dir);
  std::ofstream out(fs::path(dir) / "metrics.json");
  if (!out) throw std::runtime_error("cannot write " + (fs::path(dir) / "metrics.json").string());
  out << reportJson(report).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
  if (!out) throw std::runtime_error("error writing metrics.json in " + dir);
}

namespace {
std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') {
      q += "'\\''";
    } else {
      q += c;
    }
  }
  return q + "'";
}

bool pythonHasMatplotlib(const std::string& python) {
  const std::string cmd = shellQuote(python) + " -c 'import matplotlib' >/dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}
}  // namespace

std::string findPython() {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("UTM_PYTHON"); env != nullptr && *env != '\0') {
    candidates.emplace_back(env);
  }
  candidates.emplace_back("python3");
  candidates.emplace_back("/usr/bin/python3");
  for (const auto& c : candidates) {
    if (pythonHasMatplotlib(c)) return c;
  }
  return "";
}

int runPlotScript(const std::string& script, const std::string& dir, const std::string& python) {
  const std::string py = python.empty() ? findPython() : python;
  if (py.empty()) return -1;
  const std::string cmd = shellQuote(py) + " " + shellQuote(script) + " --dir " + shellQuote(dir) +
                          " >" + shellQuote((fs::path(dir) / "plot_xai.log").string()) + " 2>&1";
  const int status = std::system(cmd.c_str());
  if (status == -1) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

namespace {

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '&':
        o += "&amp;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

std::string num(double v, int digits = 3) {
  if (!std::isfinite(v)) return "&ndash;";
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

std::string pct(double v) { return std::isfinite(v) ? num(100.0 * v, 1) + "%" : "&ndash;"; }

// Percentage with 3 significant digits, for small errors (e.g. "0.0342%").
std::string pctSig(double v) {
  if (!std::isfinite(v)) return "&ndash;";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.3g%%", 100.0 * v);
  return buf;
}

std::string verdict(bool ok) {
  return ok ? "<td class=\"ok\">pass</td>" : "<td class=\"bad\">fail</td>";
}

}  // namespace

void writeHtmlReport(const ExplainReport& r, const std::string& dir) {
  fs::create_directories(dir);
  const PaperReference* p = paperReference(r.scenario);
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
    << "<title>XAI report: " << esc(r.policy_name) << "</title>\n"
    << "<style>body{font-family:sans-serif;max-width:1200px;margin:2em auto;padding:0 1em}"
    << "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:4px 8px;"
    << "text-align:right}th{background:#eee}td:first-child{text-align:left}"
    << ".ok{color:#070;font-weight:bold}.bad{color:#b00;font-weight:bold}"
    << "figure{display:inline-block;margin:1em;vertical-align:top}"
    << "img{max-width:560px;border:1px solid #ddd}</style></head><body>\n";
  h << "<h1>Explainability report: " << esc(r.policy_name) << "</h1>\n";
  h << "<p>Scenario " << r.scenario << " &middot; " << r.episodes
    << " evaluation episodes &middot; " << r.decisions
    << " decisions &middot; saliency target: " << targetName(r.target)
    << " (absolute gradient, mean over decisions; scaling: " << scaleName(r.saliency_scale)
    << ")</p>\n";
  if (!r.outcomes.empty()) {
    h << "<table><tr><th>Outcome</th><th>Episodes</th><th>Share</th></tr>\n";
    int total = 0;
    for (const auto& [k, v] : r.outcomes) total += v;
    for (const auto& [k, v] : r.outcomes) {
      h << "<tr><td>" << esc(k) << "</td><td>" << v << "</td><td>"
        << pct(total > 0 ? static_cast<double>(v) / total : NAN) << "</td></tr>\n";
    }
    h << "</table>\n";
  }
  h << "<h2>Table III: explainability metrics</h2>\n<table><tr><th>Metric</th><th>This run</th>"
    << "<th>Paper</th></tr>\n";
  h << "<tr><td>Feature attribution consistency (Spearman &rho;, " << r.consistency.num_splits
    << " splits, " << r.consistency.pairs.size() << " pairs)</td><td>" << num(r.consistency.mean)
    << " &plusmn; " << num(r.consistency.std) << "</td><td>"
    << (p ? num(p->spearman_mean) + " &plusmn; " + num(p->spearman_std) : "&ndash;")
    << "</td></tr>\n";
  h << "<tr><td>Decision transparency score</td><td>" << num(r.transparency) << "</td><td>"
    << (p ? num(p->transparency) : "&ndash;") << "</td></tr>\n";
  h << "<tr><td>Confident decision ratio (max &pi; &ge; " << num(r.confidence_threshold, 2)
    << ")</td><td>" << pct(r.confident_ratio) << "</td><td>"
    << (p ? pct(p->confident_ratio) : "&ndash;") << "</td></tr>\n</table>\n";
  h << "<table><tr><th>Threshold</th>";
  for (const auto& c : r.confident_curve) h << "<th>" << num(c.threshold, 2) << "</th>";
  h << "</tr><tr><td>Confident ratio</td>";
  for (const auto& c : r.confident_curve) h << "<td>" << pct(c.ratio) << "</td>";
  h << "</tr></table>\n";
  h << "<h2>Table II: inference latency</h2>\n<table><tr><th>Metric</th><th>This run</th>"
    << "<th>Paper</th></tr>\n<tr><td>Mean inference latency (" << r.latency.trials
    << " trials after " << r.latency.warmup << " warm-up)</td><td>"
    << num(r.latency.mean_us / 1000.0, 4) << " ms &plusmn; " << num(r.latency.std_us / 1000.0, 4)
    << " ms</td><td>"
    << (p ? num(p->latency_mean_ms, 3) + " ms &plusmn; " + num(p->latency_std_ms, 3) + " ms"
          : "&ndash;")
    << "</td></tr>\n<tr><td>Median / p99 / max latency</td><td>"
    << num(r.latency.median_us / 1000.0, 4) << " / " << num(r.latency.p99_us / 1000.0, 4) << " / "
    << num(r.latency.max_us / 1000.0, 4) << " ms</td><td>&ndash;"
    << "</td></tr>\n<tr><td>Max decision rate</td><td>" << num(r.latency.decision_rate_hz, 0)
    << " Hz</td><td>" << (p ? num(p->decision_rate_hz, 0) + " Hz" : "&ndash;")
    << "</td></tr>\n<tr><td>Real-time capable (&ge; 10 Hz)</td><td>"
    << (r.latency.real_time ? "Yes" : "No") << "</td><td>" << (p ? "Yes" : "&ndash;")
    << "</td></tr>\n</table>\n";

  h << "<h2>Sanity checks</h2>\n<table><tr><th>Check</th><th>Value</th><th>Criterion</th>"
    << "<th>Verdict</th></tr>\n";
  const double ig_err = finalIgError(r);
  h << "<tr><td>Integrated gradients completeness error (baseline "
    << baselineName(r.ig.baseline_kind) << ", "
    << (r.ig.errors.empty() ? 0 : r.ig.errors.back().steps) << " steps)</td><td>" << pctSig(ig_err)
    << "</td><td>&lt; 5%</td>" << verdict(ig_err < 0.05) << "</tr>\n";
  if (r.randomisation) {
    for (const auto& s : r.randomisation->stages) {
      h << "<tr><td>Randomisation (" << esc(s.name) << "): Spearman of mean |saliency| "
        << "(per-decision mean " << num(s.mean_per_decision) << ")</td><td>" << num(s.spearman)
        << "</td><td>" << (s.full ? "full draw" : "informative") << "</td><td></td></tr>\n";
    }
    const double max_abs = randomisationMaxAbs(r);
    h << "<tr><td>Randomisation: " << r.randomisation->full_models
      << " fully randomised networks, mean Spearman (max |&rho;| " << num(max_abs) << ")</td><td>"
      << num(randomisationSpearman(r)) << "</td><td>max |&rho;| &lt; 0.3</td>"
      << verdict(std::abs(max_abs) < 0.3) << "</tr>\n";
  } else {
    h << "<tr><td>Randomisation</td><td>not run (no randomised model supplied)</td><td></td>"
      << "<td></td></tr>\n";
  }
  h << "<tr><td>Deletion AUC (retained &pi;): saliency order vs random order</td><td>"
    << num(r.deletion.auc_saliency) << " vs " << num(r.deletion.auc_random)
    << "</td><td>saliency &lt; random</td>"
    << verdict(r.deletion.auc_saliency < r.deletion.auc_random) << "</tr>\n";
  h << "<tr><td>Permutation importance vs saliency (Kendall &tau;-b)</td><td>"
    << num(r.permutation.kendall_vs_saliency) << "</td><td>&tau; &gt; 0</td>"
    << verdict(r.permutation.kendall_vs_saliency > 0) << "</tr>\n";
  h << "<tr><td>IG vs saliency ranking (Spearman)</td><td>" << num(r.ig.spearman_vs_saliency)
    << "</td><td>informative</td><td></td></tr>\n";
  h << "</table>\n<table><tr><th>IG steps</th><th>Pooled error</th><th>Mean error</th>"
    << "<th>Max error</th></tr>\n";
  for (const auto& e : r.ig.errors) {
    h << "<tr><td>" << e.steps << "</td><td>" << pctSig(e.pooled_error) << "</td><td>"
      << pctSig(e.mean_error) << "</td><td>" << pctSig(e.max_error) << "</td></tr>\n";
  }
  h << "</table>\n";
  if (r.kl) {
    h << "<h2>Policy divergence from the Phase 1 baseline</h2>\n<table><tr><th>States</th>"
      << "<th>Mean KL (nats)</th><th>Std</th><th>Median</th><th>Max</th>"
      << "<th>Greedy disagreement</th></tr>\n<tr><td>" << r.kl->states << "</td><td>"
      << num(r.kl->mean, 4) << "</td><td>" << num(r.kl->std, 4) << "</td><td>"
      << num(r.kl->median, 4) << "</td><td>" << num(r.kl->max, 4) << "</td><td>"
      << pct(r.kl->greedy_disagreement) << "</td></tr>\n</table>\n";
  }
  if (!r.training.empty()) {
    h << "<h2>Training curves (last " << r.training.front().window << " episodes)</h2>\n"
      << "<table><tr><th>Scenario</th><th>Episodes</th><th>Goal rate</th><th>Collision rate</th>"
      << "<th>Evasion rate</th><th>Mean reward</th><th>Closest approach (m)</th>"
      << "<th>Episodes above 1.5 m</th><th>Rolling goal rate &ge; 70% at episode</th></tr>\n";
    for (const auto& c : r.training) {
      h << "<tr><td>" << esc(c.scenario) << "</td><td>" << c.episode.size() << "</td><td>"
        << pct(c.final_goal_rate) << "</td><td>" << pct(c.final_collision_rate) << "</td><td>"
        << pct(c.final_evasion_rate) << "</td><td>" << num(c.final_mean_reward, 2) << "</td><td>"
        << num(c.final_closest_approach, 2) << "</td><td>" << pct(c.fraction_above_radius)
        << "</td><td>" << c.episodes_to_goal_threshold << "</td></tr>\n";
    }
    h << "</table>\n";
  }
  h << "<h2>Figures</h2>\n";
  std::vector<std::string> pngs;
  if (fs::exists(dir)) {
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.path().extension() == ".png") pngs.push_back(e.path().filename().string());
    }
  }
  std::sort(pngs.begin(), pngs.end());
  if (pngs.empty()) h << "<p>No figures were produced (see plot_xai.log).</p>\n";
  for (const auto& f : pngs) {
    h << "<figure><img src=\"" << esc(f) << "\" alt=\"" << esc(f) << "\"><figcaption>" << esc(f)
      << "</figcaption></figure>\n";
  }
  h << "<h2>Per-feature attributions</h2>\n<table><tr><th>Rank</th><th>Feature</th><th>Group</th>"
    << "<th>Mean |saliency|</th><th>Std</th><th>Mean |IG|</th><th>Permutation KL</th>"
    << "<th>Permutation flip rate</th></tr>\n";
  for (int f : r.saliency.order) {
    h << "<tr><td>" << r.saliency.rank[f] << "</td><td>" << esc(r.features[f].name) << "</td><td>"
      << esc(r.features[f].group) << "</td><td>" << num(r.saliency.mean_abs[f], 4) << "</td><td>"
      << num(r.saliency.std_abs[f], 4) << "</td><td>" << num(r.ig.mean_abs_attribution[f], 4)
      << "</td><td>" << num(r.permutation.kl_mean[f], 4) << "</td><td>"
      << pct(r.permutation.flip_mean[f]) << "</td></tr>\n";
  }
  h << "</table>\n<h2>Grouped saliency (sum over the group's features)</h2>\n<table><tr>"
    << "<th>Group</th><th>Features</th><th>Sum</th><th>Mean</th><th>Share</th></tr>\n";
  for (const auto& g : r.groups) {
    h << "<tr><td>" << esc(g.group) << "</td><td>" << g.num_features << "</td><td>" << num(g.sum, 4)
      << "</td><td>" << num(g.mean, 4) << "</td><td>" << pct(g.share) << "</td></tr>\n";
  }
  h << "</table>\n<h2>Action distribution vs adversary distance</h2>\n<table><tr><th>Bin (m)</th>"
    << "<th>Count</th>";
  for (const auto& a : r.action_names) h << "<th>" << esc(a) << "</th>";
  h << "</tr>\n";
  for (const auto& b : r.action_distance.bins) {
    h << "<tr><td>[" << num(b.lo, 1) << ", " << (std::isfinite(b.hi) ? num(b.hi, 1) : "&infin;")
      << ")</td><td>" << b.count << "</td>";
    for (double v : b.action_freq) h << "<td>" << (b.count > 0 ? pct(v) : "&ndash;") << "</td>";
    h << "</tr>\n";
  }
  h << "</table><p>" << r.action_distance.excluded
    << " decisions without an active adversary were excluded.</p>\n";
  h << "<p>All numbers: <a href=\"metrics.json\">metrics.json</a>. Definitions: docs/xai.md.</p>\n"
    << "</body></html>\n";
  std::ofstream out(fs::path(dir) / "report.html");
  if (!out) throw std::runtime_error("cannot write report.html in " + dir);
  out << h.str();
}

int writeReport(const ExplainReport& report, const std::string& dir, const std::string& script) {
  writeReportData(report, dir);
  int status = 0;
  if (!script.empty()) status = runPlotScript(script, dir);
  writeHtmlReport(report, dir);
  return status;
}

}  // namespace utm::xai
