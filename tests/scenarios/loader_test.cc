#include "scenarios/loader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "scenarios/obstacles.h"
#include "scenarios/text_diagnostics.h"
#include "scenarios/world_builder.h"
#include "tests/scenarios/bad_files.h"

namespace utm::scenario {
namespace {

namespace fs = std::filesystem;

const fs::path kData = fs::path(UTM_TEST_DATA) / "scenarios";

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

using testing::expectError;

ScenarioError parseError(const std::string& text) {
  return expectError([&] { parseScenario(text, "inline.pbtxt", ""); });
}

// A valid scenario used as the base of inline tests.
constexpr const char* kValid = R"(airspace {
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

// ---------------------------------------------------------------------------------------------
// Malformed files: every file in tests/data/scenarios/bad has one row here.

using testing::BadCase;

const BadCase kBadCases[] = {
    // Syntax errors: the text-format parser's messages, located at the offending token.
    {"syntax_unknown_field", 13, 3, "",
     "Message type \"utm.scenario.Simulation\" has no field named \"dt\"."},
    {"syntax_bad_number", 13, 9, "", "Expected double, got: fast"},
    {"syntax_bad_number_suffix", 13, 20, "", "Already saw decimal point or exponent"},
    {"syntax_bad_bool", 7, 8, "", "Invalid value for boolean field \"v2v\". Value: \"maybe\"."},
    {"syntax_unclosed_brace", 11, 1, "", "Expected identifier, got: end of file"},
    {"syntax_extra_brace", 6, 1, "", "Expected identifier, got: }"},
    {"syntax_wrong_enum", 8, 9, "", "Unknown enumeration value of \"PILOT\" for field \"role\"."},
    {"syntax_enum_number", 8, 9, "", "Unknown enumeration value of \"7\" for field \"role\"."},
    {"syntax_duplicate_field", 14, 3, "",
     "Non-repeated field \"dt_s\" is specified multiple times."},
    {"syntax_oneof_conflict", 15, 3, "",
     "Field \"cylinder\" is specified along with field \"box\", another member of oneof"},
    {"syntax_int_out_of_range", 13, 14, "", "Integer out of range (3000000000)"},
    {"syntax_negative_seed", 12, 7, "", "Expected integer, got: -"},
    {"syntax_unterminated_string", 7, 12, "", "String literals cannot cross line boundaries."},
    {"syntax_missing_value", 14, 1, "", "Expected double, got: }"},
    // Non-finite numbers.
    {"nan_dt", 13, 3, "simulation.dt_s", "simulation.dt_s = nan: not a finite number"},
    {"inf_1e999", 9, 11, "agent[0].start.x", "agent[0].start.x = inf: not a finite number"},
    {"neg_inf_airspace", 3, 9, "airspace.min.x", "airspace.min.x = -inf: not a finite number"},
    // Airspace.
    {"airspace_missing", 1, 1, "airspace", "airspace: missing"},
    {"airspace_min_missing", 2, 1, "airspace.min", "airspace.min: missing"},
    {"airspace_inverted", 4, 21, "airspace.max.z",
     "airspace.max.z = 0: must be greater than airspace.min.z = 20"},
    {"airspace_flat", 4, 15, "airspace.max.y",
     "airspace.max.y = 5: must be greater than airspace.min.y = 5"},
    // Simulation.
    {"negative_dt", 13, 3, "simulation.dt_s", "simulation.dt_s = -0.1: must be > 0"},
    {"zero_move_delta", 13, 3, "simulation.move_delta_m",
     "simulation.move_delta_m = 0: must be > 0"},
    {"zero_collision_radius", 13, 3, "simulation.collision_radius_m",
     "simulation.collision_radius_m = 0: must be > 0"},
    {"zero_max_steps", 13, 3, "simulation.max_steps", "simulation.max_steps = 0: must be >= 1"},
    {"negative_evasion_range", 13, 3, "simulation.evasion_range_m",
     "simulation.evasion_range_m = -5: must be > 0"},
    {"zero_goal_radius", 13, 3, "simulation.goal_radius_m",
     "simulation.goal_radius_m = 0: must be > 0"},
    {"negative_separation_shaping", 13, 3, "simulation.separation_shaping_m",
     "simulation.separation_shaping_m = -1: must be >= 0"},
    {"cruise_above_airspace", 13, 3, "simulation.cruise_altitude_m",
     "simulation.cruise_altitude_m = 25: outside the airspace's z range [0, 20]"},
    {"cruise_default_outside", 1, 1, "simulation.cruise_altitude_m",
     "simulation.cruise_altitude_m = 10.5 (default): outside the airspace's z range [0, 5]"},
    // Sensors.
    {"zero_camera_range", 13, 3, "sensors.camera_range_m",
     "sensors.camera_range_m = 0: must be > 0"},
    {"negative_lidar_range", 13, 3, "sensors.lidar_range_m",
     "sensors.lidar_range_m = -100: must be > 0"},
    {"negative_gps_noise", 13, 3, "sensors.gps_noise_sigma_m",
     "sensors.gps_noise_sigma_m = -0.5: must be >= 0"},
    {"zero_ttc_cap", 13, 3, "sensors.ttc_cap_s", "sensors.ttc_cap_s = 0: must be > 0"},
    // Adversary rules.
    {"zero_max_passes", 18, 3, "adversary.max_passes", "adversary.max_passes = 0: must be >= 1"},
    {"negative_pass_radius", 18, 3, "adversary.pass_radius_m",
     "adversary.pass_radius_m = -4: must be > 0"},
    {"reposition_fraction_one", 18, 3, "adversary.reposition_fraction",
     "adversary.reposition_fraction = 1: must be inside (0, 1)"},
    {"mode_unspecified", 18, 3, "adversary.mode",
     "adversary.mode = MODE_UNSPECIFIED: must be UNLIMITED, SINGLE_ATTACK or PERSISTENT"},
    {"target_zone_outside", 18, 3, "adversary.target_zone",
     "adversary.target_zone = (10, 10, 40): outside the airspace [(-10, -10, 0), (30, 30, 20)]"},
    {"target_zone_default_outside", 1, 1, "adversary.target_zone",
     "adversary.target_zone = (10, 10, 10) (default): outside the airspace [(20, -10, 0), (40, 30, "
     "20)]"},
    {"negative_lead_time", 18, 7, "agent[1].controller.pursuit.lead_time_s",
     "agent[1].controller.pursuit.lead_time_s = -1: must be >= 0"},
    // Randomization and planning.
    {"negative_start_jitter", 13, 3, "randomization.start_jitter_m",
     "randomization.start_jitter_m = -2: must be >= 0"},
    {"negative_clearance_margin", 13, 3, "planning.clearance_margin_m",
     "planning.clearance_margin_m = -1: must be > 0"},
    {"zero_planner_budget", 13, 3, "planning.max_evaluations",
     "planning.max_evaluations = 0: must be >= 1"},
    {"unspecified_collision_scope", 13, 3, "simulation.collision_scope",
     "simulation.collision_scope = COLLISION_SCOPE_UNSPECIFIED: must be HERO_PAIRS or ALL_PAIRS"},
    {"zero_max_speed", 13, 3, "simulation.max_speed_mps",
     "simulation.max_speed_mps = 0: must be > 0"},
    {"zero_octree_resolution", 13, 3, "planning.octree_resolution_m",
     "planning.octree_resolution_m = 0: must be > 0"},
    // Obstacles.
    {"obstacle_shape_missing", 12, 1, "obstacle[0]", "obstacle[0]: shape missing"},
    {"obstacle_box_inverted", 16, 11, "obstacle[0].box.max.x",
     "obstacle[0].box.max.x = 4: must be >= obstacle[0].box.min.x = 5"},
    {"obstacle_box_max_missing", 14, 3, "obstacle[0].box.max", "obstacle[0].box.max: missing"},
    {"cylinder_zero_radius", 16, 5, "obstacle[0].cylinder.radius",
     "obstacle[0].cylinder.radius = 0: must be > 0"},
    {"cylinder_height_missing", 14, 3, "obstacle[0].cylinder.height",
     "obstacle[0].cylinder.height: missing"},
    {"cylinder_negative_height", 17, 5, "obstacle[0].cylinder.height",
     "obstacle[0].cylinder.height = -3: must be > 0"},
    {"obstacle_duplicate_id", 20, 3, "obstacle[1].id",
     "obstacle[1].id = \"tower\": duplicate obstacle id (first used by obstacle[0])"},
    {"obstacle_empty_id", 13, 3, "obstacle[0].id", "obstacle[0].id = \"\": must not be empty"},
    {"obstacle_id_missing", 12, 1, "obstacle[0].id", "obstacle[0].id: missing"},
    // Agents.
    {"agents_none", 1, 1, "agent", "agent: missing"},
    {"no_hero", 6, 1, "agent", "agent: no agent has role HERO"},
    {"two_heroes", 14, 3, "agent[1].role",
     "agent[1].role = HERO: a scenario has exactly one HERO (agent[0] is already one)"},
    {"role_missing", 12, 1, "agent[1].role", "agent[1].role: missing"},
    {"role_unspecified", 14, 3, "agent[1].role",
     "agent[1].role = ROLE_UNSPECIFIED: must be HERO, FRIEND or ADVERSARY"},
    {"agent_id_empty", 7, 3, "agent[0].id", "agent[0].id = \"\": must not be empty"},
    {"agent_id_missing", 6, 1, "agent[0].id", "agent[0].id: missing"},
    {"agent_id_control_char", 7, 3, "agent[0].id",
     "agent[0].id = \"he\\x01ro\": must be valid UTF-8 without control characters"},
    {"agent_id_duplicate", 13, 3, "agent[1].id",
     "agent[1].id = \"hero\": duplicate agent id (first used by agent[0])"},
    {"start_missing", 6, 1, "agent[0].start", "agent[0].start: missing"},
    {"start_outside_airspace", 15, 3, "agent[1].start",
     "agent[1].start = (50, 0, 10): outside the airspace [(-10, -10, 0), (30, 30, 20)]"},
    {"start_inside_obstacle", 22, 3, "agent[1].start",
     "agent[1].start = (10, 10, 5): inside obstacle[0] \"tower\""},
    {"goal_missing", 6, 1, "agent[0].goal", "agent[0].goal: missing (a HERO needs a landing"},
    {"goal_outside_airspace", 16, 3, "agent[1].goal",
     "agent[1].goal = (20.3, 33.3, 0): outside the airspace"},
    {"goal_inside_building", 18, 3, "agent[0].goal",
     "agent[0].goal = (20.3, 20.3, 0): inside obstacle[0] \"office\""},
    {"pursuit_for_hero", 12, 5, "agent[0].controller.pursuit",
     "agent[0].controller.pursuit: only for ADVERSARY agents (this agent is HERO"},
    {"route_follower_for_adversary", 17, 5, "agent[1].controller.route_follower",
     "agent[1].controller.route_follower: only for HERO and FRIEND agents"},
    {"reference_evader_for_adversary", 17, 5, "agent[1].controller.reference_evader",
     "agent[1].controller.reference_evader: only for HERO and FRIEND agents (this agent is "
     "ADVERSARY"},
    {"reference_evader_depth_too_large", 12, 24, "agent[0].controller.reference_evader.depth",
     "agent[0].controller.reference_evader.depth = 9: must be <= 6"},
    {"controller_empty", 11, 3, "agent[0].controller", "agent[0].controller: empty"},
    {"policy_checkpoint_empty", 13, 7, "agent[0].controller.policy.checkpoint",
     "agent[0].controller.policy.checkpoint = \"\": empty policy checkpoint path"},
    {"policy_checkpoint_missing", 12, 5, "agent[0].controller.policy.checkpoint",
     "agent[0].controller.policy.checkpoint: missing"},
    {"policy_file_not_found", 18, 7, "agent[1].controller.policy.checkpoint",
     "agent[1].controller.policy.checkpoint = \"policies/no_such_adversary.ckpt\": policy "
     "checkpoint not found: "},
    {"policy_file_is_directory", 13, 7, "agent[0].controller.policy.checkpoint",
     "agent[0].controller.policy.checkpoint = \".\": policy checkpoint is not a regular file"},
    {"octomap_file_not_found", 6, 1, "octomap_file",
     "octomap_file = \"maps/no_such_city.bt\": octomap file not found: "},
    {"phase_unspecified", 12, 1, "phase", "phase = PHASE_UNSPECIFIED: must be"},
    {"phase_without_adversary", 12, 1, "phase",
     "phase = PHASE2_ADVERSARY: needs an agent with role ADVERSARY"},
    {"phase_mode_mismatch", 17, 1, "adversary.mode",
     "adversary.mode = UNLIMITED (default): phase SCENARIO2_PERSISTENT needs mode PERSISTENT"},
    {"start_in_collision", 15, 3, "agent[1].start",
     "agent[1].start = (0, 1, 0): 1 m from the HERO's start agent[0].start, closer than "
     "simulation.collision_radius_m = 1.5"},
    // Outputs.
    {"outputs_same_file", 14, 3, "outputs.summary_json",
     "outputs.summary_json = \"./out/run.xml\": same file as outputs.fcd_output"},
    {"outputs_empty_path", 13, 3, "outputs.fcd_output",
     "outputs.fcd_output = \"\": empty output path"},
    // Resource bounds (input_limits.h) and every number of the schema.
    {"dt_subnormal", 12, 14, "simulation.dt_s", "simulation.dt_s = 1e-310: must be in [0.01, 10]"},
    {"dt_too_large", 12, 14, "simulation.dt_s", "simulation.dt_s = 20: must be in [0.01, 10]"},
    {"move_delta_tiny", 12, 14, "simulation.move_delta_m",
     "simulation.move_delta_m = 1e-06: must be >= 0.001"},
    {"octree_resolution_huge", 12, 12, "planning.octree_resolution_m",
     "planning.octree_resolution_m = 1e+308: magnitude above 1e+06"},
    {"octree_resolution_coarse", 12, 12, "planning.octree_resolution_m",
     "planning.octree_resolution_m = 50: must be in [0.01, 10]"},
    {"max_steps_huge", 12, 14, "simulation.max_steps",
     "simulation.max_steps = 2147483647: must be <= 1000000"},
    {"max_evaluations_huge", 12, 12, "planning.max_evaluations",
     "planning.max_evaluations = 2147483647: must be <= 1000000"},
    {"max_passes_huge", 12, 13, "adversary.max_passes",
     "adversary.max_passes = 1000000000: must be <= 1000"},
    {"coordinate_huge", 12, 43, "agent[1].start.x",
     "agent[1].start.x = 1e+07: magnitude above 1e+06"},
    {"jitter_huge", 12, 17, "randomization.start_jitter_m",
     "randomization.start_jitter_m = 1e+300: magnitude above 1e+06"},
    {"agents_too_many", 1011, 1, "agent[1000]",
     "agent[1000]: beyond the limit of 1000 entries (the file has 1001"},
    {"agent_steps_too_many", 14, 14, "simulation.max_steps",
     "simulation.max_steps = 1000000: 3 agents x 1000000 steps = 3000000 drone-steps per episode, "
     "more than 1000000"},
    {"airspace_key_range", 12, 12, "planning.octree_resolution_m",
     "planning.octree_resolution_m = 0.01: the airspace [(-10, -10, 0), (400, 30, 20)] exceeds "
     "the clearance map's range +-327.66 m"},
    {"voxel_budget", 13, 1, "obstacle[0]", "obstacle[0]: the clearance map would hold "},
    {"voxel_budget_second", 14, 1, "obstacle[1]", "obstacle[1]: the clearance map would hold "},
    // Text: every string of the schema.
    {"name_invalid_utf8", 2, 1, "name",
     "name = \"corridor \\xff\\xfe\": must be valid UTF-8 without control characters"},
    {"description_invalid_utf8", 2, 1, "description",
     "description = \"broken \\xc3\": not valid UTF-8"},
    {"output_path_invalid_utf8", 12, 11, "outputs.fcd_output",
     "outputs.fcd_output = \"out/\\xe9t\\xe9.xml\": must be valid UTF-8"},
    {"octomap_path_invalid_utf8", 12, 1, "octomap_file",
     "octomap_file = \"maps/\\xff.bt\": must be valid UTF-8"},
    // Found while building the World, located at their field.
    {"hero_inside_octomap", 10, 3, "agent[0].start",
     "agent[0].start = (0, 0, 0): inside an occupied voxel of octomap_file"},
    {"octomap_invalid", 12, 1, "octomap_file",
     "octomap_file: ClearanceMap: invalid OctoMap binary (.bt) file"},
};

class BadScenarioTest : public ::testing::TestWithParam<BadCase> {};

// Loaded and built (World building finds route, clearance-map and OctoMap errors).
TEST_P(BadScenarioTest, ReportsLocatedError) {
  testing::expectLocatedError(kData / "bad", GetParam(), [](const fs::path& file) {
    buildWorld(loadScenario(file), file.string());
  });
}

INSTANTIATE_TEST_SUITE_P(Files, BadScenarioTest, ::testing::ValuesIn(kBadCases),
                         testing::badCaseName);

TEST(BadScenarioFiles, EveryFileHasAnExpectation) {
  EXPECT_GE(testing::expectOneRowPerFile(kData / "bad", kBadCases), 20u);
}

TEST(BadScenarioFiles, MissingPathsNameTheResolvedFile) {
  const ScenarioError e =
      expectError([&] { loadScenario(kData / "bad" / "policy_file_not_found.pbtxt"); });
  const std::string resolved =
      (kData / "bad" / "policies" / "no_such_adversary.ckpt").lexically_normal().string();
  EXPECT_NE(std::string(e.what()).find(resolved), std::string::npos) << e.what();
}

// ---------------------------------------------------------------------------------------------
// Valid files.

TEST(GoodScenario, MinimalTakesThePaperDefaults) {
  const Scenario s = loadScenario(kData / "good" / "minimal.pbtxt");
  ASSERT_EQ(s.agent_size(), 1);
  EXPECT_EQ(s.agent(0).id(), "hero");
  EXPECT_EQ(s.agent(0).role(), HERO);
  EXPECT_DOUBLE_EQ(s.agent(0).goal().x(), 20.3);
  EXPECT_FALSE(s.agent(0).has_controller());
  EXPECT_DOUBLE_EQ(s.airspace().min().x(), -10.0);
  EXPECT_DOUBLE_EQ(s.airspace().max().z(), 20.0);
  // Defaults from the schema (the paper's values).
  EXPECT_DOUBLE_EQ(s.simulation().dt_s(), 0.1);
  EXPECT_DOUBLE_EQ(s.simulation().move_delta_m(), 0.75);
  EXPECT_DOUBLE_EQ(s.simulation().collision_radius_m(), 1.5);
  EXPECT_EQ(s.simulation().max_steps(), 200);
  EXPECT_DOUBLE_EQ(s.simulation().evasion_range_m(), 25.0);
  EXPECT_DOUBLE_EQ(s.simulation().goal_radius_m(), 1.0);
  EXPECT_DOUBLE_EQ(s.simulation().cruise_altitude_m(), 10.5);
  EXPECT_DOUBLE_EQ(s.sensors().camera_range_m(), 50.0);
  EXPECT_DOUBLE_EQ(s.sensors().lidar_range_m(), 100.0);
  EXPECT_DOUBLE_EQ(s.sensors().gps_noise_sigma_m(), 0.0);
  EXPECT_TRUE(s.sensors().v2v());
  EXPECT_DOUBLE_EQ(s.sensors().ttc_cap_s(), 10.0);
  EXPECT_EQ(s.adversary().mode(), AdversaryRules::UNLIMITED);
  EXPECT_EQ(s.adversary().max_passes(), 3);
  EXPECT_DOUBLE_EQ(s.adversary().pass_radius_m(), 4.0);
  EXPECT_DOUBLE_EQ(s.adversary().reposition_fraction(), 0.6);
  EXPECT_DOUBLE_EQ(s.randomization().start_jitter_m(), 0.0);
  EXPECT_DOUBLE_EQ(s.planning().clearance_margin_m(), 1.0);
  EXPECT_EQ(s.planning().max_evaluations(), 20000);
  EXPECT_DOUBLE_EQ(s.planning().octree_resolution_m(), 0.25);
  EXPECT_EQ(s.phase(), PHASE1_GOAL_SEEKING);
  EXPECT_EQ(s.seed(), 1u);
  EXPECT_TRUE(toObstacles(s).empty());
}

TEST(GoodScenario, ThreeAgentsKeepsEveryExplicitValue) {
  const Scenario s = loadScenario(kData / "good" / "three_agents.pbtxt");
  EXPECT_EQ(s.name(), "three_agents");
  ASSERT_EQ(s.agent_size(), 3);
  EXPECT_EQ(s.agent(1).role(), FRIEND);
  EXPECT_DOUBLE_EQ(s.agent(1).goal().y(), 23.3);
  EXPECT_EQ(s.agent(2).role(), ADVERSARY);
  EXPECT_DOUBLE_EQ(s.agent(2).controller().pursuit().lead_time_s(), 0.8);
  EXPECT_TRUE(s.agent(0).controller().has_route_follower());
  EXPECT_DOUBLE_EQ(s.simulation().dt_s(), 0.05);
  EXPECT_EQ(s.simulation().max_steps(), 400);
  EXPECT_DOUBLE_EQ(s.simulation().cruise_altitude_m(), 12.0);
  EXPECT_EQ(s.adversary().mode(), AdversaryRules::PERSISTENT);
  EXPECT_EQ(s.adversary().max_passes(), 4);
  EXPECT_FALSE(s.sensors().v2v());
  EXPECT_DOUBLE_EQ(s.sensors().gps_noise_sigma_m(), 0.2);
  EXPECT_DOUBLE_EQ(s.randomization().start_jitter_m(), 1.5);
  EXPECT_DOUBLE_EQ(s.planning().octree_resolution_m(), 0.1);
  EXPECT_EQ(s.phase(), SCENARIO2_PERSISTENT);
  EXPECT_EQ(s.seed(), 42u);
  EXPECT_EQ(s.outputs().fcd_output(), "out/three_agents.fcd.xml");  // not rewritten

  const std::vector<utm::Obstacle> obstacles = toObstacles(s);
  ASSERT_EQ(obstacles.size(), 2u);
  EXPECT_EQ(obstacles[0].id, "tower");
  EXPECT_EQ(obstacles[0].shape, utm::Obstacle::Shape::kBox);
  EXPECT_EQ(obstacles[0].box.lo, utm::Vec3(4, 12, 0));
  EXPECT_EQ(obstacles[0].box.hi, utm::Vec3(6, 14, 15));
  EXPECT_TRUE(obstacles[0].contains(utm::Vec3(5, 13, 7)));
  EXPECT_EQ(obstacles[1].id, "mast");
  EXPECT_EQ(obstacles[1].shape, utm::Obstacle::Shape::kCylinder);
  EXPECT_EQ(obstacles[1].base, utm::Vec3(15, 5, 0));
  EXPECT_DOUBLE_EQ(obstacles[1].radius, 1.5);
  EXPECT_DOUBLE_EQ(obstacles[1].height, 18.0);
  EXPECT_TRUE(obstacles[1].contains(utm::Vec3(16, 5, 17)));
  EXPECT_FALSE(obstacles[1].contains(utm::Vec3(16.6, 5, 17)));
}

TEST(GoodScenario, EveryStockScenarioAndVariationLoads) {
  for (const char* folder : {"stock", "variations"}) {
    int count = 0;
    for (const auto& entry :
         fs::directory_iterator(fs::path(UTM_SOURCE_DIR) / "scenarios" / folder)) {
      if (entry.path().extension() != ".pbtxt") continue;
      ++count;
      try {
        loadScenario(entry.path());
      } catch (const ScenarioError& e) {
        ADD_FAILURE() << e.what();
      }
    }
    EXPECT_GE(count, 1) << folder;
  }
}

TEST(GoodScenario, RelativePathsResolveAgainstTheScenarioFolder) {
  const fs::path dir = kData / "good";
  const Scenario s = loadScenario(dir / "policy_and_octomap.pbtxt");
  const std::string policy = (dir / "fixtures" / "placeholder_policy.ckpt").string();
  EXPECT_EQ(s.octomap_file(), (dir / "fixtures" / "placeholder_map.bt").string());
  EXPECT_EQ(s.agent(0).controller().policy().checkpoint(), policy);
  EXPECT_FALSE(s.agent(0).controller().policy().greedy());
  EXPECT_EQ(s.agent(1).controller().policy().checkpoint(), policy);  // normalised
  EXPECT_TRUE(fs::is_regular_file(s.octomap_file()));
}

TEST(GoodScenario, ParseScenarioUsesTheGivenBaseDirectory) {
  const std::string text = std::string(kValid) + "octomap_file: \"placeholder_map.bt\"\n";
  const Scenario s = parseScenario(text, "<stdin>", kData / "good" / "fixtures");
  EXPECT_EQ(s.octomap_file(), (kData / "good" / "fixtures" / "placeholder_map.bt").string());
  const ScenarioError e = expectError([&] { parseScenario(text, "<stdin>", kData / "good"); });
  EXPECT_EQ(e.file(), "<stdin>");
  EXPECT_EQ(e.field_path(), "octomap_file");
  EXPECT_EQ(e.line(), 11);
  EXPECT_EQ(e.column(), 1);
}

TEST(GoodScenario, AbsolutePathsAreKept) {
  const fs::path map = kData / "good" / "fixtures" / "placeholder_map.bt";
  const std::string text = std::string(kValid) + "octomap_file: \"" + map.string() + "\"\n";
  EXPECT_EQ(parseScenario(text, "x", "/nonexistent/dir").octomap_file(), map.string());
}

TEST(GoodScenario, PointsOnTheAirspaceBoundaryAreInside) {
  const std::string text = R"(airspace { min { x: 0 y: 0 z: 0 } max { x: 10 y: 10 z: 20 } }
agent { id: "h" role: HERO start { x: 0 y: 10 z: 0 } goal { x: 10 y: 0 z: 20 } })";
  EXPECT_NO_THROW(parseScenario(text, "x", ""));
}

TEST(GoodScenario, UnicodeIdsAreAccepted) {
  std::string text = kValid;
  text.replace(text.find("\"hero\""), 6, "\"h\xc3\xa9ros\"");
  EXPECT_EQ(parseScenario(text, "x", "").agent(0).id(), "h\xc3\xa9ros");
}

TEST(GoodScenario, ListSyntaxForRepeatedFieldsIsLocated) {
  const std::string text = R"(airspace { min { x: 0 y: 0 z: 0 } max { x: 10 y: 10 z: 20 } }
agent: [
  { id: "h" role: HERO start { x: 0 y: 0 z: 0 } goal { x: 1 y: 1 z: 0 } },
  { id: "a" role: ADVERSARY start { x: 99 y: 0 z: 0 } }
])";
  const ScenarioError e = parseError(text);
  EXPECT_EQ(e.field_path(), "agent[1].start");
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.column(), 29);
  // A missing field of a list element points at the list.
  std::string no_role = text;
  no_role.replace(no_role.find("role: ADVERSARY"), 15, "");
  const ScenarioError missing = parseError(no_role);
  EXPECT_EQ(missing.field_path(), "agent[1].role");
  EXPECT_EQ(missing.line(), 2);
  EXPECT_EQ(missing.column(), 1);
}

