// The check every fuzz target uses for a property its entry point promises: prints the broken
// promise and aborts, so that libFuzzer (or replay_main.cc) records the input as a crash.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

namespace utm::fuzz {

/// Aborts with `what` (and `detail`, e.g. the exception message) on stderr unless `ok`.
inline void require(bool ok, const char* what, const std::string& detail = "") {
  if (ok) return;
  std::fprintf(stderr, "fuzz target: %s%s%s\n", what, detail.empty() ? "" : ": ", detail.c_str());
  std::abort();
}

}  // namespace utm::fuzz
