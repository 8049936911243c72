#include "scenarios/file_kind.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <random>
#include <regex>
#include <string>
#include <vector>

#include "scenarios/corridor_loader.h"
#include "scenarios/loader.h"
#include "tests/scenarios/bad_files.h"

namespace utm::scenario {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = UTM_SOURCE_DIR;

using testing::expectError;

ScenarioError decideError(const std::string& text) {
  return expectError([&] { decideFileKind(text, "k.pbtxt"); });
}

TEST(DecideFileKind, EveryShippedKindIsRecognised) {
  const FileKindMatch three = decideFileKindOfFile(kSource / "scenarios/stock/phase2.pbtxt");
  EXPECT_EQ(three.kind, FileKind::kThreeAgent);
  const FileKindMatch corridor =
      decideFileKindOfFile(kSource / "scenarios/regression/corridor_01_f4.corridor.pbtxt");
  EXPECT_EQ(corridor.kind, FileKind::kCorridor);
  const FileKindMatch tube =
      decideFileKindOfFile(kSource / "scenarios/corridors/corridor_tube.pbtxt");
  EXPECT_EQ(tube.kind, FileKind::kCorridor);
  const FileKindMatch cosim =
      decideFileKindOfFile(kSource / "scenarios/cosim/delivery.cosim.pbtxt");
  EXPECT_EQ(cosim.kind, FileKind::kCosim);
  EXPECT_EQ(cosim.field, "utm_scenario");
  EXPECT_EQ(cosim.where.line, 7);
  EXPECT_EQ(cosim.where.column, 1);
}

TEST(DecideFileKind, TheFirstExclusiveFieldDecidesSharedOnesDoNot) {
  // name, seed and obstacle belong to more than one schema.
  const FileKindMatch m = decideFileKind(
      "# c\nname: \"x\"\nseed: 3\nobstacle { id: \"o\" }\n  agent { id: \"h\" }\n", "k");
  EXPECT_EQ(m.kind, FileKind::kThreeAgent);
  EXPECT_EQ(m.field, "agent");
  EXPECT_EQ(m.where.line, 5);
  EXPECT_EQ(m.where.column, 3);
  EXPECT_EQ(decideFileKind("demand { concurrent { flights: 3 } }", "k").kind, FileKind::kCorridor);
  EXPECT_EQ(decideFileKind("delivery: [{ drone: \"a\" }, { drone: \"b\" }]", "k").kind,
            FileKind::kCosim);
  // Every value syntax at the top level is skipped correctly: the decisive field comes last.
  EXPECT_EQ(decideFileKind("name: \"a\" \"b\"; seed: -3, [ext.x] { y: 1 } "
                           "simulation < dt_s: 0.1f > sensors: { v2v: true } volume {}",
                           "k")
                .kind,
            FileKind::kCorridor);
}

TEST(DecideFileKind, AnEmptyFileMatchesNoKind) {
  for (const char* text : {"", "\n  \n", "# only a comment\n"}) {
    const ScenarioError e = decideError(text);
    EXPECT_EQ(e.line(), 1);
    EXPECT_EQ(e.column(), 1);
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("k.pbtxt:1:1: error: no fields; cannot tell the kind of this file: "
                         "expected a top-level field of a three-agent scenario (",
                         0),
              0u)
        << what;
    EXPECT_NE(what.find("a corridor scenario ("), std::string::npos) << what;
    EXPECT_NE(what.find("or a co-simulation scenario (utm_scenario, sumo_cfg, delivery"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("agent"), std::string::npos);
    EXPECT_NE(what.find("vertiport"), std::string::npos);
  }
}

TEST(DecideFileKind, OnlySharedFieldsMatchNoKind) {
  const ScenarioError e = decideError("name: \"x\"\nseed: 4\n");
  EXPECT_EQ(std::string(e.what()).rfind("k.pbtxt:1:1: error: cannot tell the kind", 0), 0u)
      << e.what();
}

TEST(DecideFileKind, AnUnknownNameIsLocated) {
  const ScenarioError e = decideError("name: \"x\"\n  airspac { min { x: 0 } }\n");
  EXPECT_EQ(e.line(), 2);
  EXPECT_EQ(e.column(), 3);
  EXPECT_NE(std::string(e.what()).find("airspac is not a field of any scenario kind"),
            std::string::npos)
      << e.what();
}

TEST(DecideFileKind, GarbageIsLocatedWhereTheTopLevelStopsMakingSense) {
  const ScenarioError e = decideError("name: \"x\"\n}}} {{");
  EXPECT_EQ(e.line(), 2);
  EXPECT_EQ(e.column(), 1);
  EXPECT_EQ(e.field_path(), "");
  const ScenarioError binary = decideError(std::string("\0\x01\xff{", 4));
  EXPECT_EQ(binary.line(), 1);
}

TEST(DecideFileKind, RandomBytesNeverCrash) {
  std::mt19937 rng(17);
  std::uniform_int_distribution<int> byte(0, 255);
  const std::string pieces[] = {"{",      "}",  "<", ">", "[",  "]",     ":", "agent",
                                "volume", "\"", "-", " ", "\n", "1e999", "#"};
  for (int i = 0; i < 500; ++i) {
    std::string text;
    const int n = 1 + static_cast<int>(rng() % 60);
    for (int k = 0; k < n; ++k) {
      text += rng() % 2 ? std::string(1, static_cast<char>(byte(rng))) : pieces[rng() % 15];
    }
    try {
      decideFileKind(text, "r");
    } catch (const ScenarioError& e) {
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    }
  }
}

TEST(DecideFileKind, MixedKindsAreLocatedAtTheSecondKind) {
  const ScenarioError e = decideError(
      "name: \"m\"\nagent { id: \"h\" }\nseed: 2\n  vertiport { id: \"A\" }\nagent { }\n");
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.column(), 3);
  EXPECT_EQ(e.field_path(), "vertiport");
  EXPECT_STREQ(e.what(),
               "k.pbtxt:4:3: error: vertiport: a field of a corridor scenario in a three-agent "
               "scenario (by its field agent (line 2)); a file has one kind");
  const ScenarioError three = decideError("utm_scenario: \"a\"\nvolume { }\nphase: PHASE2\n");
  EXPECT_EQ(three.line(), 2);  // the second kind seen, not the last
}

