#include "training/curriculum.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "policy/checkpoint.h"
#include "scenarios/corridor_builder.h"
#include "scenarios/corridor_loader.h"
#include "scenarios/encounter_generator.h"
#include "scenarios/loader.h"
#include "scenarios/world_builder.h"
#include "training/corridor_env.h"
#include "training/utm_env.h"
#include "training/world_mix.h"
#include "utm/observation_layout.h"
#include "utm/rng.h"

namespace utm::training {

PpoConfig curriculumPpo() {
  PpoConfig c;
  c.reward_scale = 0.01;
  return c;
}

namespace {

const char* scenarioLabel(Phase p) {
  switch (p) {
    case Phase::kPhase1:
      return "phase1";
    case Phase::kPhase2:
      return "phase2";
    case Phase::kScenario1:
      return "scenario1";
    case Phase::kScenario2:
      return "scenario2";
    case Phase::kCorridor:
      return "corridor";
  }
  return "?";
}

/// Rolling statistics over the last 100 episodes.
class Window {
 public:
  struct Row {
    bool goal, collision, timeout, engaged;
    double reward;
  };
  void add(const Row& r) {
    rows_.push_back(r);
    if (rows_.size() > 100) rows_.pop_front();
  }
  double rate(bool Row::*field) const {
    if (rows_.empty()) return 0.0;
    int n = 0;
    for (const Row& r : rows_) n += (r.*field) ? 1 : 0;
    return static_cast<double>(n) / rows_.size();
  }
  double evasion() const {
    int engaged = 0;
    int evaded = 0;
    for (const Row& r : rows_) {
      engaged += r.engaged;
      evaded += r.engaged && !r.collision;
    }
    return engaged > 0 ? static_cast<double>(evaded) / engaged : 0.0;
  }
  double meanReward() const {
    double s = 0.0;
    for (const Row& r : rows_) s += r.reward;
    return rows_.empty() ? 0.0 : s / rows_.size();
  }

 private:
  std::deque<Row> rows_;
};

std::vector<policy::FeatureInfo> schemaOf(const World& world, Phase phase,
                                          ObservationLayout layout) {
  const auto features =
      phase == Phase::kPhase2 ? adversaryFeatures(world, layout) : heroFeatures(world, layout);
  std::vector<policy::FeatureInfo> out;
  out.reserve(features.size());
  for (const Feature& f : features) out.push_back({f.name, f.group, f.unit, f.lo, f.hi});
  return out;
}

policy::Actor actorOf(const policy::Checkpoint& c) { return policy::Actor(c.policy, c.normalizer); }

FrozenPolicy frozenOf(const std::string& path) {
  const policy::Checkpoint c = policy::loadCheckpoint(path);
  return {actorOf(c), c.layout, c.shield, c.predictive_shield};
}

/// The corridor phase's environments, sharing one fleet pool (built once, read-only).
std::vector<std::unique_ptr<CorridorEnv>> corridorEnvs(const PhaseSpec& spec,
                                                       const policy::Actor& peer, int count) {
  if (spec.pool_flights.empty() || spec.pool_seeds < 1) {
    throw std::runtime_error("the corridor phase needs pool_flights and pool_seeds >= 1");
  }
  const scenario::CorridorScenario c = scenario::loadCorridor(spec.scenario_file);
  auto pool = std::make_shared<std::vector<Fleet>>();
  for (const int flights : spec.pool_flights) {
    for (int k = 0; k < spec.pool_seeds; ++k) {
      scenario::CorridorOptions options;
      options.flights = flights;
      pool->push_back(
          scenario::buildCorridorFleet(c, c.seed() + 1000 + k, options, spec.scenario_file));
    }
  }
  std::vector<std::unique_ptr<CorridorEnv>> out;
  out.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    out.push_back(std::make_unique<CorridorEnv>(pool, peer));
  }
  return out;
}

/// Column order of the training log.
constexpr const char* kLogHeader =
    "episode,scenario,goal,collision,timeout,engaged,evasion,reward,length,closest_approach,"
    "passes,goal_rate_100,collision_rate_100,evasion_rate_100,mean_reward_100";

/// Keeps the first `rows` data rows of a CSV log (for resuming) and refills `window` from them,
/// or starts the log with a header.
void prepareLog(const std::string& path, std::uint64_t rows, Window& window) {
  std::vector<std::string> kept;
  if (rows > 0) {
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);  // header
    while (kept.size() < rows && std::getline(in, line)) kept.push_back(line);
    if (kept.size() != rows) {
      throw std::runtime_error(fmt::format("{}: has {} rows, the resume checkpoint expects {}",
                                           path, kept.size(), rows));
    }
  }
  for (const std::string& l : kept) {
    std::vector<std::string> f;
    std::stringstream ss(l);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    if (f.size() < 8) throw std::runtime_error(fmt::format("{}: malformed row: {}", path, l));
    window.add({f[2] == "1", f[3] == "1", f[4] == "1", f[5] == "1", std::stod(f[7])});
  }
  std::ofstream out(path, std::ios::trunc);
  out << kLogHeader << "\n";
  for (const std::string& l : kept) out << l << "\n";
  if (!out) throw std::runtime_error(path + ": cannot write the training log");
}

}  // namespace

