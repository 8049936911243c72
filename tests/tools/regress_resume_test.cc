// `utm regress` interrupted by SIGKILL after some cases are journaled continues with --resume:
// the same result lines (up to the timing column) and summary as an uninterrupted run, and with
// --update the same goldens, every one naming the same commit and command; --resume with a
// changed case file is refused.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/tools/utm_process.h"

namespace {

namespace fs = std::filesystem;
using utm::test::spawnUtm;
using utm::test::waitUtm;

const std::vector<std::string> kCases = {"corridor_01_f4.corridor", "corridor_09_f6.corridor",
                                         "phase1_seed3", "phase1_seed8"};

// A folder with copies of a few small regression cases and their goldens.
void makeCases(const fs::path& dir, bool goldens) {
  fs::create_directories(dir);
  const fs::path src = fs::path(UTM_SOURCE_DIR) / "scenarios/regression";
  for (const std::string& c : kCases) {
    fs::copy_file(src / (c + ".pbtxt"), dir / (c + ".pbtxt"));
    if (goldens) fs::copy_file(src / (c + ".golden.json"), dir / (c + ".golden.json"));
  }
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The output with the time_s column (characters 48 to 56 of a result line) blanked.
std::string withoutTimes(const std::string& text) {
  std::istringstream in(text);
  std::string out, line;
  while (std::getline(in, line)) {
    if (line.size() > 56 && line.find(" scenarios, ") == std::string::npos) {
      line.replace(48, 8, 8, '#');
    }
    out += line + "\n";
  }
  return out;
}

int records(const fs::path& journal) {
  int n = 0;
  std::error_code ec;
  for (fs::directory_iterator it(journal, ec), end; !ec && it != end; it.increment(ec)) {
    n += it->path().extension() == ".rec" ? 1 : 0;
  }
  return n;
}

// Starts `args`, kills it with SIGKILL once `journal` holds a case record; returns the count.
int killAfterFirstCase(const std::vector<std::string>& args, const fs::path& journal) {
  const pid_t pid = spawnUtm(args);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (records(journal) < 1 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  kill(pid, SIGKILL);
  waitUtm(pid);
  return records(journal);
}

TEST(RegressResumeTest, KilledRunResumesToTheUninterruptedLinesAndSummary) {
  const fs::path base = fs::temp_directory_path() / "utm_regress_resume_test";
  fs::remove_all(base);
  const fs::path full = base / "full", killed = base / "killed";
  makeCases(full, true);
  makeCases(killed, true);
  ASSERT_EQ(waitUtm(spawnUtm({"regress", full.string()}, (base / "full.txt").string())), 0);
  EXPECT_FALSE(fs::exists(full / ".regress.journal"));

  const fs::path journal = killed / ".regress.journal";
  const int done = killAfterFirstCase({"regress", killed.string()}, journal);
  ASSERT_GE(done, 1);
  ASSERT_LT(done, static_cast<int>(kCases.size())) << "the run finished before the kill";

  // A case file changed since the interrupted run: refused, the journal kept.
  const fs::path changed = killed / (kCases.back() + ".pbtxt");
  const std::string original = slurp(changed);
  std::ofstream(changed, std::ios::app) << "# changed\n";
  EXPECT_EQ(waitUtm(spawnUtm({"regress", killed.string(), "--resume"})), 2);
  EXPECT_EQ(records(journal), done);
  std::ofstream(changed, std::ios::binary | std::ios::trunc) << original;

  ASSERT_EQ(
      waitUtm(spawnUtm({"regress", killed.string(), "--resume"}, (base / "killed.txt").string())),
      0);
  EXPECT_FALSE(fs::exists(journal));
  const std::string a = slurp(base / "full.txt");
  EXPECT_NE(a.find("4 scenarios, 0 failed, 0 stale"), std::string::npos) << a;
  EXPECT_EQ(withoutTimes(a), withoutTimes(slurp(base / "killed.txt")));
  fs::remove_all(base);
}

TEST(RegressResumeTest, KilledUpdateResumesToTheSameGoldens) {
  const fs::path base = fs::temp_directory_path() / "utm_regress_resume_update_test";
  fs::remove_all(base);
  const fs::path full = base / "full", killed = base / "killed";
  makeCases(full, false);
  makeCases(killed, false);
  const std::vector<std::string> update = {"--update", "--reason", "resume test"};
  std::vector<std::string> args = {"regress", full.string()};
  args.insert(args.end(), update.begin(), update.end());
  ASSERT_EQ(waitUtm(spawnUtm(args)), 0);

  args[1] = killed.string();
  const int done = killAfterFirstCase(args, killed / ".regress.journal");
  ASSERT_GE(done, 1);
  ASSERT_LT(done, static_cast<int>(kCases.size())) << "the run finished before the kill";
  args.emplace_back("--resume");
  ASSERT_EQ(waitUtm(spawnUtm(args)), 0);

  std::string commit, command;
  for (const std::string& c : kCases) {
    const auto a = nlohmann::json::parse(slurp(full / (c + ".golden.json")));
    auto b = nlohmann::json::parse(slurp(killed / (c + ".golden.json")));
    EXPECT_EQ(a["metrics"], b["metrics"]) << c;
    EXPECT_EQ(b["provenance"]["reason"], "resume test");
    if (commit.empty()) {
      commit = b["provenance"]["commit"];
      command = b["provenance"]["command"];
    }
    EXPECT_EQ(b["provenance"]["commit"], commit) << c << ": one run, one commit";
    EXPECT_EQ(b["provenance"]["command"], command) << c;
  }
  EXPECT_EQ(command.find("--resume"), std::string::npos) << command;
  fs::remove_all(base);
}

}  // namespace
