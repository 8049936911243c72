#include "tools/data_paths.h"

#include <cstdlib>
#include <system_error>

namespace utm::tools {
namespace {

namespace fs = std::filesystem;

bool holdsData(const fs::path& dir) {
  std::error_code ec;
  return fs::is_directory(dir / "policy", ec);
}

}  // namespace

fs::path findDataDir(const char* env, const fs::path& exe, const fs::path& source_dir) {
  if (env != nullptr && *env != '\0') return fs::path(env);
  if (!exe.empty()) {
    fs::path installed = (exe.parent_path() / ".." / "share" / "utm").lexically_normal();
    if (holdsData(installed)) return installed;
  }
  if (holdsData(source_dir)) return source_dir;
  return fs::path(".");
}

const fs::path& dataDir() {
  static const fs::path dir = [] {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    return findDataDir(std::getenv("UTM_DATA_DIR"), ec ? fs::path() : exe, UTM_SOURCE_DIR);
  }();
  return dir;
}

std::string shippedPath(const std::string& relative) {
  const fs::path p(relative);
  if (p.is_absolute()) return relative;
  return (dataDir() / p).string();
}

}  // namespace utm::tools
