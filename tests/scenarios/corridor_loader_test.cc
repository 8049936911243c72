#include "scenarios/corridor_loader.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "scenarios/corridor_builder.h"
#include "tests/scenarios/bad_files.h"

namespace utm::scenario {
namespace {

namespace fs = std::filesystem;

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
  EXPECT_EQ(errorOf(t),
            "c.pbtxt:6:13: error: vertiport[1].id = \"A\": duplicate vertiport id (first used by "
            "vertiport[0])");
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

const char* kTube = R"(name: "t"
tube {
  centreline { x: 0 y: 0 }
  centreline { x: 300 y: 0 }
  centreline { x: 300 y: 200 }
  width_m: 60
}
altitude_min_m: 20
altitude_max_m: 40
vertiport { id: "A" position { x: 20 y: 0 z: 0 } pad_radius_m: 10 }
vertiport { id: "B" position { x: 300 y: 180 z: 0 } pad_radius_m: 10 }
demand { concurrent { flights: 10 } }
)";

TEST(CorridorLoaderTest, AcceptsATubeWithDefaults) {
  const CorridorScenario c = parseCorridor(kTube, "t.pbtxt");
  ASSERT_TRUE(c.has_tube());
  EXPECT_FALSE(c.has_volume());
  EXPECT_EQ(c.tube().centreline_size(), 3);
  EXPECT_DOUBLE_EQ(c.tube().width_m(), 60.0);
  EXPECT_DOUBLE_EQ(c.tube().headroom_m(), 10.0);
  // A pad touching the wall from inside is accepted (20 m off the centreline + 10 m = 30 m).
  std::string t = kTube;
  t.replace(t.find("x: 300 y: 180"), 13, "x: 280 y: 180");
  EXPECT_NO_THROW(parseCorridor(t, "t.pbtxt"));
}

// Malformed corridor files: every file in tests/data/scenarios/bad_corridor has one row here.
using testing::BadCase;

const BadCase kBadCases[] = {
    {"tube_one_point", 4, 3, "tube.centreline",
     "tube.centreline: needs at least 2 points, found 1"},
    {"tube_zero_width", 6, 3, "tube.width_m", "tube.width_m = 0: must be > 0"},
    {"tube_negative_width", 6, 3, "tube.width_m", "tube.width_m = -40: must be > 0"},
    {"tube_width_missing", 3, 1, "tube.width_m", "tube.width_m: missing (full tube width [m])"},
    {"tube_zero_headroom", 7, 3, "tube.headroom_m", "tube.headroom_m = 0: must be > 0"},
    {"tube_repeated_point", 6, 3, "tube.centreline[2]",
     "tube.centreline[2] = (300, 0): repeats tube.centreline[1] (consecutive points must "
     "differ)"},
    {"tube_point_missing_y", 5, 3, "tube.centreline[1].y", "tube.centreline[1].y: missing"},
    {"tube_vertiport_outside", 11, 21, "vertiport[1].position",
     "vertiport[1].position = (280, 15, 0): the pad (radius 10 m) is not inside the tube (centre "
     "15 m from the centreline, half-width 20 m, z range [0, 50])"},
    {"tube_and_volume", 4, 1, "",
     "Field \"tube\" is specified along with field \"volume\", another member of oneof "
     "\"shape\"."},
    {"tube_centreline_through_obstacle", 5, 3, "tube.centreline[1]",
     "tube.centreline[1] = (300, 0): the centreline segment from tube.centreline[0] passes 0 m "
     "from obstacle \"tower\" at cruise altitude 20 m"},
    {"tube_altitude_on_ground", 8, 1, "altitude_min_m",
     "altitude_min_m = 0: outside the open z range of the tube (0, 50)"},
    {"volume_and_tube_missing", 1, 1, "volume", "volume: missing (the corridor needs volume"},
    {"hero_pairs_scope", 14, 3, "simulation.collision_scope",
     "simulation.collision_scope = HERO_PAIRS: corridor fleets test every pair (ALL_PAIRS)"},
    // Resource bounds (input_limits.h), every number and every string of the schema.
    {"altitude_layers_huge", 8, 1, "altitude_layers",
     "altitude_layers = 1000000000: must be <= 100"},
    {"departure_window_too_many_steps", 8, 34, "demand.concurrent.departure_window_s",
     "demand.concurrent.departure_window_s = 9e+05: that is 9000000 steps"},
    {"dt_inf", 9, 14, "simulation.dt_s", "simulation.dt_s = inf: not a finite number"},
    {"dt_subnormal", 9, 14, "simulation.dt_s", "simulation.dt_s = 5e-324: must be in [0.01, 10]"},
    {"flights_too_many", 8, 23, "demand.concurrent.flights",
     "demand.concurrent.flights = 200000: must be <= 100000"},
    {"flow_too_many", 8, 17, "demand.flow.flights_per_hour",
     "demand.flow.flights_per_hour = 1e+06: with flow.duration_s = 1e+06 s that is 277777778 "
     "flights"},
    {"max_evaluations_huge", 8, 12, "planning.max_evaluations",
     "planning.max_evaluations = 2147483647: must be <= 1000000"},
    {"name_invalid_utf8", 2, 1, "name", "name = \"bad \\xff\": must be valid UTF-8"},
    {"tail_huge", 8, 36, "demand.tail_s", "demand.tail_s = 3e+08: magnitude above 1e+06"},
    {"tail_too_many_steps", 8, 36, "demand.tail_s", "demand.tail_s = 5e+05: that is 5000000 steps"},
    {"tube_too_many_points", 204, 3, "tube.centreline[200]",
     "tube.centreline[200]: beyond the limit of 200 entries (the file has 201"},
    {"tube_route_tests_too_many", 211, 23, "demand.concurrent.flights",
     "demand.concurrent.flights: 2000 flights along a tube of 200 centreline points need up to "
     "4.12e+07 route tests"},
    {"vertiport_id_invalid_utf8", 8, 13, "vertiport[2].id",
     "vertiport[2].id = \"C\\xc3\": must be valid UTF-8"},
    {"volume_key_range", 8, 12, "planning.octree_resolution_m",
     "planning.octree_resolution_m = 0.01: the airspace [(0, 0, 0), (400, 100, 60)] exceeds"},
    {"voxel_budget", 9, 1, "obstacle[0]", "obstacle[0]: the clearance map would hold "},
};

const fs::path kBadDir = fs::path(UTM_TEST_DATA) / "scenarios" / "bad_corridor";

class BadCorridorTest : public ::testing::TestWithParam<BadCase> {};

// Loaded and built with the file's seed (the builder finds route and run-length errors).
TEST_P(BadCorridorTest, ReportsLocatedError) {
  testing::expectLocatedError(kBadDir, GetParam(), [](const fs::path& file) {
    const CorridorScenario c = loadCorridor(file);
    buildCorridorFleet(c, c.seed(), {}, file.string());
  });
}

INSTANTIATE_TEST_SUITE_P(Files, BadCorridorTest, ::testing::ValuesIn(kBadCases),
                         testing::badCaseName);

TEST(BadCorridorFiles, EveryFileHasAnExpectation) {
  EXPECT_GE(testing::expectOneRowPerFile(kBadDir, kBadCases), 10u);
}

}  // namespace
}  // namespace utm::scenario
