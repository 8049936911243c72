// Fuzz target: the policy checkpoint reader (policy/checkpoint.h, parseCheckpoint).
//
// The first input byte picks the form: even, the rest is a whole checkpoint file; odd, the rest
// is the payload, wrapped in a file with the right magic, version and FNV-1a checksum, so that
// mutations reach the payload checks behind the checksum. The reader may only throw
// std::runtime_error (format) or std::invalid_argument (content); a checkpoint it accepts must
// serialise and read back.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "policy/checkpoint.h"
#include "policy/checkpoint.pb.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  if ((data[0] & 1u) != 0) {
    utm::policy::CheckpointFile file;
    file.set_magic("utm.policy.checkpoint");
    file.set_format_version(1);
    file.set_checksum(utm::policy::fnv1a64(bytes));
    file.set_payload(bytes);
    bytes = file.SerializeAsString();
  }
  utm::policy::Checkpoint ckpt;
  try {
    ckpt = utm::policy::parseCheckpoint(bytes, "fuzz.ckpt");
  } catch (const std::invalid_argument&) {
    return 0;
  } catch (const std::runtime_error&) {
    return 0;
  }
  try {
    (void)utm::policy::parseCheckpoint(utm::policy::serializeCheckpoint(ckpt), "fuzz.ckpt");
  } catch (const std::exception& e) {
    utm::fuzz::require(false, "an accepted checkpoint does not read back", e.what());
  }
  return 0;
}
