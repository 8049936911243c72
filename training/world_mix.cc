#include "training/world_mix.h"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "scenarios/loader.h"
#include "scenarios/world_builder.h"
#include "utm/rng.h"

namespace utm::training {

std::vector<std::shared_ptr<const World>> loadFixedEncounters(
    const std::vector<std::string>& files) {
  std::vector<std::shared_ptr<const World>> fixed;
  for (const std::string& path : files) {
    const scenario::Scenario m = scenario::loadScenario(path);
    if (m.has_encounters()) {
      throw std::invalid_argument(path +
                                  ": a mixed-in scenario must be a fixed encounter "
                                  "(it has `encounters`)");
    }
    fixed.push_back(std::make_shared<const World>(scenario::buildWorld(m, path)));
  }
  return fixed;
}

WorldSampler mixedSampler(std::vector<std::shared_ptr<const World>> fixed, double fraction,
                          WorldSampler main) {
  if (!(fraction >= 0.0 && fraction <= 1.0)) {
    throw std::invalid_argument(fmt::format("mixed fraction must be in [0, 1], got {}", fraction));
  }
  if (fraction > 0.0 && fixed.empty()) {
    throw std::invalid_argument("mixed fraction > 0 needs at least one fixed scenario file");
  }
  if (!main) throw std::invalid_argument("mixedSampler: the main sampler is empty");
  constexpr std::uint64_t kMixSalt = 0x6d69786564ULL;  // "mixed"
  return [fixed = std::move(fixed), main = std::move(main),
          fraction](std::uint64_t seed) -> std::shared_ptr<const World> {
    const double u = counterUniform(seed ^ kMixSalt, 0);
    if (!(u < fraction)) return main(seed);
    const auto k =
        std::min(fixed.size() - 1, static_cast<std::size_t>(u / fraction * fixed.size()));
    return fixed[k];
  };
}

WorldSampler mixedSampler(const std::vector<std::string>& fixed_files, double fraction,
                          WorldSampler main) {
  return mixedSampler(loadFixedEncounters(fixed_files), fraction, std::move(main));
}

}  // namespace utm::training
