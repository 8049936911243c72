#include "tools/experiments/robust_protocol.h"

#include <fmt/format.h>

#include <filesystem>
#include <stdexcept>

namespace utm::experiments {

std::vector<std::string> robustPopulation(const std::string& policy_dir) {
  std::vector<std::string> out;
  for (int k = 1;; ++k) {
    const std::string path = fmt::format("{}/robust/adversary_r{}.ckpt", policy_dir, k);
    if (!std::filesystem::exists(path)) break;
    out.push_back(path);
  }
  return out;
}

RobustRow robustRow(std::string key, std::string label, const policy::EpisodeStats& s) {
  RobustRow row;
  row.key = std::move(key);
  row.label = std::move(label);
  row.episodes = s.episodes;
  row.goal = wilsonInterval(s.goals, s.episodes);
  row.collision = wilsonInterval(s.collisions, s.episodes);
  row.timeout = wilsonInterval(s.timeouts, s.episodes);
  return row;
}

std::vector<RobustOpponent> robustOpponents(const RobustConfig& c) {
  std::vector<RobustOpponent> opponents;
  for (const double lead : c.pursuit_leads) {
    opponents.push_back({fmt::format("pursuit_{:g}s", lead),
                         fmt::format("scripted pursuit, lead {:g} s", lead), "", lead});
  }
  for (const std::string& path : c.adversaries) {
    const std::string stem = std::filesystem::path(path).stem().string();
    opponents.push_back({stem, "trained " + stem, path, 0});
  }
  return opponents;
}

training::EvalSpec robustEvalSpec(const RobustConfig& c, const RobustOpponent& o, bool greedy) {
  training::EvalSpec spec;
  spec.scenario_file = c.scenario;
  spec.hero_checkpoint = c.hero;
  spec.adversary_checkpoint = o.checkpoint;
  if (o.checkpoint.empty()) spec.pursuit_lead_s = o.lead_s;
  spec.episodes = c.episodes;
  spec.seed = c.seed;
  spec.greedy = greedy;
  return spec;
}

std::vector<RobustRow> runRobustProtocol(const RobustConfig& c,
                                         const std::function<void(int, int)>& on_row) {
  if (c.episodes < 1) throw std::invalid_argument("robust protocol: episodes must be >= 1");
  const std::vector<RobustOpponent> opponents = robustOpponents(c);
  // Modes: 0 greedy Hero, 1 sampled Hero, 2 reference evader, 3 clairvoyant planner.
  std::vector<int> modes = {0};
  if (c.sampled) modes.push_back(1);
  if (c.reference) modes.push_back(2);
  if (c.clairvoyant) modes.push_back(3);
  const int total = static_cast<int>(opponents.size() * modes.size());
  static constexpr const char* kSuffix[] = {"", "_sampled", "", ""};
  static constexpr const char* kPrefix[] = {"", "", "reference_", "clairvoyant_"};
  static constexpr const char* kLabel[] = {"", " (sampled Hero)", " vs reference evader",
                                           " vs clairvoyant planner"};
  static constexpr training::HeroStandIn kStandIn[] = {
      training::HeroStandIn::kPolicy, training::HeroStandIn::kPolicy,
      training::HeroStandIn::kReferenceEvader, training::HeroStandIn::kClairvoyant};
  std::vector<RobustRow> rows;
  policy::EpisodeStats pooled[4];
  int done = 0;
  for (const int m : modes) {
    const bool greedy = m != 1;
    for (const RobustOpponent& o : opponents) {
      training::EvalSpec spec = robustEvalSpec(c, o, greedy);
      spec.hero_stand_in = kStandIn[m];
      const policy::EpisodeStats s = training::evaluate(spec);
      pooled[m].merge(s);
      rows.push_back(robustRow(kPrefix[m] + o.key + kSuffix[m], o.label + kLabel[m], s));
      if (on_row) on_row(++done, total);
    }
  }
  for (const int m : modes) {
    rows.push_back(robustRow(std::string(kPrefix[m]) + "pooled" + kSuffix[m],
                             std::string("all opponents") + kLabel[m], pooled[m]));
  }
  return rows;
}

}  // namespace utm::experiments
