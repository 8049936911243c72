#include "tools/experiments/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

namespace utm::experiments {

namespace fs = std::filesystem;

void writeFileAtomically(const fs::path& path, std::string_view bytes) {
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::string tmp = (dir / ("." + path.filename().string() + ".tmp.XXXXXX")).string();
  const int fd = ::mkstemp(tmp.data());
  const auto fail = [&](const std::string& what, bool remove) {
    const std::string err = std::strerror(errno);
    if (remove) ::unlink(tmp.c_str());
    throw std::runtime_error(path.string() + ": " + what + ": " + err);
  };
  if (fd < 0) fail("cannot create a temporary file in " + dir.string(), false);
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      ::close(fd);
      fail("write failed", true);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fchmod(fd, 0644) != 0 || ::fsync(fd) != 0) {
    ::close(fd);
    fail("fsync failed", true);
  }
  if (::close(fd) != 0) fail("close failed", true);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail("rename failed", true);
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace utm::experiments
