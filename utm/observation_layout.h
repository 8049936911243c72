// Which observation a policy reads. Two layouts exist:
// - kPaper: the paper's 36-D Hero / 18-D Adversary vectors (utm/observation.h), with absolute
//   world positions; kept for the reproduction of Tables I-III.
// - kEgo: everything relative and expressed in the drone's own action frame (forward, left,
//   up of utm/actions.h), no absolute positions, time to go observed (utm/ego_observation.h).
//   The default of new policies: an encounter rotated or moved in the world gives the same
//   observation, so the policy has to avoid rather than remember a trajectory.
// A checkpoint records its layout (policy/checkpoint.h); controllers build the matching vector.
#pragma once

#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "utm/feature_schema.h"
#include "utm/sim_state.h"
#include "utm/world.h"

namespace utm {

/// Observation layout of a policy.
enum class ObservationLayout : std::uint8_t { kPaper, kEgo };

/// "paper" or "ego".
std::string_view layoutName(ObservationLayout layout);
/// Inverse of layoutName; nullopt for anything else.
std::optional<ObservationLayout> parseLayout(std::string_view name);

/// Size of the Hero (Friend) observation in `layout`.
int heroObsDim(ObservationLayout layout);
/// Size of the Adversary observation in `layout`.
int adversaryObsDim(ObservationLayout layout);

/// Hero features (names, units, bounds for `world`) of `layout`.
std::vector<Feature> heroFeatures(const World& world, ObservationLayout layout);
/// Adversary features of `layout`.
std::vector<Feature> adversaryFeatures(const World& world, ObservationLayout layout);

/// Fills `out` (size heroObsDim(layout)) for drone `self`, intruder `intruder` and partner
/// `partner` (-1: none). Never throws.
void buildHeroObservation(ObservationLayout layout, const World& world, const SimState& state,
                          int self, int intruder, int partner, std::span<float> out) noexcept;
/// Fills `out` (size adversaryObsDim(layout)) for adversary `self` chasing `target` (-1: none).
void buildAdversaryObservation(ObservationLayout layout, const World& world,
                               const SimState& state, int self, int target,
                               std::span<float> out) noexcept;

}  // namespace utm
