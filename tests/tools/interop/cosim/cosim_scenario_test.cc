// loadCosimScenario: the stock delivery file loads; every bad co-simulation file is a
// ScenarioError located at the field that caused it.
#include "tools/interop/cosim/cosim_scenario.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "scenarios/scenario_error.h"

namespace utm::cosim {
namespace {

namespace fs = std::filesystem;

const fs::path kStock = fs::path(UTM_SOURCE_DIR) / "scenarios/cosim";

// Writes `text` as a co-simulation file beside the stock UTM scenario (so that utm_scenario:
// "delivery.pbtxt" resolves) and returns its path.
fs::path writeCosim(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(testing::TempDir()) / "cosim_scenario_test";
  fs::create_directories(dir);
  fs::copy_file(kStock / "delivery.pbtxt", dir / "delivery.pbtxt",
                fs::copy_options::overwrite_existing);
  const fs::path file = dir / name;
  std::ofstream(file) << text;
  return file;
}

// The error of loading `text`, which must fail.
scenario::ScenarioError loadError(const std::string& text) {
  const fs::path file = writeCosim("bad.cosim.pbtxt", text);
  try {
    loadCosimScenario(file);
  } catch (const scenario::ScenarioError& e) {
    return e;
  }
  ADD_FAILURE() << "loaded:\n" << text;
  return scenario::ScenarioError(file.string(), 0, 0, "", "");
}

TEST(CosimScenarioTest, LoadsTheStockDelivery) {
  const CosimSetup s = loadCosimScenario(kStock / "delivery.cosim.pbtxt");
  ASSERT_EQ(s.deliveries.size(), 2u);
  EXPECT_EQ(s.world.agents[s.deliveries[0].drone].id, "drone_a");
  EXPECT_EQ(s.deliveries[1].vehicle, "van1");
  EXPECT_DOUBLE_EQ(s.deliveries[1].launch_time_s, 8.0);
  EXPECT_EQ(s.sumo_cfg.filename(), "delivery.sumocfg");
}

TEST(CosimScenarioTest, LocatesEveryBadField) {
  const std::string head = "utm_scenario: \"delivery.pbtxt\"\n";
  struct Case {
    std::string text;
    int line, column;
    std::string path;
  };
  const Case cases[] = {
      {head + "delivery { drone: \"nobody\" vehicle: \"v\" }\n", 2, 12, "delivery[0].drone"},
      {head + "delivery { drone: \"survey\" vehicle: \"v\" }\n", 2, 12, "delivery[0].drone"},
      {head + "delivery { drone: \"drone_a\" vehicle: \"v\" dwell_s: -1 }\n", 2, 42,
       "delivery[0].dwell_s"},
      {head + "delivery { drone: \"drone_a\" vehicle: \"v\" launch_time_s: inf }\n", 2, 42,
       "delivery[0].launch_time_s"},
      {head + "delivery { drone: \"drone_a\" }\n", 2, 1, "delivery[0].vehicle"},
      {"sumo_cfg: \"x.sumocfg\"\n", 1, 1, "utm_scenario"},
      {head + "delivery { drone: \"drone_a\" vehicle: \"v\" colour: 3 }\n", 2, 42, ""},
      {head + "name: \"bad\\xff\"\n", 2, 1, "name"},
  };
  for (const Case& c : cases) {
    const scenario::ScenarioError e = loadError(c.text);
    EXPECT_EQ(e.line(), c.line) << c.text << e.what();
    EXPECT_EQ(e.column(), c.column) << c.text << e.what();
    EXPECT_EQ(e.field_path(), c.path) << c.text << e.what();
  }
}

TEST(CosimScenarioTest, BoundsTheDeliveries) {
  std::string text = "utm_scenario: \"delivery.pbtxt\"\n";
  for (int k = 0; k <= kMaxDeliveries; ++k)
    text += "delivery { drone: \"drone_a\" vehicle: \"v\" }\n";
  const scenario::ScenarioError e = loadError(text);
  EXPECT_EQ(e.line(), kMaxDeliveries + 2) << e.what();
  EXPECT_EQ(e.field_path(), "delivery[" + std::to_string(kMaxDeliveries) + "]");
}

TEST(CosimScenarioTest, RefusesADevice) {
  EXPECT_THROW(loadCosimScenario("/dev/zero"), scenario::ScenarioError);
}

}  // namespace
}  // namespace utm::cosim
