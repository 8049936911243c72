#include "tools/experiments/json_format_version.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace utm::experiments {
namespace {

// The message checkJsonFormatVersion throws for `text`, "" when it accepts it.
std::string errorOf(const std::string& text, int supported = 1) {
  try {
    checkJsonFormatVersion(nlohmann::json::parse(text), text, "f.json", supported);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(JsonFormatVersionTest, AbsentOrSupportedVersionsPass) {
  EXPECT_EQ(errorOf(R"({"metrics": {}})"), "");
  EXPECT_EQ(errorOf(R"({"format_version": 1})"), "");
  EXPECT_EQ(errorOf(R"({"format_version": 2})", 2), "");
}

TEST(JsonFormatVersionTest, NewerVersionIsLocatedAtItsValue) {
  EXPECT_EQ(errorOf("{\n  \"scenario\": \"a.pbtxt\",\n  \"format_version\": 2\n}"),
            "f.json:3:21: error: format_version 2 is newer than this utm supports (1)");
}

TEST(JsonFormatVersionTest, NestedOrQuotedLookalikesAreNotTheMember) {
  // The key inside a nested object and inside a string value come first in the text; the
  // top-level member is the one located.
  const std::string text =
      R"({"a": {"format_version": 1}, "b": "\"format_version\": 9", "format_version": 3})";
  EXPECT_EQ(errorOf(text),
            "f.json:1:78: error: format_version 3 is newer than this utm supports (1)");
}

TEST(JsonFormatVersionTest, NonIntegerAndNonPositiveVersionsAreRefused) {
  EXPECT_EQ(errorOf(R"({"format_version": "1"})"),
            R"(f.json:1:20: error: format_version = "1": not an integer)");
  EXPECT_EQ(errorOf(R"({"format_version": 1.5})"),
            "f.json:1:20: error: format_version = 1.5: not an integer");
  EXPECT_EQ(errorOf(R"({"format_version": 0})"),
            "f.json:1:20: error: format_version = 0: must be >= 1 (this utm supports 1 to 1)");
}

}  // namespace
}  // namespace utm::experiments
