// Fuzz target: the corridor loader on text in memory (scenarios/corridor_loader.h,
// parseCorridor). The loader may only throw ScenarioError, located in the display name at a
// line >= 1 (text in memory is always readable).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "scenarios/corridor_loader.h"
#include "scenarios/scenario_error.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)utm::scenario::parseCorridor(text, "fuzz_corridor.pbtxt");
  } catch (const utm::scenario::ScenarioError& e) {
    utm::fuzz::require(e.file() == "fuzz_corridor.pbtxt" && e.line() >= 1,
                       "corridor error without a location", e.what());
  }
  return 0;
}
