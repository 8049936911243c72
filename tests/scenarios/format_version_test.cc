#include "scenarios/format_version.h"

#include <gtest/gtest.h>

#include <string>

#include "scenarios/corridor_loader.h"
#include "scenarios/loader.h"
#include "tests/scenarios/bad_files.h"

namespace utm::scenario {
namespace {

using testing::expectError;

constexpr const char* kScenario = R"(airspace {
  min { x: -10 y: -10 z: 0 }
  max { x: 30 y: 30 z: 20 }
}
agent {
  id: "hero"
  role: HERO
  start { x: 0 y: 0 z: 0 }
  goal { x: 20.3 y: 20.3 z: 0 }
}
)";

constexpr const char* kCorridor = R"(name: "t"
volume { min { x: 0 y: 0 z: 0 } max { x: 400 y: 100 z: 60 } }
altitude_min_m: 20
altitude_max_m: 40
vertiport { id: "A" position { x: 30 y: 50 z: 0 } pad_radius_m: 10 }
vertiport { id: "B" position { x: 370 y: 50 z: 0 } pad_radius_m: 10 }
demand { concurrent { flights: 10 } }
)";

TEST(FormatVersionTest, AbsentOrCurrentVersionLoads) {
  EXPECT_FALSE(parseScenario(kScenario, "s.pbtxt", "").has_format_version());
  const Scenario s = parseScenario(std::string("format_version: 1\n") + kScenario, "s.pbtxt", "");
  EXPECT_EQ(s.format_version(), kScenarioFormatVersion);
  const CorridorScenario c = parseCorridor(std::string(kCorridor) + "format_version: 1\n", "c");
  EXPECT_EQ(c.format_version(), kCorridorFormatVersion);
}

TEST(FormatVersionTest, NewerScenarioIsRefusedAtTheField) {
  const ScenarioError e = expectError(
      [] { parseScenario(std::string(kScenario) + "format_version: 2\n", "s.pbtxt", ""); });
  EXPECT_STREQ(e.what(),
               "s.pbtxt:11:1: error: format_version 2 is newer than this utm supports (1)");
  EXPECT_EQ(e.field_path(), "format_version");
}

TEST(FormatVersionTest, NewerCorridorIsRefusedAtTheField) {
  const ScenarioError e =
      expectError([] { parseCorridor(std::string("format_version: 7\n") + kCorridor, "c.pbtxt"); });
  EXPECT_STREQ(e.what(),
               "c.pbtxt:1:1: error: format_version 7 is newer than this utm supports (1)");
}

TEST(FormatVersionTest, NewerFileWithUnknownFieldsGetsTheVersionError) {
  // A future file: a field this schema lacks, then its version.
  const std::string text = std::string(kCorridor) +
                           "future_section { speed_mps: 3 }\n"
                           "mix { cooperative: 1 }\n"
                           "format_version: 2\n";
  const ScenarioError e = expectError([&] { parseCorridor(text, "c.pbtxt"); });
  EXPECT_STREQ(e.what(),
               "c.pbtxt:10:1: error: format_version 2 is newer than this utm supports (1)");
  // The same unknown field in a current-version file stays a located syntax error.
  const ScenarioError syntax = expectError(
      [&] { parseCorridor(std::string(kCorridor) + "future_section { }\n", "c.pbtxt"); });
  EXPECT_EQ(syntax.line(), 8);
  EXPECT_NE(std::string(syntax.what()).find("has no field named \"future_section\""),
            std::string::npos);
}

TEST(FormatVersionTest, VersionBelowOneIsRefused) {
  const ScenarioError e = expectError(
      [] { parseScenario(std::string("format_version: 0\n") + kScenario, "s.pbtxt", ""); });
  EXPECT_EQ(e.line(), 1);
  EXPECT_EQ(e.column(), 1);
  EXPECT_NE(std::string(e.what()).find("format_version = 0: must be >= 1"), std::string::npos);
}

}  // namespace
}  // namespace utm::scenario
