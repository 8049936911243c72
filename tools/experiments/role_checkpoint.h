// Loading the trained policy of one role (Hero or Adversary) as the drivers that fly corridor
// fleets need it (`utm sweep`, `utm serve CORRIDOR`), with one clear message when it is missing.
#pragma once

#include <string>

#include "policy/checkpoint.h"

namespace utm::experiments {

/// Loads checkpoint `path` and checks that it is of `role`. Throws std::invalid_argument
/// "<what> policy not found: <path> (<hint>)" when the file does not exist and
/// "<path>: not a checkpoint of the <what> role" for another role, requireMlpPolicy()'s error
/// for a set-network (fleet) checkpoint; loadCheckpoint's errors otherwise. `what` names the role
/// in messages ("Hero"), `hint` says how to do without.
policy::Checkpoint loadRoleCheckpoint(const std::string& path, policy::PolicyRole role,
                                      const char* what, const char* hint);

/// Loads the set-network (fleet) Hero checkpoint `path` (utm train --phase fleet). Throws
/// std::invalid_argument "fleet policy not found: <path> (<hint>)" when it does not exist and
/// "<path>: not a fleet policy ..." for an MLP or Adversary checkpoint.
policy::Checkpoint loadFleetCheckpoint(const std::string& path, const char* hint);

}  // namespace utm::experiments
