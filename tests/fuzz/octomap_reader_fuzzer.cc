// Fuzz target: the OctoMap (.bt) reader of the clearance map (utm/clearance_map.h,
// ClearanceMap with an octomap_bt_file). The reader only takes a path, so each input is written
// to one temporary file of this process first. The map may only throw ClearanceMapError; a map
// that builds answers a clearance query.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "tests/fuzz/fuzz_check.h"
#include "utm/clearance_map.h"

namespace {

/// The temporary .bt file of this process (one per process: parallel fuzz jobs do not share).
const std::string& btPath() {
  static const std::string path =
      "/tmp/utm_fuzz_octomap_" + std::to_string(static_cast<long>(getpid())) + ".bt";
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream out(btPath(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    utm::fuzz::require(out.good(), "cannot write the temporary .bt file", btPath());
  }
  const utm::Aabb airspace{utm::Vec3(-20, -20, 0), utm::Vec3(20, 20, 20)};
  try {
    const utm::ClearanceMap map(airspace, std::vector<utm::Obstacle>{}, 0.5, btPath());
    const double c = map.clearance(utm::Vec3(0, 0, 10), utm::Vec3(1, 0, 0), 50.0);
    utm::fuzz::require(c >= 0.0 && c <= 50.0, "clearance out of [0, range]", std::to_string(c));
  } catch (const utm::ClearanceMapError&) {
  }
  return 0;
}
