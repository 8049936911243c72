// Test helpers shared by the scenarios/ tests: a table row per malformed file of a test-data
// folder and the located ScenarioError it must produce (loader_test.cc, corridor_loader_test.cc),
// and expectError.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <span>
#include <string>

#include "scenarios/scenario_error.h"

namespace utm::scenario::testing {

/// Runs `f`, expecting a ScenarioError, and returns it.
template <class F>
ScenarioError expectError(F&& f) {
  try {
    f();
  } catch (const ScenarioError& e) {
    return e;
  }
  ADD_FAILURE() << "no ScenarioError thrown";
  return ScenarioError("", 0, 0, "", "");
}

/// One malformed file and its expected error.
struct BadCase {
  const char* name;  ///< file name without .pbtxt
  int line;          ///< expected 1-based location
  int column;
  const char* path;    ///< expected field path ("" for syntax errors)
  const char* detail;  ///< expected start of the message after "error: "
};

/// gtest parameter name of a row: its file name.
inline std::string badCaseName(const ::testing::TestParamInfo<BadCase>& info) {
  return info.param.name;
}

/// Loads `dir`/c.name.pbtxt with `load` (a loader taking the path) and checks the ScenarioError
/// against the row: file, line, column, field path, message prefix, one line.
template <class Load>
void expectLocatedError(const std::filesystem::path& dir, const BadCase& c, Load load) {
  const std::filesystem::path file = dir / (std::string(c.name) + ".pbtxt");
  ASSERT_TRUE(std::filesystem::exists(file)) << file;
  try {
    load(file);
    ADD_FAILURE() << "no ScenarioError thrown for " << file;
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), file.string());
    EXPECT_EQ(e.line(), c.line) << e.what();
    EXPECT_EQ(e.column(), c.column) << e.what();
    EXPECT_EQ(e.field_path(), c.path) << e.what();
    const std::string prefix = file.string() + ":" + std::to_string(c.line) + ":" +
                               std::to_string(c.column) + ": error: " + c.detail;
    EXPECT_EQ(std::string(e.what()).substr(0, prefix.size()), prefix) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  }
}

/// Checks that the .pbtxt files of `dir` are exactly the table's rows (no duplicate rows);
/// returns the number of files.
inline std::size_t expectOneRowPerFile(const std::filesystem::path& dir,
                                       std::span<const BadCase> cases) {
  std::set<std::string> expected;
  for (const BadCase& c : cases) expected.insert(c.name);
  EXPECT_EQ(expected.size(), cases.size()) << "duplicate rows";
  std::set<std::string> on_disk;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() == ".pbtxt") on_disk.insert(entry.path().stem().string());
  }
  EXPECT_EQ(on_disk, expected);
  return on_disk.size();
}

}  // namespace utm::scenario::testing