// ---------------------------------------------------------------------------------------------
// Error selection and formatting.

TEST(ScenarioErrorTest, FormatsWithAndWithoutLocation) {
  EXPECT_STREQ(ScenarioError("a.pbtxt", 3, 7, "x.y", "x.y = 1: bad").what(),
               "a.pbtxt:3:7: error: x.y = 1: bad");
  const ScenarioError e("a.pbtxt", 0, 0, "", "cannot open file");
  EXPECT_STREQ(e.what(), "a.pbtxt: error: cannot open file");
  EXPECT_EQ(e.detail(), "cannot open file");
}

TEST(LoaderErrors, ReportsTheEarliestErrorInTheFile) {
  // Two errors: the negative dt (line 11) comes before the start outside the airspace (line 14).
  const std::string text = R"(airspace {
  min { x: -10 y: -10 z: 0 }
  max { x: 30 y: 30 z: 20 }
}
agent {
  id: "hero"
  role: HERO
  start { x: 0 y: 0 z: 0 }
  goal { x: 20.3 y: 20.3 z: 0 }
}
simulation { dt_s: -1 }
agent {
  id: "adversary" role: ADVERSARY
  start { x: 99 y: 0 z: 0 }
}
)";
  const ScenarioError e = parseError(text);
  EXPECT_EQ(e.field_path(), "simulation.dt_s");
  EXPECT_EQ(e.line(), 11);
  EXPECT_EQ(e.column(), 14);
}

