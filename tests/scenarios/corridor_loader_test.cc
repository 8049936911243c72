#include "scenarios/corridor_loader.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace utm::scenario {
namespace {

const char* kGood = R"(name: "t"
volume { min { x: 0 y: 0 z: 0 } max { x: 400 y: 100 z: 60 } }
altitude_min_m: 20
altitude_max_m: 40
vertiport { id: "A" position { x: 30 y: 50 z: 0 } pad_radius_m: 10 }
vertiport { id: "B" position { x: 370 y: 50 z: 0 } pad_radius_m: 10 }
demand { concurrent { flights: 10 } }
)";

std::string errorOf(const std::string& text) {
  try {
    parseCorridor(text, "c.pbtxt");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(CorridorLoaderTest, AcceptsAMinimalFileWithDefaults) {
  const CorridorScenario c = parseCorridor(kGood, "c.pbtxt");
  EXPECT_EQ(c.vertiport_size(), 2);
  EXPECT_EQ(c.altitude_layers(), 3);
  EXPECT_DOUBLE_EQ(c.separation().protected_radius_m(), 10.0);
  EXPECT_DOUBLE_EQ(c.mix().cooperative(), 1.0);
}

TEST(CorridorLoaderTest, LocatesSemanticErrorsAtTheOffendingValue) {
  std::string t = kGood;
  t.replace(t.find("flights: 10"), 11, "flights: 0");
  EXPECT_EQ(errorOf(t), "c.pbtxt:7:23: error: demand.concurrent.flights = 0: must be >= 1");
  t = kGood;
  t.replace(t.find("altitude_max_m: 40"), 18, "altitude_max_m: 10");
  EXPECT_EQ(errorOf(t), "c.pbtxt:4:1: error: altitude_max_m = 10: must be >= altitude_min_m = 20");
  t = kGood;
  t.replace(t.find("x: 370"), 6, "x: 395");
  EXPECT_NE(errorOf(t).find("c.pbtxt:6:"), std::string::npos);
  EXPECT_NE(errorOf(t).find("vertiport[1].position"), std::string::npos);
  EXPECT_NE(errorOf(t).find("not inside the volume"), std::string::npos);
}

TEST(CorridorLoaderTest, ReportsMissingSectionsAndDuplicates) {
  std::string t = kGood;
  t.erase(t.find("demand"));
  EXPECT_EQ(errorOf(t),
            "c.pbtxt:1:1: error: demand: missing (demand { concurrent {...} } or demand { flow "
            "{...} })");
  t = kGood;
  t.replace(t.find("id: \"B\""), 7, "id: \"A\"");
  EXPECT_EQ(errorOf(t), "c.pbtxt:6:13: error: vertiport[1].id = \"A\": duplicate id");
  t = std::string(kGood) + "separation { nmac_radius_m: 20 }\n";
  EXPECT_NE(errorOf(t).find("protected_radius_m = 10: must be >= nmac_radius_m"),
            std::string::npos);
}

TEST(CorridorLoaderTest, SyntaxErrorsAreLocated) {
  const std::string e = errorOf("name: \"x\"\nvolume { min { q: 1 } }\n");
  EXPECT_EQ(e.rfind("c.pbtxt:2:", 0), 0u) << e;
}

TEST(CorridorLoaderTest, StockCorridorFilesLoad) {
  int n = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(UTM_SOURCE_DIR) + "/scenarios/corridors")) {
    if (entry.path().extension() != ".pbtxt") continue;
    EXPECT_NO_THROW(loadCorridor(entry.path())) << entry.path();
    ++n;
  }
  EXPECT_GE(n, 3);
  EXPECT_THROW(loadCorridor("/nonexistent/c.pbtxt"), ScenarioError);
}

}  // namespace
}  // namespace utm::scenario
