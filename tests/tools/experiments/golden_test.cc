#include "tools/experiments/golden.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace utm::experiments {
namespace {

namespace fs = std::filesystem;

TEST(GoldenTest, RoundTripsCheckpointsAndProvenance) {
  const fs::path f = fs::temp_directory_path() / "utm_golden_test.json";
  Golden g;
  g.scenario = "s.pbtxt";
  g.metrics = {{"steps", 65.0}, {"min_sep_friend", 3.25}};
  g.checkpoints = {{"../../policy/hero.ckpt", "fnv1a64:0123456789abcdef"}};
  g.provenance = GoldenProvenance{"engine fix", "abc1234", "utm regress d --update"};
  writeGolden(f, g);
  const Golden r = readGolden(f);
  EXPECT_EQ(r.scenario, "s.pbtxt");
  EXPECT_EQ(r.metrics, g.metrics);
  EXPECT_EQ(r.checkpoints, g.checkpoints);
  ASSERT_TRUE(r.provenance.has_value());
  EXPECT_EQ(r.provenance->reason, "engine fix");
  EXPECT_EQ(r.provenance->commit, "abc1234");
  EXPECT_EQ(r.provenance->command, "utm regress d --update");
  fs::remove(f);
}

TEST(GoldenTest, ReadsGoldensWithoutProvenanceAndRejectsBadFiles) {
  const fs::path f = fs::temp_directory_path() / "utm_golden_old_test.json";
  std::ofstream(f) << R"({"metrics": {"steps": 41.0}, "scenario": "x.pbtxt",
                          "tolerance": {"abs": 0.5, "rel": 0}})";
  const Golden g = readGolden(f);
  EXPECT_FALSE(g.provenance.has_value());
  EXPECT_TRUE(g.checkpoints.empty());
  EXPECT_EQ(g.abs_tol, 0.5);
  std::ofstream(f) << R"({"scenario": "x.pbtxt"})";
  EXPECT_THROW(readGolden(f), std::runtime_error);
  std::ofstream(f) << "not json";
  EXPECT_THROW(readGolden(f), std::runtime_error);
  // Invalid UTF-8 in a string: located, the byte escaped in the message.
  std::ofstream(f) << "{\"metrics\": {},\n \"scenario\": \"x\xff.pbtxt\"}";
  try {
    readGolden(f);
    ADD_FAILURE() << "a golden with invalid UTF-8 was read";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(f.string() + ":2:", 0), 0u) << what;
    EXPECT_NE(what.find("error: not JSON"), std::string::npos) << what;
    EXPECT_EQ(what.find('\xff'), std::string::npos) << what;
  }
  fs::remove(f);
  EXPECT_THROW(readGolden(f), std::runtime_error);
}

TEST(GoldenTest, WritesItsFormatVersionAndRefusesANewerOne) {
  const fs::path f = fs::temp_directory_path() / "utm_golden_version_test.json";
  Golden g;
  g.scenario = "s.pbtxt";
  g.metrics = {{"steps", 65.0}};
  writeGolden(f, g);
  std::ifstream written(f);
  const nlohmann::json j = nlohmann::json::parse(written);
  EXPECT_EQ(j["format_version"], kGoldenFormatVersion);
  std::ofstream(f) << "{\"metrics\": {\"steps\": 41.0},\n \"format_version\": 2}\n";
  try {
    readGolden(f);
    ADD_FAILURE() << "a newer golden was read";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              f.string() + ":2:20: error: format_version 2 is newer than this utm supports (1)");
  }
  fs::remove(f);
}

TEST(GoldenTest, ComparesWithinAbsoluteAndRelativeTolerance) {
  Golden g;
  g.abs_tol = 0.1;
  g.rel_tol = 0.01;
  g.metrics = {{"a", 100.0}, {"b", 0.0}};
  EXPECT_EQ(compareMetrics(g, {{"a", 101.1}, {"b", 0.1}, {"extra", 5}}).moved, 0);
  MetricComparison c = compareMetrics(g, {{"a", 101.2}, {"b", 0.0}});
  EXPECT_EQ(c.moved, 1);
  EXPECT_EQ(c.first, "a: 100 -> 101.2");
  c = compareMetrics(g, {{"b", 0.5}});
  EXPECT_EQ(c.moved, 2);
  EXPECT_EQ(c.first, "a: missing");
}

}  // namespace
}  // namespace utm::experiments