TEST(LoaderErrors, NonFiniteValuesAreReportedBeforeDependentChecks) {
  // NaN compares false everywhere: it must be named as NaN, not as "outside the airspace".
  std::string text = kValid;
  text.replace(text.find("start { x: 0"), 12, "start { x: nan");
  const ScenarioError e = parseError(text);
  EXPECT_EQ(e.field_path(), "agent[0].start.x");
  EXPECT_NE(std::string(e.what()).find("= nan: not a finite number"), std::string::npos);
}

TEST(LoaderErrors, InfinityLiteralsAreRejected) {
  for (const char* literal : {"inf", "-inf", "infinity", "1e999", "-1e400"}) {
    const std::string text = std::string(kValid) + "sensors { lidar_range_m: " + literal + " }\n";
    const ScenarioError e = parseError(text);
    EXPECT_EQ(e.field_path(), "sensors.lidar_range_m") << literal << ": " << e.what();
    EXPECT_EQ(e.line(), 11) << literal;
    EXPECT_EQ(e.column(), 11) << literal;
  }
}

TEST(LoaderErrors, ObstacleSurfaceCountsAsInside) {
  const std::string text = std::string(kValid) +
                           "obstacle { id: \"pad\" box { min { x: 20.3 y: 20 z: -1 } "
                           "max { x: 21 y: 21 z: 0 } } }\n";
  const ScenarioError e = parseError(text);
  EXPECT_EQ(e.field_path(), "agent[0].goal");
  EXPECT_EQ(e.line(), 9);
  EXPECT_EQ(e.column(), 3);
}

