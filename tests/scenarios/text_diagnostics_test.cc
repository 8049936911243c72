#include "scenarios/text_diagnostics.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>

#include "scenarios/corridor.pb.h"
#include "scenarios/scenario.pb.h"
#include "tests/scenarios/bad_files.h"

namespace utm::scenario {
namespace {

namespace fs = std::filesystem;
using ParseInfoTree = google::protobuf::TextFormat::ParseInfoTree;

using testing::expectError;

FieldPath scenarioRoot() { return FieldPath(Scenario::descriptor()); }

TEST(FormatNumber, ShortestRoundTripForm) {
  EXPECT_EQ(formatNumber(0.1), "0.1");
  EXPECT_EQ(formatNumber(-40.0), "-40");
  EXPECT_EQ(formatNumber(1e300), "1e+300");
  EXPECT_EQ(formatNumber(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(formatNumber(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(formatPoint(utm::Vec3(1, -2.5, 0)), "(1, -2.5, 0)");
  EXPECT_EQ(formatBox(utm::Aabb{utm::Vec3(0, 0, 0), utm::Vec3(1, 2, 3)}), "[(0, 0, 0), (1, 2, 3)]");
}

TEST(QuoteText, EscapesAndCuts) {
  EXPECT_EQ(quoteText("a\"b\\c"), "\"a\\\"b\\\\c\"");
  EXPECT_EQ(quoteText(std::string("x\0\n\xff", 4)), "\"x\\x00\\x0a\\xff\"");
  const std::string q = quoteText(std::string(1000, 'a'));
  EXPECT_EQ(q, "\"" + std::string(80, 'a') + "...\"");
}

TEST(IsCleanUtf8, AcceptsUnicodeRejectsControlAndMalformed) {
  EXPECT_TRUE(isCleanUtf8("hero"));
  EXPECT_TRUE(isCleanUtf8("h\xc3\xa9ros \xe2\x9c\x88"));  // "héros ✈"
  EXPECT_FALSE(isCleanUtf8("tab\there"));
  EXPECT_FALSE(isCleanUtf8("\xc3"));          // truncated
  EXPECT_FALSE(isCleanUtf8("\xc0\xaf"));      // overlong '/'
  EXPECT_FALSE(isCleanUtf8("\xed\xa0\x80"));  // surrogate
}

TEST(FieldPathTest, FormatsIndicesAndRejectsUnknownNames) {
  EXPECT_EQ(scenarioRoot()("agent", 1)("start")("x").str(), "agent[1].start.x");
  EXPECT_EQ(scenarioRoot()("agent").str(), "agent");  // a repeated field as a whole
  EXPECT_EQ(scenarioRoot()("simulation", 3)("dt_s").str(), "simulation.dt_s");  // not repeated
  EXPECT_THROW(scenarioRoot()("nope"), std::logic_error);
  EXPECT_THROW(scenarioRoot()("seed")("x"), std::logic_error);  // below a scalar
}

TEST(FieldPathTest, ParsesItsOwnStringForm) {
  for (const char* p : {"agent[1].start.x", "agent", "simulation.dt_s", "obstacle[12].box.min"}) {
    const auto parsed = parseFieldPath(Scenario::descriptor(), p);
    ASSERT_TRUE(parsed.has_value()) << p;
    EXPECT_EQ(parsed->str(), p);
  }
  for (const char* p : {"nope", "agent[x]", "agent[1", "seed.x", "agent[1].", "agent[]"}) {
    EXPECT_FALSE(parseFieldPath(Scenario::descriptor(), p).has_value()) << p;
  }
}

TEST(ParseText, LocatesSyntaxErrorsOneBased) {
  Scenario s;
  ParseInfoTree tree;
  const ScenarioError e =
      expectError([&] { parseText("name: \"x\"\nairspace { min { x: } }\n", "f.pbtxt", s, tree); });
  EXPECT_EQ(e.line(), 2);
  EXPECT_EQ(e.column(), 21);  // the `}` where a value was expected
  EXPECT_EQ(e.field_path(), "");
  EXPECT_EQ(std::string(e.what()).rfind("f.pbtxt:2:21: error: ", 0), 0u) << e.what();
}

TEST(ParseText, UnknownFieldIsLocatedAtItsName) {
  CorridorScenario c;
  ParseInfoTree tree;
  const ScenarioError e =
      expectError([&] { parseText("name: \"x\"\n  volumee { }\n", "c.pbtxt", c, tree); });
  EXPECT_EQ(e.line(), 2);
  EXPECT_EQ(e.column(), 3);
  EXPECT_NE(std::string(e.what()).find("has no field named \"volumee\""), std::string::npos);
}

TEST(ParseText, EndOfFileIsNamed) {
  Scenario s;
  ParseInfoTree tree;
  const ScenarioError e = expectError([&] { parseText("airspace {", "f", s, tree); });
  EXPECT_NE(std::string(e.what()).find("end of file"), std::string::npos) << e.what();
}

TEST(ParseText, OversizedTextIsRejectedUnlocated) {
  Scenario s;
  ParseInfoTree tree;
  const std::string huge(kMaxTextFileBytes + 1, ' ');
  const ScenarioError e = expectError([&] { parseText(huge, "big", s, tree); });
  EXPECT_EQ(e.line(), 0);
  EXPECT_NE(std::string(e.what()).find("file too large"), std::string::npos);
}

TEST(LocateField, FallsBackToTheNearestWrittenAncestor) {
  Scenario s;
  ParseInfoTree tree;
  parseText("name: \"x\"\nagent { id: \"a\" }\nagent {\n  id: \"b\"\n  start { x: 1 }\n}\n", "f", s,
            tree);
  const auto at = [&](const FieldPath& p) {
    const TextLocation l = locateField(tree, p);
    return std::to_string(l.line) + ":" + std::to_string(l.column);
  };
  EXPECT_EQ(at(scenarioRoot()("agent", 1)("start")("x")), "5:11");
  EXPECT_EQ(at(scenarioRoot()("agent", 1)("start")("y")), "5:3");  // unwritten: its message
  EXPECT_EQ(at(scenarioRoot()("agent", 0)("goal")), "2:1");
  EXPECT_EQ(at(scenarioRoot()("airspace")), "1:1");  // nothing of it written
}

class DiagnosticsTest : public ::testing::Test {
 protected:
  void parse(const std::string& text) { parseText(text, "d.pbtxt", s_, tree_); }
  Scenario s_;
  ParseInfoTree tree_;
};

TEST_F(DiagnosticsTest, ThrowsTheEarliestFindingNotTheFirstRecorded) {
  parse("simulation {\n  dt_s: -1\n  goal_radius_m: 0\n}\n");
  Diagnostics d(tree_, "d.pbtxt");
  const FieldPath sim = scenarioRoot()("simulation");
  d.positive(s_.simulation(), sim, "goal_radius_m");
  d.positive(s_.simulation(), sim, "dt_s");
  EXPECT_EQ(d.count(), 2u);
  const ScenarioError e = expectError([&] { d.throwFirst(); });
  EXPECT_STREQ(e.what(), "d.pbtxt:2:3: error: simulation.dt_s = -1: must be > 0");
  EXPECT_EQ(e.field_path(), "simulation.dt_s");
}

TEST_F(DiagnosticsTest, NoFindingsDoesNotThrow) {
  parse("");
  const Diagnostics d(tree_, "d.pbtxt");
  EXPECT_NO_THROW(d.throwFirst());
}

TEST_F(DiagnosticsTest, UnsetValuesAreCheckedAtTheirDefaultAndMarked) {
  parse("adversary { }\n");
  Diagnostics d(tree_, "d.pbtxt");
  const FieldPath adv = scenarioRoot()("adversary");
  d.atLeast(s_.adversary(), adv, "max_passes", 5);  // default 3
  d.nonNegative(s_.adversary(), adv, "pass_radius_m");
  d.checkDouble(
      s_.adversary(), adv, "reposition_fraction", [](double v) { return v < 0.5; }, "too big");
  EXPECT_EQ(d.count(), 2u);
  const ScenarioError e = expectError([&] { d.throwFirst(); });
  EXPECT_STREQ(e.what(), "d.pbtxt:1:1: error: adversary.max_passes = 3 (default): must be >= 5");
}

TEST_F(DiagnosticsTest, NonFiniteNumbersAnywhereAreReported) {
  parse("agent { id: \"a\" }\nagent { id: \"b\" start { x: 1 y: inf z: 0 } }\n");
  Diagnostics d(tree_, "d.pbtxt");
  d.checkScalars(s_, scenarioRoot());
  ASSERT_EQ(d.count(), 1u);
  const ScenarioError e = expectError([&] { d.throwFirst(); });
  EXPECT_STREQ(e.what(), "d.pbtxt:2:30: error: agent[1].start.y = inf: not a finite number");
}

TEST_F(DiagnosticsTest, HugeNumbersAndBrokenTextAnywhereAreReported) {
  parse(
      "name: \"a\\xff\"\ndescription: \"tab\\tok\"\nagent { start { x: -2e6 } }\n"
      "outputs { fcd_output: \"f\\001\" }\n");
  Diagnostics d(tree_, "d.pbtxt");
  d.checkScalars(s_, scenarioRoot());
  EXPECT_EQ(d.count(), 3u);  // the name, the coordinate and the path; the tab is fine
  const ScenarioError e = expectError([&] { d.throwFirst(); });
  EXPECT_STREQ(e.what(),
               "d.pbtxt:1:1: error: name = \"a\\xff\": must be valid UTF-8 without control "
               "characters");
  EXPECT_FALSE(isValidUtf8("\xc3"));
  EXPECT_TRUE(isValidUtf8("tab\there"));
}

TEST_F(DiagnosticsTest, IdsMustBeSetCleanAndUnique) {
  parse("obstacle { id: \"t\" }\nobstacle { id: \"t\" }\nobstacle { id: \"\" }\nobstacle { }\n");
  Diagnostics d(tree_, "d.pbtxt");
  std::map<std::string, int> first;
  EXPECT_TRUE(d.checkId(s_.obstacle(0), scenarioRoot()("obstacle", 0), "obstacle", first));
  EXPECT_EQ(d.count(), 0u);
  EXPECT_TRUE(d.checkId(s_.obstacle(1), scenarioRoot()("obstacle", 1), "obstacle", first));
  EXPECT_FALSE(d.checkId(s_.obstacle(2), scenarioRoot()("obstacle", 2), "obstacle", first));
  EXPECT_FALSE(d.checkId(s_.obstacle(3), scenarioRoot()("obstacle", 3), "obstacle", first));
  EXPECT_EQ(d.count(), 3u);
  const ScenarioError e = expectError([&] { d.throwFirst(); });
  EXPECT_STREQ(e.what(),
               "d.pbtxt:2:12: error: obstacle[1].id = \"t\": duplicate obstacle id (first used by "
               "obstacle[0])");
}

TEST(ReadTextFile, ReadsAndReportsUnreadableFiles) {
  const fs::path dir = fs::temp_directory_path() / "utm_text_diagnostics_test";
  fs::create_directories(dir);
  const fs::path file = dir / "a.pbtxt";
  {
    std::FILE* f = std::fopen(file.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::fputs("name: \"a\"\n", f);
    std::fclose(f);
  }
  EXPECT_EQ(readTextFile(file), "name: \"a\"\n");
  const ScenarioError missing = expectError([&] { readTextFile(dir / "none.pbtxt"); });
  EXPECT_EQ(missing.line(), 0);
  EXPECT_EQ(std::string(missing.what()),
            (dir / "none.pbtxt").string() + ": error: cannot open file: no such file or directory");
  const ScenarioError directory = expectError([&] { readTextFile(dir); });
  EXPECT_NE(std::string(directory.what()).find("it is a directory"), std::string::npos);
  fs::remove_all(dir);
}

TEST(ReadTextFile, FileNamesThatAreNotTextAreRefusedBeforeReading) {
  const fs::path dir = fs::temp_directory_path() / "utm_text_diagnostics_name_test";
  fs::create_directories(dir);
  const fs::path file = dir / "c\xff.pbtxt";
  std::FILE* f = std::fopen(file.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  std::fputs("name: \"a\"\n", f);
  std::fclose(f);
  const ScenarioError e = expectError([&] { readTextFile(file); });
  EXPECT_EQ(e.line(), 0);
  EXPECT_EQ(e.file(), "\"" + dir.string() + "/c\\xff.pbtxt\"");
  EXPECT_TRUE(isCleanUtf8(e.what())) << "the message repeats the broken name";
  EXPECT_NE(std::string(e.what()).find("not valid UTF-8"), std::string::npos) << e.what();
  fs::remove_all(dir);
}

}  // namespace
}  // namespace utm::scenario
