#include "tools/experiments/role_checkpoint.h"

#include <fmt/format.h>

#include <filesystem>
#include <stdexcept>

namespace utm::experiments {

policy::Checkpoint loadRoleCheckpoint(const std::string& path, policy::PolicyRole role,
                                      const char* what, const char* hint) {
  if (!std::filesystem::exists(path)) {
    throw std::invalid_argument(fmt::format("{} policy not found: {} ({})", what, path, hint));
  }
  policy::Checkpoint ck = policy::loadCheckpoint(path);
  policy::requireMlpPolicy(ck, path);
  if (ck.role != role) {
    throw std::invalid_argument(fmt::format("{}: not a checkpoint of the {} role", path, what));
  }
  return ck;
}

}  // namespace utm::experiments
