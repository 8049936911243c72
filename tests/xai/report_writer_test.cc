#include "xai/report_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/xai/test_models.h"

namespace utm::xai {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A 36-feature, 6-action report with trajectories and a two-scenario training log.
ExplainReport sampleReport() {
  static const testing::TanhMlp policy(36, 32, 6, 5, 2.0);
  static const testing::TanhMlp baseline(36, 32, 6, 6);
  static const testing::TanhMlp randomised(36, 32, 6, 7);
  ExplainInput in;
  in.policy = &policy;
  in.policy_name = "test policy";
  in.baseline = &baseline;
  in.randomised = {{"full", &randomised}};
  const char* groups[] = {"own", "adversary", "friend", "goal", "clearance", "threat"};
  for (int j = 0; j < 36; ++j) in.features.push_back({"feat_" + std::to_string(j), groups[j % 6]});
  in.action_names = {"fwd_climb",   "fwd_level",    "fwd_descend",
                     "strafe_left", "strafe_right", "backward"};
  in.decisions = testing::syntheticDecisions(policy, 10, 30, 3);
  in.scenario = 2;
  in.outcomes = {{"goal", 8}, {"collision", 2}};
  for (int s = 0; s < 40; ++s) {
    const double t = s / 40.0;
    in.trajectory.push_back({0, s, "Hero", 20.3 * t, 20.3 * t, 10.5 * std::sin(M_PI * t)});
    in.trajectory.push_back({0, s, "Friend", 20.3 * t, 23.3 * t, 10.5 * std::sin(M_PI * t)});
    in.trajectory.push_back({0, s, "Adversary", 20 - 10 * t, 10 * t, 10});
  }
  for (int e = 0; e < 400; ++e) {
    for (const char* sc : {"scenario1", "scenario2"}) {
      TrainingEpisode t;
      t.episode = e;
      t.scenario = sc;
      t.goal = (e * 7 + (sc[8] - '0')) % 10 < 3 + e / 60;
      t.collision = !t.goal;
      t.evasion = e % 3 == 0;
      t.reward = 0.1 * e - 5;
      t.closest_approach = 1.0 + e / 100.0;
      in.training_log.push_back(t);
    }
  }
  ExplainOptions o;
  o.deletion.max_decisions = 100;
  o.deletion.random_orders = 3;
  o.permutation.max_decisions = 200;
  o.permutation.repeats = 2;
  o.ig.max_decisions = 40;
  o.partial_dependence.max_samples = 30;
  return explain(in, o);
}

TEST(ReportWriterTest, WritesJsonAndCsvs) {
  const ExplainReport r = sampleReport();
  const fs::path dir = fs::temp_directory_path() / "xai_report_data_test";
  fs::remove_all(dir);
  writeReportData(r, dir.string());
  for (const char* f :
       {"metrics.json", "saliency.csv", "grouped_saliency.csv", "action_distance.csv",
        "entropy_episode.csv", "confident_ratio.csv", "partial_dependence.csv",
        "deletion_curve.csv", "ig_completeness.csv", "consistency.csv", "kl_distance.csv",
        "randomisation.csv", "trajectory.csv", "training_log.csv"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
    EXPECT_GT(fs::file_size(dir / f), 20u) << f;
  }
  const auto j = nlohmann::json::parse(slurp(dir / "metrics.json"));
  const auto& s = j.at("summary");
  for (const char* k :
       {"spearman_mean", "spearman_std", "transparency", "confident_ratio", "ig_completeness_error",
        "randomisation_spearman", "deletion_auc_saliency", "deletion_auc_random"}) {
    EXPECT_TRUE(s.contains(k)) << k;
    EXPECT_TRUE(s.at(k).is_number()) << k;
  }
  EXPECT_DOUBLE_EQ(s.at("transparency").get<double>(), r.transparency);
  EXPECT_DOUBLE_EQ(j.at("paper").at("transparency").get<double>(), 0.794);
  EXPECT_EQ(j.at("saliency").at("features").size(), 36u);
  EXPECT_EQ(j.at("consistency").at("pairs").size(), 10u);
  EXPECT_EQ(j.at("integrated_gradients").at("completeness").size(), 4u);
  EXPECT_EQ(summaryJson(r), s);
  const std::string sal = slurp(dir / "saliency.csv");
  EXPECT_EQ(sal.rfind("feature,group,mean_abs_saliency", 0), 0u);
  EXPECT_NE(slurp(dir / "action_distance.csv").find("freq_strafe_left"), std::string::npos);
  fs::remove_all(dir);
}

TEST(ReportWriterTest, TableThreeTextShowsOursBesidePaper) {
  ExplainReport r;
  r.scenario = 2;
  r.consistency.mean = 0.9971;
  r.consistency.std = 0.0012;
  r.transparency = 0.81234;
  r.confident_ratio = 0.7;
  r.latency.mean_us = 2.5;
  r.latency.std_us = 0.5;
  r.latency.decision_rate_hz = 400000;
  const std::string t = tableThreeText({&r});
  EXPECT_NE(t.find("0.997 +- 0.001"), std::string::npos) << t;
  EXPECT_NE(t.find("0.995 +- 0.002"), std::string::npos) << t;
  EXPECT_NE(t.find("0.812"), std::string::npos) << t;
  EXPECT_NE(t.find("0.794"), std::string::npos) << t;
  EXPECT_NE(t.find("70.0% (t=0.90)"), std::string::npos) << t;
  EXPECT_NE(t.find("71.9%"), std::string::npos) << t;
  EXPECT_NE(t.find("17951"), std::string::npos) << t;
}

TEST(ReportWriterTest, PlotScriptProducesPngsAndHtmlShowsThem) {
  if (findPython().empty()) GTEST_SKIP() << "no python3 with matplotlib";
  const ExplainReport r = sampleReport();
  const fs::path dir = fs::temp_directory_path() / "xai_report_plot_test";
  fs::remove_all(dir);
  const std::string script = std::string(UTM_SOURCE_DIR) + "/tools/plot_xai.py";
  ASSERT_TRUE(fs::exists(script));
  const int status = writeReport(r, dir.string(), script);
  ASSERT_EQ(status, 0) << slurp(dir / "plot_xai.log");
  const std::string html = slurp(dir / "report.html");
  for (const char* f :
       {"saliency_top.png", "saliency_grouped.png", "action_distance.png", "entropy_episode.png",
        "confident_ratio.png", "partial_dependence.png", "deletion_curve.png",
        "ig_completeness.png", "trajectory_ep0.png", "training_curves.png"}) {
    ASSERT_TRUE(fs::exists(dir / f)) << f;
    EXPECT_GT(fs::file_size(dir / f), 5000u) << f;
    EXPECT_EQ(slurp(dir / f).substr(1, 3), "PNG") << f;
    EXPECT_NE(html.find(std::string("src=\"") + f + "\""), std::string::npos) << f;
  }
  EXPECT_NE(html.find("Table III"), std::string::npos);
  EXPECT_NE(html.find("0.794"), std::string::npos);  // paper value beside ours
  if (const char* keep = std::getenv("XAI_KEEP_REPORT"); keep == nullptr) fs::remove_all(dir);
}

TEST(ReportWriterTest, PlotScriptFailsCleanlyOnMissingDir) {
  if (findPython().empty()) GTEST_SKIP() << "no python3 with matplotlib";
  const fs::path dir = fs::temp_directory_path() / "xai_report_empty_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string script = std::string(UTM_SOURCE_DIR) + "/tools/plot_xai.py";
  EXPECT_EQ(runPlotScript(script, dir.string()), 1);  // no CSVs: nothing to draw
  fs::remove_all(dir);
}

}  // namespace
}  // namespace utm::xai