TEST(DecideFileKind, ManyRepeatedSharedFieldsThenTheDecisiveOne) {
  std::string text;
  for (int i = 0; i < 200000; ++i) text += "obstacle { id: \"o\" box { } }\n";
  text += "vertiport { id: \"A\" }\n";
  const FileKindMatch m = decideFileKind(text, "k");
  EXPECT_EQ(m.kind, FileKind::kCorridor);
  EXPECT_EQ(m.where.line, 200001);
}

TEST(DecideFileKind, OversizedTextIsRejected) {
  const ScenarioError e = decideError(std::string(kMaxTextFileBytes + 1, ' '));
  EXPECT_EQ(e.line(), 0);
}

TEST(RequireFileKind, AFileOfAnotherKindIsAFileKindError) {
  try {
    requireFileKind("name: \"c\"\nvertiport { id: \"A\" }\n", "c.pbtxt", FileKind::kThreeAgent);
    ADD_FAILURE() << "no FileKindError";
  } catch (const FileKindError& e) {
    EXPECT_EQ(e.found().kind, FileKind::kCorridor);
    EXPECT_EQ(e.expected(), FileKind::kThreeAgent);
    EXPECT_STREQ(e.what(),
                 "c.pbtxt:2:1: error: vertiport: a field of a corridor scenario, so this file is "
                 "a corridor scenario, not a three-agent scenario");
  }
}

TEST(RequireFileKind, LeavesEverythingElseToTheSchemaParser) {
  for (const char* text : {"", "name: \"x\"", "agent { } volume { }", "airspac { }", "}}}"}) {
    EXPECT_NO_THROW(requireFileKind(text, "x", FileKind::kThreeAgent)) << text;
  }
}

// The loaders put the front end first: a file of another kind is named as such.
TEST(Loaders, NameTheKindOfAFileOfTheWrongKind) {
  const fs::path corridor = kSource / "scenarios/regression/corridor_01_f4.corridor.pbtxt";
  EXPECT_THROW(loadScenario(corridor), FileKindError);
  const fs::path cosim = kSource / "scenarios/cosim/delivery.cosim.pbtxt";
  const ScenarioError e = expectError([&] { loadScenario(cosim); });
  EXPECT_EQ(std::string(e.what()),
            cosim.string() +
                ":7:1: error: utm_scenario: a field of a co-simulation scenario, so this file is a "
                "co-simulation scenario, not a three-agent scenario");
  const ScenarioError three =
      expectError([&] { loadCorridor(kSource / "scenarios/stock/phase1.pbtxt"); });
  EXPECT_NE(std::string(three.what())
                .find("so this file is a three-agent scenario, not a "
                      "corridor scenario"),
            std::string::npos)
      << three.what();
}

TEST(TopLevelFields, ComeFromTheSchemas) {
  const std::vector<std::string> three = topLevelFields(FileKind::kThreeAgent);
  EXPECT_EQ(three.front(), "name");
  EXPECT_NE(std::find(three.begin(), three.end(), "agent"), three.end());
  const std::vector<std::string> corridor = topLevelFields(FileKind::kCorridor);
  EXPECT_NE(std::find(corridor.begin(), corridor.end(), "vertiport"), corridor.end());
  EXPECT_EQ(fileKindName(FileKind::kCosim), "co-simulation scenario");
}

// The co-simulation's field list (kept in scenarios/ because the schema lives under tools/)
// must equal message CosimScenario of the cosim.proto in the tree, wherever it is under tools/.
TEST(TopLevelFields, CosimListMatchesCosimProto) {
  fs::path proto;
  for (const auto& entry : fs::recursive_directory_iterator(kSource / "tools")) {
    if (entry.path().filename() == "cosim.proto") proto = entry.path();
  }
  ASSERT_FALSE(proto.empty()) << "no cosim.proto under tools/";
  // The field declarations of the message's body (cosim.proto nests no message in it).
  const std::string text = readTextFile(proto);
  std::smatch body;
  ASSERT_TRUE(std::regex_search(text, body, std::regex(R"(message\s+CosimScenario\s*\{([^}]*)\})")))
      << proto;
  const std::string decls = body[1].str();
  const std::regex field(R"((optional|repeated|required)\s+[\w.]+\s+(\w+)\s*=\s*\d+)");
  std::vector<std::string> fields;
  for (auto it = std::sregex_iterator(decls.begin(), decls.end(), field);
       it != std::sregex_iterator(); ++it) {
    fields.push_back((*it)[2].str());
  }
  EXPECT_EQ(fields, topLevelFields(FileKind::kCosim)) << proto;
}

}  // namespace
}  // namespace utm::scenario
