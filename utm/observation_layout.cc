#include "utm/observation_layout.h"

#include "utm/ego_observation.h"
#include "utm/observation.h"

namespace utm {

std::string_view layoutName(ObservationLayout layout) {
  return layout == ObservationLayout::kEgo ? "ego" : "paper";
}

std::optional<ObservationLayout> parseLayout(std::string_view name) {
  if (name == "paper") return ObservationLayout::kPaper;
  if (name == "ego") return ObservationLayout::kEgo;
  return std::nullopt;
}

int heroObsDim(ObservationLayout layout) {
  return layout == ObservationLayout::kEgo ? kEgoHeroObsDim : kHeroObsDim;
}

int adversaryObsDim(ObservationLayout layout) {
  return layout == ObservationLayout::kEgo ? kEgoAdversaryObsDim : kAdversaryObsDim;
}

std::vector<Feature> heroFeatures(const World& world, ObservationLayout layout) {
  return layout == ObservationLayout::kEgo ? egoHeroFeatureSchema(world)
                                           : heroFeatureSchema(world);
}

std::vector<Feature> adversaryFeatures(const World& world, ObservationLayout layout) {
  return layout == ObservationLayout::kEgo ? egoAdversaryFeatureSchema(world)
                                           : adversaryFeatureSchema(world);
}

void buildHeroObservation(ObservationLayout layout, const World& world, const SimState& state,
                          int self, int intruder, int partner, std::span<float> out) noexcept {
  if (layout == ObservationLayout::kEgo) {
    buildEgoHeroObservation(world, state, self, intruder, partner, out);
  } else {
    buildHeroObservation(world, state, self, intruder, partner, out);
  }
}

void buildAdversaryObservation(ObservationLayout layout, const World& world,
                               const SimState& state, int self, int target,
                               std::span<float> out) noexcept {
  if (layout == ObservationLayout::kEgo) {
    buildEgoAdversaryObservation(world, state, self, target, out);
  } else {
    buildAdversaryObservation(world, state, self, target, out);
  }
}

}  // namespace utm