TEST(LoaderErrors, ClassesWithoutAFile) {
  struct Case {
    const char* extra;  // appended to kValid (line 11 on)
    int line;
    int column;
    const char* path;
    const char* detail;
  };
  const Case cases[] = {
      {"obstacle {\n  id: \"m\"\n  cylinder { radius: 1 height: 2 }\n}\n", 13, 3,
       "obstacle[0].cylinder.base", "obstacle[0].cylinder.base: missing"},
      {"obstacle { id: \"a\\001\" cylinder { base { x: 9 } radius: 1 height: 2 } }\n", 11, 12,
       "obstacle[0].id",
       "obstacle[0].id = \"a\\x01\": must be valid UTF-8 without control characters"},
      {"obstacle { id: \"\\xc3\" cylinder { base { x: 9 } radius: 1 height: 2 } }\n", 11, 12,
       "obstacle[0].id", "obstacle[0].id = \"\\xc3\": must be valid UTF-8"},
      {"octomap_file: \"\"\n", 11, 1, "octomap_file",
       "octomap_file = \"\": empty octomap file path"},
      {"octomap_file: \"fixtures\"\n", 11, 1, "octomap_file",
       "octomap_file = \"fixtures\": octomap file is not a regular file"},
      {"outputs { summary_json: \"\" }\n", 11, 11, "outputs.summary_json",
       "outputs.summary_json = \"\": empty output path"},
      {"octomap_file: \"fixtures/placeholder_map.bt\\000.txt\"\n", 11, 1, "octomap_file",
       "octomap_file = \"fixtures/placeholder_map.bt\\x00.txt\": must be valid UTF-8 without "
       "control characters"},
      {"outputs { fcd_output: \"a\\000b\" }\n", 11, 11, "outputs.fcd_output",
       "outputs.fcd_output = \"a\\x00b\": must be valid UTF-8 without control characters"},
  };
  for (const Case& c : cases) {
    const ScenarioError e = expectError(
        [&] { parseScenario(std::string(kValid) + c.extra, "inline.pbtxt", kData / "good"); });
    EXPECT_EQ(e.field_path(), c.path) << e.what();
    EXPECT_EQ(e.line(), c.line) << e.what();
    EXPECT_EQ(e.column(), c.column) << e.what();
    EXPECT_EQ(e.detail().rfind(c.detail, 0), 0u) << e.what();
  }
}

