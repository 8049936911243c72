// Where the `utm` program finds its shipped data (the share dir): the trained policies
// (policy/*.ckpt, policy/paper/, policy/robust/), the stock scenarios (scenarios/stock/), the
// corridors (scenarios/corridors/), the regression cases (scenarios/regression/) and the plot
// scripts (tools/plot_*.py), in the source tree's layout, so the relative checkpoint paths
// inside the stock scenario files (`../../policy/...`) hold in both places.
//
// The share dir is the first of:
//   1. $UTM_DATA_DIR, when set and non-empty (taken as given);
//   2. <folder of the running program>/../share/utm, when it has a policy/ folder: an installed
//      program (PREFIX/bin/utm finds PREFIX/share/utm wherever PREFIX was moved to);
//   3. the source tree the program was built from, when it still has a policy/ folder: a
//      program run from its build tree;
//   4. the working directory (".").
// Only defaults go through it: a path given on the command line or in a file keeps its own
// meaning (relative to the working directory or to the file).
#pragma once

#include <filesystem>
#include <string>

namespace utm::tools {

/// The share dir (see above) of this process: findDataDir($UTM_DATA_DIR, /proc/self/exe,
/// UTM_SOURCE_DIR); looked up once, on the first call.
const std::filesystem::path& dataDir();

/// The lookup of dataDir() on given inputs: `env` the value of UTM_DATA_DIR (nullptr when
/// unset), `exe` the running program's path ("" when unknown), `source_dir` the source tree.
std::filesystem::path findDataDir(const char* env, const std::filesystem::path& exe,
                                  const std::filesystem::path& source_dir);

/// `relative` (a path in the source tree's layout, e.g. "policy/hero_corridor.ckpt") inside
/// dataDir(), as a string; an absolute `relative` is returned unchanged.
std::string shippedPath(const std::string& relative);

}  // namespace utm::tools