std::vector<PhaseSpec> stockCurriculum(const std::string& scenario_dir,
                                       const std::string& policy_dir, double episode_scale) {
  auto scaled = [&](std::uint64_t n) {
    return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(n * episode_scale)));
  };
  const std::string p1 = policy_dir + "/hero_phase1.ckpt";
  const std::string p2 = policy_dir + "/adversary_phase2.ckpt";
  std::vector<PhaseSpec> out(4);
  out[0] = {Phase::kPhase1,
            scenario_dir + "/phase1.pbtxt",
            scaled(1000),
            3e-4,
            p1,
            "",
            "",
            "",
            policy_dir + "/train_phase1.csv",
            {},
            0};
  out[1] = {Phase::kPhase2,
            scenario_dir + "/phase2.pbtxt",
            scaled(1000),
            3e-4,
            p2,
            "",
            p1,
            "",
            policy_dir + "/train_phase2.csv",
            {},
            0};
  out[2] = {Phase::kScenario1,
            scenario_dir + "/scenario1.pbtxt",
            scaled(7000),
            1e-4,
            policy_dir + "/paper/hero_scenario1.ckpt",
            p1,
            "",
            p2,
            policy_dir + "/paper/train_scenario1.csv",
            {},
            0};
  out[3] = {Phase::kScenario2,
            scenario_dir + "/scenario2.pbtxt",
            scaled(7000),
            1e-4,
            policy_dir + "/paper/hero_scenario2.ckpt",
            p1,
            "",
            p2,
            policy_dir + "/paper/train_scenario2.csv",
            {},
            0};
  return out;
}

PhaseSpec corridorPhase(const std::string& corridor_file, const std::string& policy_dir,
                        double episode_scale) {
  PhaseSpec p;
  p.phase = Phase::kCorridor;
  p.scenario_file = corridor_file;
  p.episodes =
      std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(6000 * episode_scale)));
  p.learning_rate = 1e-4;
  p.output = policy_dir + "/hero_corridor.ckpt";
  p.init_checkpoint = policy_dir + "/paper/hero_scenario2.ckpt";
  p.log_csv = policy_dir + "/train_corridor.csv";
  p.pool_flights = {25, 50, 100};
  p.pool_seeds = 4;
  return p;
}

