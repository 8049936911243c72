// Mixing fixed encounters into a phase's episodes: a WorldSampler that flies one of a list of
// fixed scenario files in a given fraction of the episodes and defers to another sampler (e.g.
// the encounter generator) otherwise. The choice is a pure function of the episode seed.
#pragma once

#include <string>
#include <vector>

#include "training/utm_env.h"

namespace utm::training {

/// Sampler choosing, per episode seed, one of the Worlds of `fixed_files` (uniformly) with
/// probability `fraction` in [0, 1], else `main(seed)`. Each file must be a valid scenario
/// without `encounters` (a fixed encounter; its own start jitter and noise still apply per
/// episode). Throws std::invalid_argument for a fraction outside [0, 1], an empty list with a
/// fraction > 0, a file with `encounters` or a null `main`; scenario::ScenarioError for a bad
/// file.
WorldSampler mixedSampler(const std::vector<std::string>& fixed_files, double fraction,
                          WorldSampler main);

}  // namespace utm::training
