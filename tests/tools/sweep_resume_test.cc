// `utm sweep` interrupted by SIGKILL after some runs are journaled continues with --resume and
// ends with exactly the outputs of an uninterrupted sweep; --resume with other parameters is
// refused.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/tools/utm_process.h"

namespace {

namespace fs = std::filesystem;
using utm::test::runUtm;
using utm::test::spawnUtm;
using utm::test::waitUtm;

const std::string kCorridor =
    std::string(UTM_SOURCE_DIR) + "/scenarios/regression/corridor_01_f4.corridor.pbtxt";

std::vector<std::string> sweepArgs(const fs::path& out, bool resume) {
  // Hero runs exercise the journaled decisions (the XAI scores are computed after resuming).
  std::vector<std::string> a = {
      "sweep",         kCorridor, "--densities",  "3,5",   "--seeds",       "2",
      "--controller",  "none",    "--controller", "hero",  "--interceptor", "pursuit",
      "--xai-samples", "100",     "--no-plots",   "--out", out.string()};
  if (resume) a.emplace_back("--resume");
  return a;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int cells(const fs::path& journal) {
  int n = 0;
  std::error_code ec;
  for (fs::directory_iterator it(journal, ec), end; !ec && it != end; it.increment(ec)) {
    n += it->path().extension() == ".cell" ? 1 : 0;
  }
  return n;
}

TEST(SweepResumeTest, KilledSweepResumesToTheUninterruptedOutputs) {
  const fs::path base = fs::temp_directory_path() / "utm_sweep_resume_test";
  fs::remove_all(base);
  const fs::path full = base / "full", killed = base / "killed";
  ASSERT_EQ(waitUtm(spawnUtm(sweepArgs(full, false))), 0);
  EXPECT_FALSE(fs::exists(full / "sweep.journal")) << "the journal outlives a finished sweep";

  const pid_t pid = spawnUtm(sweepArgs(killed, false));
  const fs::path journal = killed / "sweep.journal";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (cells(journal) < 2 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  kill(pid, SIGKILL);
  waitUtm(pid);
  const int done = cells(journal);
  ASSERT_GE(done, 2) << "no runs were journaled";
  ASSERT_FALSE(fs::exists(killed / "sweep.csv")) << "the sweep finished before the kill";
  ASSERT_LT(done, 8);

  // Other parameters than the journal's: refused, the journal kept.
  std::vector<std::string> other = sweepArgs(killed, true);
  other[3] = "3,6";
  EXPECT_EQ(waitUtm(spawnUtm(other)), 2);
  EXPECT_EQ(cells(journal), done);

  const fs::path log = base / "resumed.log";
  ASSERT_EQ(waitUtm(spawnUtm(sweepArgs(killed, true), "/dev/null", log.string())), 0);
  EXPECT_FALSE(fs::exists(journal));
  // Only the runs without a record were flown (one progress line "[k/8] ..." each).
  std::istringstream progress(slurp(log));
  int flown = 0;
  for (std::string line; std::getline(progress, line);) flown += line.starts_with("[") ? 1 : 0;
  EXPECT_EQ(flown, 8 - done);
  for (const char* f :
       {"sweep.csv", "sweep_runs.csv", "sweep_parameters.csv", "report.md", "sweep.json"}) {
    const std::string a = slurp(full / f);
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_EQ(a, slurp(killed / f)) << f << " differs from the uninterrupted sweep's";
  }
  fs::remove_all(base);
}

TEST(SweepResumeTest, ResumeWithoutAJournalRunsTheWholeSweep) {
  const fs::path out = fs::temp_directory_path() / "utm_sweep_resume_fresh_test";
  fs::remove_all(out);
  ASSERT_EQ(runUtm("sweep " + kCorridor +
                   " --densities 2 --controller none --interceptor pursuit --no-plots --resume "
                   "--out " +
                   out.string()),
            0);
  EXPECT_TRUE(fs::exists(out / "sweep.json"));
  EXPECT_FALSE(fs::exists(out / "sweep.journal"));
  fs::remove_all(out);
}

TEST(SweepResumeTest, BadInputWritesNothing) {
  const fs::path out = fs::temp_directory_path() / "utm_sweep_resume_bad_test";
  fs::remove_all(out);
  EXPECT_EQ(runUtm("sweep /nonexistent.pbtxt --densities 2 --no-plots --out " + out.string()), 2);
  EXPECT_FALSE(fs::exists(out));
  // File names that are not text would end in sweep.json: refused before any run.
  const std::string none = " --densities 2 --controller none --interceptor pursuit --no-plots ";
  EXPECT_EQ(runUtm("sweep " + kCorridor + none + "--out '" + out.string() + "\xff'"), 2);
  const fs::path ckpt = fs::temp_directory_path() / "utm_sweep_resume_a\xff.ckpt";
  fs::copy_file(fs::path(UTM_SOURCE_DIR) / "policy/adversary_phase2.ckpt", ckpt,
                fs::copy_options::overwrite_existing);
  EXPECT_EQ(runUtm("sweep " + kCorridor +
                   " --densities 2 --controller none --no-plots --adversary-policy '" +
                   ckpt.string() + "' --out " + out.string()),
            2);
  fs::remove(ckpt);
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
