#include "tools/experiments/regression.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace utm::experiments {
namespace {

namespace fs = std::filesystem;

const fs::path kCases = fs::path(UTM_SOURCE_DIR) / "scenarios/regression";

// A fresh temporary folder, removed again by the destructor.
struct TempDir {
  explicit TempDir(const std::string& name) : path(fs::temp_directory_path() / name) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  fs::path path;
};

std::vector<CaseReport> regress(const fs::path& dir, bool update, RegressionSummary* out = nullptr,
                                const std::string& reason = "test") {
  RegressionOptions o;
  o.dir = dir;
  o.update = update;
  o.provenance = {reason, "abc1234", "utm regress test"};
  std::vector<CaseReport> lines;
  const RegressionSummary s = runRegression(o, [&](const CaseReport& r) { lines.push_back(r); });
  if (out != nullptr) *out = s;
  return lines;
}

// The line called `name`; a line with status kError and detail "no line NAME" when missing.
CaseReport line(const std::vector<CaseReport>& lines, const std::string& name) {
  for (const CaseReport& r : lines) {
    if (r.name == name) return r;
  }
  return {name, CaseStatus::kError, 0, "no line " + name};
}

TEST(RegressionTest, DetectsAMovedMetricAndUpdatesWithProvenance) {
  TempDir dir("utm_regression_test");
  fs::copy_file(kCases / "corridor_02_f8.corridor.pbtxt", dir.path / "c.corridor.pbtxt");
  fs::copy_file(kCases / "phase2_seed3.pbtxt", dir.path / "p.pbtxt");
  RegressionSummary s;
  auto lines = regress(dir.path, false, &s);  // no goldens yet
  EXPECT_EQ(s.cases, 2);
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(line(lines, "p").status, CaseStatus::kNew);

  lines = regress(dir.path, true, &s);
  EXPECT_TRUE(s.ok());
  EXPECT_EQ(line(lines, "c.corridor").status, CaseStatus::kUpdate);
  const Golden g = readGolden(dir.path / "c.corridor.golden.json");
  ASSERT_TRUE(g.provenance.has_value());
  EXPECT_EQ(g.provenance->reason, "test");
  EXPECT_EQ(g.provenance->commit, "abc1234");
  EXPECT_EQ(g.scenario, "c.corridor.pbtxt");
  EXPECT_TRUE(g.checkpoints.empty());  // scripted baselines only

  lines = regress(dir.path, false, &s);
  EXPECT_TRUE(s.ok());
  EXPECT_EQ(line(lines, "c.corridor").status, CaseStatus::kPass);
  // Corridor cases carry their invariants as lines of their own.
  EXPECT_EQ(line(lines, "c.corridor/partners_clear").status, CaseStatus::kPass);
  EXPECT_EQ(line(lines, "c.corridor/mvp_not_worse").status, CaseStatus::kPass);

  // Tamper with one golden value: the case must fail.
  Golden tampered = g;
  tampered.metrics.at("mvp.steps") += 1;
  writeGolden(dir.path / "c.corridor.golden.json", tampered);
  lines = regress(dir.path, false, &s);
  EXPECT_EQ(s.failed, 1);
  EXPECT_EQ(line(lines, "c.corridor").status, CaseStatus::kFail);
  EXPECT_NE(line(lines, "c.corridor").detail.find("mvp.steps"), std::string::npos);
}

TEST(RegressionTest, UpdateNeedsAReasonAndAnEmptyFolderIsAnError) {
  TempDir dir("utm_regression_reason_test");
  fs::copy_file(kCases / "phase1_seed3.pbtxt", dir.path / "p.pbtxt");
  EXPECT_THROW(regress(dir.path, true, nullptr, ""), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir.path / "p.golden.json"));
  TempDir empty("utm_regression_empty_test");
  EXPECT_THROW(regress(empty.path, false), std::invalid_argument);
}

