#include "tools/provenance.h"

#include <array>
#include <cstdio>

namespace utm::tools {

namespace {
std::string g_command_line;

std::string capture(const std::string& cmd) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return out;
  std::array<char, 256> buf{};
  while (fgets(buf.data(), buf.size(), p) != nullptr) out += buf.data();
  pclose(p);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

// `git rev-parse ARGS HEAD` of the source tree, "-dirty" appended for uncommitted changes.
std::string commitOfSourceTree(const std::string& rev_parse_args) {
  const std::string dir = UTM_SOURCE_DIR;
  const std::string head =
      capture("git -C '" + dir + "' rev-parse " + rev_parse_args + "HEAD 2>/dev/null");
  if (head.empty()) return "unknown";
  const std::string dirty =
      capture("git -C '" + dir + "' status --porcelain --untracked-files=no 2>/dev/null");
  return dirty.empty() ? head : head + "-dirty";
}
}  // namespace

void setCommandLine(int argc, char** argv) {
  g_command_line.clear();
  for (int i = 0; i < argc; ++i) {
    if (i > 0) g_command_line += ' ';
    g_command_line += argv[i];
  }
}

std::string commandLine() { return g_command_line; }

std::string gitCommit() { return commitOfSourceTree(""); }

std::string gitShortCommit() { return commitOfSourceTree("--short "); }

}  // namespace utm::tools