TEST(LoaderErrors, MissingFileHasNoLocation) {
  const fs::path file = kData / "bad" / "does_not_exist.pbtxt";
  const ScenarioError e = expectError([&] { loadScenario(file); });
  EXPECT_EQ(e.line(), 0);
  EXPECT_EQ(e.column(), 0);
  EXPECT_EQ(e.file(), file.string());
  EXPECT_EQ(std::string(e.what()), file.string() +
                                       ": error: cannot open file: no such file or "
                                       "directory");
}

TEST(LoaderErrors, DirectoryIsNotAScenario) {
  const ScenarioError e = expectError([&] { loadScenario(kData / "bad"); });
  EXPECT_EQ(e.line(), 0);
  EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos);
}

TEST(LoaderErrors, OversizedInputIsRejectedWithoutParsing) {
  const std::string huge(kMaxTextFileBytes + 1, ' ');
  const ScenarioError e = parseError(huge);
  EXPECT_EQ(e.line(), 0);
  EXPECT_NE(std::string(e.what()).find("file too large"), std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// Robustness: malformed input never crashes and always gives one short line.

void expectCleanOutcome(const std::string& text) {
  try {
    parseScenario(text, "fuzz.pbtxt", "");
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos);
    EXPECT_LT(what.size(), 600u);
    EXPECT_EQ(what.rfind("fuzz.pbtxt", 0), 0u);
    const auto lines = static_cast<int>(std::count(text.begin(), text.end(), '\n'));
    EXPECT_LE(e.line(), lines + 1);
    EXPECT_GE(e.line(), 0);
  }
}

TEST(Robustness, EmptyAndBlankFilesReportTheMissingAirspace) {
  for (const char* text : {"", "   \n\n\t\n", "# only a comment\n"}) {
    const ScenarioError e = parseError(text);
    EXPECT_EQ(e.field_path(), "airspace") << e.what();
    EXPECT_EQ(e.line(), 1);
    EXPECT_EQ(e.column(), 1);
    EXPECT_EQ(std::string(e.what()).rfind("inline.pbtxt:1:1: error: airspace: missing", 0), 0u);
  }
}

TEST(Robustness, BinaryGarbage) {
  std::mt19937 rng(20261212);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<int> length(1, 4096);
  for (int i = 0; i < 300; ++i) {
    std::string text(static_cast<std::size_t>(length(rng)), '\0');
    for (char& c : text) c = static_cast<char>(byte(rng));
    expectCleanOutcome(text);
  }
  const ScenarioError e = parseError(std::string("\0\x01\xff{", 4));
  EXPECT_EQ(e.line(), 1);
  EXPECT_EQ(e.field_path(), "");
}

TEST(Robustness, MutatedValidFiles) {
  const std::string base = readFile(kData / "good" / "three_agents.pbtxt");
  ASSERT_FALSE(base.empty());
  std::mt19937 rng(7);
  std::uniform_int_distribution<std::size_t> pos(0, base.size() - 1);
  std::uniform_int_distribution<int> byte(0, 255);
  const std::string tokens[] = {"{", "}", "nan", "-", "1e999", "\"", ":", "agent {", "#", "0"};
  std::uniform_int_distribution<std::size_t> token(0, std::size(tokens) - 1);
  for (int i = 0; i < 1000; ++i) {
    std::string text = base;
    for (int k = 0; k < 3; ++k) {
      const std::size_t p = pos(rng) % text.size();
      switch (rng() % 3) {
        case 0:
          text[p] = static_cast<char>(byte(rng));
          break;
        case 1:
          text.insert(p, tokens[token(rng)]);
          break;
        default:
          text.erase(p, 1 + rng() % 8);
          break;
      }
      if (text.empty()) text = "x";
    }
    expectCleanOutcome(text);
  }
}

TEST(Robustness, OneMegabyteLines) {
  const std::string big(1 << 20, 'a');
  // A 1 MB comment is harmless.
  EXPECT_NO_THROW(parseScenario("#" + big + "\n" + kValid, "x", ""));
  // A 1 MB unknown field name: one short message.
  {
    const ScenarioError e = parseError(big + ": 1\n");
    EXPECT_EQ(e.line(), 1);
    EXPECT_EQ(e.column(), 1);
    EXPECT_LT(std::string(e.what()).size(), 600u);
    EXPECT_NE(std::string(e.what()).find("..."), std::string::npos);
  }
  // A 1 MB id is valid but is echoed truncated in messages.
  {
    std::string text = kValid;
    text += "agent { id: \"" + big + "\" role: FRIEND start { x: 3 y: 0 z: 0 } }\n";
    text += "agent { id: \"" + big + "\" role: ADVERSARY start { x: 1 y: 2 z: 0 } }\n";
    const ScenarioError e = parseError(text);
    EXPECT_EQ(e.field_path(), "agent[1].goal");  // the Friend has no goal (earliest error)
    text.replace(text.find("FRIEND start"), 12, "FRIEND goal { x: 2 y: 2 z: 0 } start");
    const ScenarioError dup = parseError(text);
    EXPECT_EQ(dup.field_path(), "agent[2].id");
    EXPECT_EQ(dup.line(), 12);
    EXPECT_LT(std::string(dup.what()).size(), 300u);
  }
  // A 1 MB number.
  {
    const ScenarioError e =
        parseError(std::string(kValid) + "simulation { dt_s: " + std::string(1 << 20, '9') + "}");
    EXPECT_EQ(e.field_path(), "simulation.dt_s");  // parses as inf
  }
}

TEST(ToObstacle, RejectsAnObstacleWithoutShape) {
  Obstacle o;
  o.set_id("ghost");
  EXPECT_THROW(toObstacle(o), std::invalid_argument);
}

}  // namespace
}  // namespace utm::scenario