TEST(RegressionTest, ReadsTheStoredGoldensWithoutProvenance) {
  const Golden g = readGolden(kCases / "phase1_seed3.golden.json");
  EXPECT_EQ(g.metrics.at("steps"), 65.0);
  EXPECT_TRUE(g.checkpoints.empty());
}

TEST(RegressionTest, ScriptedPhase1CasesCheckTheLandingStep) {
  const CaseRun run = runCase(kCases / "phase1_seed3.pbtxt");
  ASSERT_EQ(run.invariants.size(), 1u);
  EXPECT_EQ(run.invariants[0].name, "phase1_landing");
  EXPECT_TRUE(run.invariants[0].pass) << run.invariants[0].detail;
  // Nor are cases with obstacles (the route detours) or flown by policies.
  EXPECT_TRUE(runCase(kCases / "buildings_seed3.pbtxt").invariants.empty());
  const CaseRun learned = runCase(fs::path(UTM_SOURCE_DIR) / "scenarios/stock/phase1.pbtxt");
  EXPECT_TRUE(learned.invariants.empty());
  EXPECT_EQ(learned.checkpoints.size(), 1u);
}

TEST(RegressionTest, AChangedCheckpointMakesItsCaseStale) {
  TempDir dir("utm_regression_stale_test");
  fs::copy_file(fs::path(UTM_SOURCE_DIR) / "policy/hero_phase1.ckpt", dir.path / "hero.ckpt");
  std::ifstream in(kCases / "phase1_seed3.pbtxt");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t hero = text.find("role: HERO");
  ASSERT_NE(hero, std::string::npos);
  text.insert(hero, "controller { policy { checkpoint: \"hero.ckpt\" } }\n  ");
  std::ofstream(dir.path / "p.pbtxt") << text;
  RegressionSummary s;
  regress(dir.path, true, &s);
  ASSERT_TRUE(s.ok());
  const Golden g = readGolden(dir.path / "p.golden.json");
  ASSERT_EQ(g.checkpoints.size(), 1u);
  EXPECT_EQ(g.checkpoints.begin()->first, "hero.ckpt");
  EXPECT_EQ(g.checkpoints.begin()->second.rfind("fnv1a64:", 0), 0u);
  auto lines = regress(dir.path, false, &s);
  EXPECT_TRUE(s.ok());
  EXPECT_EQ(line(lines, "p").status, CaseStatus::kPass);

  std::ofstream(dir.path / "hero.ckpt", std::ios::app) << "retrained";
  lines = regress(dir.path, false, &s);
  EXPECT_EQ(s.stale, 1);
  EXPECT_EQ(s.failed, 0);  // not a metric failure
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(line(lines, "p").status, CaseStatus::kStale);
  EXPECT_NE(line(lines, "p").detail.find("hero.ckpt changed"), std::string::npos);
  EXPECT_NE(line(lines, "p").detail.find("--update --reason"), std::string::npos);
}

}  // namespace
}  // namespace utm::experiments

namespace utm::experiments {
namespace {

TEST(RegressionTest, TheCaseKindComesFromTheContentNotTheName) {
  TempDir dir("utm_regress_kind_test");
  const fs::path kSrc = fs::path(UTM_SOURCE_DIR) / "scenarios" / "regression";
  fs::copy_file(kSrc / "corridor_02_f8.corridor.pbtxt", dir.path / "plain_name.pbtxt");
  fs::copy_file(kSrc / "phase1_seed3.pbtxt", dir.path / "looks_like.corridor.pbtxt");
  EXPECT_TRUE(isCorridorCase(dir.path / "plain_name.pbtxt"));
  EXPECT_FALSE(isCorridorCase(dir.path / "looks_like.corridor.pbtxt"));
  const auto lines = regress(dir.path, false);
  EXPECT_EQ(line(lines, "plain_name").status, CaseStatus::kNew);
  EXPECT_EQ(line(lines, "looks_like.corridor").status, CaseStatus::kNew);
  EXPECT_EQ(line(lines, "plain_name/mvp_not_worse").status, CaseStatus::kPass);
}

}  // namespace
}  // namespace utm::experiments
