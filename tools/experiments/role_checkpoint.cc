#include "tools/experiments/role_checkpoint.h"

#include <fmt/format.h>

#include <filesystem>
#include <stdexcept>

namespace utm::experiments {

namespace {

policy::Checkpoint loadExisting(const std::string& path, const char* what, const char* hint) {
  if (!std::filesystem::exists(path)) {
    throw std::invalid_argument(fmt::format("{} policy not found: {} ({})", what, path, hint));
  }
  return policy::loadCheckpoint(path);
}

}  // namespace

policy::Checkpoint loadRoleCheckpoint(const std::string& path, policy::PolicyRole role,
                                      const char* what, const char* hint) {
  policy::Checkpoint ck = loadExisting(path, what, hint);
  policy::requireMlpPolicy(ck, path);
  if (ck.role != role) {
    throw std::invalid_argument(fmt::format("{}: not a checkpoint of the {} role", path, what));
  }
  return ck;
}

policy::Checkpoint loadFleetCheckpoint(const std::string& path, const char* hint) {
  policy::Checkpoint ck = loadExisting(path, "fleet", hint);
  if (!ck.isSetNetwork() || ck.role != policy::PolicyRole::kHero) {
    throw std::invalid_argument(fmt::format(
        "{}: not a fleet policy (a set-network Hero checkpoint of utm train --phase fleet)", path));
  }
  return ck;
}

}  // namespace utm::experiments
