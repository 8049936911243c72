// regressJournalParameters: the recorded parameters of a `utm regress` journal change with every
// file a case reads (the case, its golden, its checkpoints and its OctoMap), so --resume refuses
// a journal whose inputs changed.
#include "tools/experiments/regress_journal.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace utm::experiments {
namespace {

namespace fs = std::filesystem;

const fs::path kGood = fs::path(UTM_TEST_DATA) / "scenarios/good";

TEST(RegressJournalTest, ParametersCoverTheCheckpointsAndTheOctomapACaseReads) {
  const fs::path dir = fs::path(testing::TempDir()) / "regress_journal_test";
  fs::remove_all(dir);
  fs::create_directories(dir / "fixtures");
  for (const char* f : {"placeholder_map.bt", "placeholder_policy.ckpt"}) {
    fs::copy_file(kGood / "fixtures" / f, dir / "fixtures" / f);
  }
  fs::copy_file(kGood / "policy_and_octomap.pbtxt", dir / "case.pbtxt");
  const std::string before = regressJournalParameters({dir / "case.pbtxt"}, false, "");
  EXPECT_NE(before.find("input case.pbtxt fixtures/placeholder_map.bt=fnv1a64:"), std::string::npos)
      << before;
  EXPECT_NE(before.find("input case.pbtxt fixtures/placeholder_policy.ckpt=fnv1a64:"),
            std::string::npos)
      << before;
  EXPECT_EQ(regressJournalParameters({dir / "case.pbtxt"}, false, ""), before);

  // A changed OctoMap, then a changed checkpoint: the parameters differ each time.
  std::ofstream(dir / "fixtures/placeholder_map.bt", std::ios::app) << '\0';
  const std::string map_changed = regressJournalParameters({dir / "case.pbtxt"}, false, "");
  EXPECT_NE(map_changed, before);
  std::ofstream(dir / "fixtures/placeholder_policy.ckpt", std::ios::app) << "retrained";
  EXPECT_NE(regressJournalParameters({dir / "case.pbtxt"}, false, ""), map_changed);

  // A case that does not load is recorded as such, not an exception.
  std::ofstream(dir / "broken.pbtxt") << "agent { role: HERO ";
  const std::string broken = regressJournalParameters({dir / "broken.pbtxt"}, false, "");
  EXPECT_NE(broken.find("input broken.pbtxt=(does not load)"), std::string::npos) << broken;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace utm::experiments
