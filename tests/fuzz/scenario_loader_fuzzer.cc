// Fuzz target: the three-agent scenario loader on text in memory (scenarios/loader.h,
// parseScenario). Relative paths resolve against tests/data/scenarios/good, so the seeds'
// fixtures (an OctoMap, a checkpoint) exist. The loader may only throw ScenarioError, located
// in the display name at a line >= 1 (text in memory is always readable).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "scenarios/loader.h"
#include "scenarios/scenario_error.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)utm::scenario::parseScenario(text, "fuzz.pbtxt",
                                       UTM_SOURCE_DIR "/tests/data/scenarios/good");
  } catch (const utm::scenario::ScenarioError& e) {
    utm::fuzz::require(e.file() == "fuzz.pbtxt" && e.line() >= 1,
                       "scenario error without a location", e.what());
  }
  return 0;
}