PhaseResult trainPhase(const PhaseSpec& spec, const TrainOptions& options,
                       const ProgressFn& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  for (const std::string& path : {spec.output, spec.log_csv}) {
    const std::filesystem::path dir = std::filesystem::path(path).parent_path();
    if (!dir.empty()) std::filesystem::create_directories(dir);
  }
  const bool corridor = spec.phase == Phase::kCorridor;
  if (corridor && spec.init_checkpoint.empty()) {
    throw std::runtime_error("the corridor phase fine-tunes a Hero: init_checkpoint is empty");
  }
  std::shared_ptr<const World> world;
  std::vector<std::unique_ptr<UtmEnv>> envs;
  std::vector<std::unique_ptr<CorridorEnv>> corridor_envs;
  std::vector<Env*> raw;
  // Corridor observations are in the template frame: the checkpoint keeps the schema of the
  // Hero it fine-tunes.
  std::vector<policy::FeatureInfo> init_features;
  ObservationLayout layout = spec.layout;
  if (!spec.init_checkpoint.empty()) layout = policy::loadCheckpoint(spec.init_checkpoint).layout;
  if (corridor) {
    const policy::Checkpoint init = policy::loadCheckpoint(spec.init_checkpoint);
    init_features = init.features;
    corridor_envs = corridorEnvs(spec, actorOf(init), std::max(1, options.envs));
    for (auto& e : corridor_envs) raw.push_back(e.get());
  } else {
    const scenario::Scenario s = scenario::loadScenario(spec.scenario_file);
    World base = scenario::buildWorld(s, spec.scenario_file);
    WorldSampler sampler;
    if (s.has_encounters()) {
      auto generator =
          std::make_shared<const scenario::EncounterGenerator>(s, base, spec.scenario_file);
      sampler = [generator](std::uint64_t seed) { return generator->generate(seed); };
      // The schema's bounds and the first reset need a complete World: the first encounter.
      base = *generator->generate(0);
    }
    world = std::make_shared<const World>(std::move(base));
    std::vector<std::shared_ptr<const World>> fixed;
    if (!spec.mixed_scenarios.empty() && spec.mixed_fraction > 0.0) {
      fixed = loadFixedEncounters(spec.mixed_scenarios);
      sampler = mixedSampler(
          fixed, spec.mixed_fraction, sampler ? sampler : [world](std::uint64_t) { return world; });
    }
    std::vector<Opponent> fixed_population;
    for (const double lead : spec.mixed_pursuit_leads)
      fixed_population.push_back({std::nullopt, lead});
    for (const std::string& path : spec.mixed_population) {
      fixed_population.push_back({frozenOf(path), 0.0});
    }
    for (int i = 0; i < std::max(1, options.envs); ++i) {
      envs.push_back(std::make_unique<UtmEnv>(world, spec.phase, spec.rewards, layout));
      if (sampler) envs.back()->setWorldSampler(sampler);
      if (!fixed_population.empty())
        envs.back()->setFixedEncounterPopulation(fixed, fixed_population);
      raw.push_back(envs.back().get());
    }
  }
  if (!spec.hero_checkpoint.empty()) {
    const FrozenPolicy hero = frozenOf(spec.hero_checkpoint);
    for (auto& e : envs) e->setHeroPolicy(hero);
  }
  if (!spec.adversary_checkpoint.empty()) {
    const FrozenPolicy adv = frozenOf(spec.adversary_checkpoint);
    for (auto& e : envs) e->setAdversaryPolicy(adv);
  }
  if (!spec.adversary_population.empty() || !spec.pursuit_leads.empty()) {
    std::vector<Opponent> population;
    for (const double lead : spec.pursuit_leads) population.push_back({std::nullopt, lead});
    for (const std::string& path : spec.adversary_population) {
      population.push_back({frozenOf(path), 0.0});
    }
    for (auto& e : envs) e->setAdversaryPopulation(population);
  }

  PpoConfig cfg = options.ppo;
  cfg.learning_rate = spec.learning_rate;
  if (spec.entropy_coef) cfg.entropy_coef = *spec.entropy_coef;
  cfg.seed = deriveSeed(options.seed, static_cast<std::uint64_t>(spec.phase));
  if (spec.seed_salt != 0) cfg.seed = deriveSeed(cfg.seed, spec.seed_salt);
  cfg.num_threads = std::clamp(options.threads, 1, static_cast<int>(raw.size()));
  PpoTrainer trainer(raw, cfg);

  const std::string resume_path = spec.output + ".resume";
  std::uint64_t done = 0;
  if (options.resume && std::filesystem::exists(resume_path)) {
    const policy::Checkpoint ck = policy::loadCheckpoint(resume_path);
    if (!ck.resume) throw std::runtime_error(resume_path + ": has no resume state");
    trainer.setNetworks(ck.policy, ck.value, ck.normalizer);
    done = ck.provenance.episodes_trained;
    trainer.restoreResumeState(*ck.resume, done);
  } else if (!spec.init_checkpoint.empty()) {
    const policy::Checkpoint init = policy::loadCheckpoint(spec.init_checkpoint);
    trainer.setNetworks(init.policy, init.value, init.normalizer);
  }
  const bool hero_learns = spec.phase != Phase::kPhase2;
  auto refreshFriend = [&] {
    if (!hero_learns) return;
    const policy::Actor snapshot(trainer.policyNet(), trainer.normalizer());
    for (auto& e : envs) e->setFriendPolicy(snapshot);
    for (auto& e : corridor_envs) e->setPeerPolicy(snapshot);
  };
  refreshFriend();

  Window window;
  prepareLog(spec.log_csv, done, window);
  std::ofstream log(spec.log_csv, std::ios::app);
  PhaseResult result;

  auto makeCheckpoint = [&](std::uint64_t episodes) {
    policy::Checkpoint ck;
    ck.role = hero_learns ? policy::PolicyRole::kHero : policy::PolicyRole::kAdversary;
    trainer.exportTo(ck);
    ck.layout = layout;
    ck.features = corridor ? init_features : schemaOf(*world, spec.phase, layout);
    ck.provenance.rounds = spec.rounds;
    ck.provenance.command_line = options.command_line;
    ck.provenance.seed = options.seed;
    ck.provenance.git_commit = options.git_commit;
    ck.provenance.episodes_trained = episodes;
    ck.provenance.phase = phaseName(spec.phase);
    ck.provenance.final_metrics = {{"goal_rate_100", window.rate(&Window::Row::goal)},
                                   {"collision_rate_100", window.rate(&Window::Row::collision)},
                                   {"timeout_rate_100", window.rate(&Window::Row::timeout)},
                                   {"evasion_rate_100", window.evasion()},
                                   {"mean_reward_100", window.meanReward()}};
    return ck;
  };

  std::uint64_t episode = done;
  std::uint64_t updates = 0;
  const auto onEpisode = [&](const EpisodeStats& st) {
    const auto outcome = static_cast<EpisodeStatus>(st.info.outcome);
    const auto value = [&](const char* k) {
      const auto it = st.info.values.find(k);
      return it == st.info.values.end() ? 0.0 : it->second;
    };
    Window::Row row{outcome == EpisodeStatus::kGoalReached, outcome == EpisodeStatus::kCollision,
                    outcome == EpisodeStatus::kTimeout, value("engaged") > 0.5, st.episode_return};
    window.add(row);
    const double closest = value("min_sep_adversary");
    log << fmt::format(
        "{},{},{:d},{:d},{:d},{:d},{:d},{:.17g},{},{},{},{:.4f},{:.4f},{:.4f},{:.6g}\n", episode,
        scenarioLabel(spec.phase), row.goal, row.collision, row.timeout, row.engaged,
        row.engaged && !row.collision, st.episode_return, st.length,
        std::isfinite(closest) ? fmt::format("{:.4f}", closest) : "nan",
        static_cast<int>(value("passes")), window.rate(&Window::Row::goal),
        window.rate(&Window::Row::collision), window.evasion(), window.meanReward());
    ++episode;
    if (progress) {
      progress({spec.phase, episode, spec.episodes, window.rate(&Window::Row::goal),
                window.rate(&Window::Row::collision), window.evasion(), window.meanReward()});
    }
  };
  const auto onUpdate = [&](const UpdateStats&) {
    refreshFriend();
    if (++updates % static_cast<std::uint64_t>(std::max(1, options.checkpoint_every)) == 0) {
      log.flush();
      policy::Checkpoint ck = makeCheckpoint(episode);
      ck.resume = trainer.resumeState();
      policy::saveCheckpoint(resume_path, ck);
    }
  };
  if (spec.episodes > done) trainer.train(spec.episodes - done, onEpisode, onUpdate);
  log.flush();

  policy::saveCheckpoint(spec.output, makeCheckpoint(spec.episodes));
  std::filesystem::remove(resume_path);
  result.episodes = spec.episodes;
  result.goal_rate = window.rate(&Window::Row::goal);
  result.collision_rate = window.rate(&Window::Row::collision);
  result.timeout_rate = window.rate(&Window::Row::timeout);
  result.evasion_rate = window.evasion();
  result.mean_reward = window.meanReward();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace utm::training
