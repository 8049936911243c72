// Mixing fixed encounters into a phase's episodes: a WorldSampler that flies one of a list of
// fixed scenario files in a given fraction of the episodes and defers to another sampler (e.g.
// the encounter generator) otherwise. The choice is a pure function of the episode seed.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "training/utm_env.h"

namespace utm::training {

/// The Worlds of `files`, in order. Each file must be a valid scenario without `encounters` (a
/// fixed encounter; its own start jitter and noise still apply per episode). Throws
/// std::invalid_argument for a file with `encounters`, scenario::ScenarioError for a bad file.
std::vector<std::shared_ptr<const World>> loadFixedEncounters(
    const std::vector<std::string>& files);

/// Sampler choosing, per episode seed, one of `fixed` (uniformly) with probability `fraction` in
/// [0, 1], else `main(seed)`; it hands out the given pointers, so a caller can tell a fixed
/// encounter by identity (UtmEnv::setFixedEncounterPopulation). Throws std::invalid_argument for
/// a fraction outside [0, 1], an empty list with a fraction > 0 or a null `main`.
WorldSampler mixedSampler(std::vector<std::shared_ptr<const World>> fixed, double fraction,
                          WorldSampler main);

/// mixedSampler(loadFixedEncounters(fixed_files), fraction, main).
WorldSampler mixedSampler(const std::vector<std::string>& fixed_files, double fraction,
                          WorldSampler main);

}  // namespace utm::training
