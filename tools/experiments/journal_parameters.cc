#include "tools/experiments/journal_parameters.h"

#include <fmt/format.h>

#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "tools/experiments/checksum.h"

namespace utm::experiments {

namespace fs = std::filesystem;

std::string checksumOr(const fs::path& file, const std::string& fallback) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return fallback;
  try {
    return fileChecksum(file);
  } catch (const std::runtime_error&) {
    return fallback;
  }
}

void checkRecordedParameters(const fs::path& file, const std::string& asked,
                             const std::string& run) {
  std::ifstream in(file, std::ios::binary);
  const std::string recorded{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (recorded == asked) return;
  std::istringstream a(recorded), b(asked);
  std::string la, lb;
  bool ga = true, gb = true;
  while (ga || gb) {
    ga = static_cast<bool>(std::getline(a, la));
    gb = static_cast<bool>(std::getline(b, lb));
    if (!ga) la.clear();
    if (!gb) lb.clear();
    if (la != lb || ga != gb) break;
  }
  throw std::invalid_argument(fmt::format(
      "{}: --resume with other parameters than the interrupted {}: recorded '{}', asked for "
      "'{}' (rerun without --resume to start over)",
      file.string(), run, la, lb));
}

}  // namespace utm::experiments
