#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "scenarios/scenario_error.h"
#include "tools/commands.h"
#include "tools/progress.h"
#include "tools/provenance.h"
#include "training/curriculum.h"
#include "training/fleet_phase.h"
#include "training/robust_curriculum.h"

namespace utm::tools {

namespace {

struct TrainCliOptions {
  std::string phase;
  bool curriculum = false;
  bool robust = false;
  bool distill = false;  // --distill: only the robust curriculum's expert iterations
  int rounds = 3;
  int distill_iterations = training::RobustPlan{}.distill_iterations;
  int distill_episodes = training::RobustPlan{}.distill_episodes;
  int distill_blame_window = training::RobustPlan{}.distill_blame_window;
  double entropy = 0.01;
  double paper_fraction = training::RobustPlan{}.paper_fraction;
  int clone_episodes = 2000;
  bool paper_layout_adversaries = training::RobustPlan{}.paper_layout_adversaries;
  int exploiter_rounds = training::RobustPlan{}.exploiter_rounds;
  int exploiters = training::RobustPlan{}.exploiters_per_round;
  double exploiter_fraction = training::RobustPlan{}.exploiter_fraction;
  std::uint64_t exploiter_hero_episodes = training::RobustPlan{}.exploiter_hero_episodes;
  std::string paper_adversary = "<policy-dir>/adversary_phase2.ckpt";
  std::string robust_scenario = "scenarios/stock/robust.pbtxt";
  std::uint64_t episodes = 0;
  double episode_scale = 1.0;
  std::uint64_t seed = 1;
  std::string scenario_dir = "scenarios/stock";
  std::string corridor = "scenarios/corridors/corridor_high.pbtxt";
  std::string policy_dir = "policy";
  int threads = 2;
  bool resume = false;
  int checkpoint_every = 10;
  training::FleetPhasePlan fleet;  // --phase fleet
  int max_intruders = IntruderObservationParams{}.max_intruders;
};

// --phase fleet: the dense-traffic policy (training/fleet_phase.h).
int runFleetTrain(const TrainCliOptions& o, const std::string& command_line) {
  training::FleetPhasePlan plan = o.fleet;
  plan.output = o.policy_dir + "/hero_fleet.ckpt";
  plan.log_csv = o.policy_dir + "/train_fleet.csv";
  plan.ppo.threads = std::max(1, o.threads);
  plan.ppo.episodes_per_update = std::max(plan.ppo.episodes_per_update, plan.ppo.threads);
  plan.ppo.observation.max_intruders = o.max_intruders;
  try {
    const training::FleetPhaseResult r = training::trainFleetPhase(
        plan, o.seed, command_line, gitCommit(), [](const training::FleetPhaseProgress& p) {
          std::cout << fmt::format("{:<5} {:>4}/{:<4} {}\n", p.stage, p.done, p.total, p.detail)
                    << std::flush;
        });
    std::cout << fmt::format(
        "fleet: {} pool fleets, clone agreement {:.1f}% over {} decisions, {} updates in {:.1f} s "
        "(last update: goal {:.1f}%, crash {:.2f}% of learners)  -> {}\n",
        r.pool_fleets, 100 * r.clone_accuracy, r.clone_samples, r.updates, r.seconds,
        100 * r.last_goal_rate, 100 * r.last_crash_rate, plan.output);
  } catch (const std::invalid_argument& e) {
    std::cerr << "utm train: fleet: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "utm train: fleet: " << e.what() << "\n";
    return kExitFailure;
  }
  return kExitOk;
}

int runTrain(const TrainCliOptions& o, const std::string& command_line) {
  if (static_cast<int>(o.curriculum) + static_cast<int>(o.robust) + static_cast<int>(o.distill) +
          (o.phase.empty() ? 0 : 1) !=
      1) {
    std::cerr << "utm train: give exactly one of --phase {1,2,s1,s2,corridor,fleet}, --curriculum, "
                 "--robust or --distill\n";
    return kExitBadInput;
  }
  if (o.distill_iterations < 0 || o.distill_episodes < 1 || o.distill_blame_window < 1 ||
      (o.distill && o.distill_iterations < 1)) {
    std::cerr << "utm train: --distill-iterations must be >= 0 (>= 1 with --distill), "
                 "--distill-episodes and --distill-blame-window >= 1\n";
    return kExitBadInput;
  }
  if (o.rounds < 1) {
    std::cerr << "utm train: --rounds must be >= 1\n";
    return kExitBadInput;
  }
  if (o.phase == "fleet") return runFleetTrain(o, command_line);
  std::vector<training::PhaseSpec> specs =
      training::stockCurriculum(o.scenario_dir, o.policy_dir, o.episode_scale);
  training::RobustPlan plan;
  if (o.robust || o.distill) {
    plan.scenario_file = o.robust_scenario;
    plan.policy_dir = o.policy_dir;
    plan.rounds = o.rounds;
    plan.entropy_coef = o.entropy;
    plan.clone_episodes = o.clone_episodes;
    plan.hero_paper_files = {o.scenario_dir + "/scenario1.pbtxt",
                             o.scenario_dir + "/scenario2.pbtxt"};
    plan.adversary_paper_files = {o.scenario_dir + "/phase2.pbtxt"};
    plan.paper_fraction = o.paper_fraction;
    plan.paper_layout_adversaries = o.paper_layout_adversaries;
    plan.exploiter_rounds = o.exploiter_rounds;
    plan.exploiters_per_round = o.exploiters;
    plan.exploiter_fraction = o.exploiter_fraction;
    plan.exploiter_hero_episodes = o.exploiter_hero_episodes;
    plan.exploiter_file = o.scenario_dir + "/phase2.pbtxt";
    plan.paper_adversary = o.paper_adversary;
    plan.distill_iterations = o.distill_iterations;
    plan.distill_episodes = o.distill_episodes;
    plan.distill_blame_window = o.distill_blame_window;
    if (o.paper_adversary == TrainCliOptions{}.paper_adversary) {
      plan.paper_adversary = o.policy_dir + "/adversary_phase2.ckpt";
      if (!std::filesystem::exists(plan.paper_adversary)) {
        if (plan.exploiter_rounds > 0) {
          std::cout << fmt::format(
              "{} not found: exploiter rounds fly without the paper's adversary\n",
              plan.paper_adversary);
        }
        plan.paper_adversary.clear();
      }
    }
    const auto scaled = [&](std::uint64_t n) {
      return std::max<std::uint64_t>(1, std::llround(static_cast<double>(n) * o.episode_scale));
    };
    plan.hero_episodes0 = scaled(plan.hero_episodes0);
    plan.hero_episodes = scaled(plan.hero_episodes);
    plan.adversary_episodes = scaled(plan.adversary_episodes);
    plan.exploiter_episodes = scaled(plan.exploiter_episodes);
    plan.exploiter_hero_episodes = scaled(plan.exploiter_hero_episodes);
    specs = o.distill ? std::vector<training::PhaseSpec>{} : training::robustCurriculum(plan);
  } else if (o.phase == "corridor") {
    specs = {training::corridorPhase(o.corridor, o.policy_dir, o.episode_scale)};
  } else if (!o.curriculum && !o.robust) {
    std::erase_if(specs, [&](const training::PhaseSpec& s) {
      return o.phase != training::phaseName(s.phase);
    });
    if (specs.empty()) {
      std::cerr << "utm train: --phase must be 1, 2, s1, s2, corridor or fleet (got '" << o.phase
                << "')\n";
      return kExitBadInput;
    }
  }
  if (o.episodes > 0) {
    for (auto& s : specs) s.episodes = o.episodes;
  }
  training::TrainOptions opt;
  opt.seed = o.seed;
  opt.envs = std::max(1, o.threads);
  opt.threads = std::max(1, o.threads);
  opt.resume = o.resume;
  opt.checkpoint_every = std::max(1, o.checkpoint_every);
  opt.command_line = command_line;
  opt.git_commit = gitCommit();

  if (o.robust && plan.clone_episodes > 0) {
    try {
      std::cout << fmt::format("cloning the reference evader over {} episodes...\n",
                               plan.clone_episodes);
      const training::CloneResult r =
          training::cloneRound0(plan, o.seed, command_line, gitCommit());
      const std::string path = training::robustClonePath(plan);
      std::cout << fmt::format(
          "hero_clone   : {} decisions, teacher goal {:.1f}%, agreement {:.1f}%, {:.1f} s  -> {}\n",
          r.decisions, 100 * r.teacher_goal_rate, 100 * r.accuracy, r.seconds, path);
    } catch (const std::exception& e) {
      std::cerr << "utm train: clone: " << e.what() << "\n";
      return kExitFailure;
    }
  }
  for (const training::PhaseSpec& spec : specs) {
    const std::string label =
        o.robust ? fmt::format("{:<13}", std::filesystem::path(spec.output).stem().string())
                 : fmt::format("phase {:<2}", training::phaseName(spec.phase));
    try {
      ProgressBar bar(static_cast<long>(spec.episodes), label);
      const training::PhaseResult r =
          training::trainPhase(spec, opt, [&](const training::PhaseProgress& p) {
            bar.update(static_cast<long>(p.episode),
                       fmt::format("goal {:5.1f}%  coll {:5.1f}%  evade {:5.1f}%  R {:8.1f}",
                                   100 * p.goal_rate, 100 * p.collision_rate, 100 * p.evasion_rate,
                                   p.mean_reward));
          });
      std::cout << fmt::format(
          "{}: {} episodes in {:.1f} s  (last 100: goal {:.1f}%  collision {:.1f}%  timeout "
          "{:.1f}%  evasion {:.1f}%  reward {:.1f})  -> {}\n",
          label, r.episodes, r.seconds, 100 * r.goal_rate, 100 * r.collision_rate,
          100 * r.timeout_rate, 100 * r.evasion_rate, r.mean_reward, spec.output);
    } catch (const std::exception& e) {
      std::cerr << "utm train: " << label << ": " << e.what() << "\n";
      return kExitFailure;
    }
  }
  if (plan.distill_iterations > 0 && (o.robust || o.distill)) {
    try {
      std::cout << fmt::format(
          "distilling the clairvoyant planner into the Hero: {} iterations "
          "x {} episodes...\n",
          plan.distill_iterations, plan.distill_episodes);
      const training::DistillResult r = training::distillRound(
          plan, o.seed, command_line, gitCommit(), [](int i, const training::DistillIteration& f) {
            std::cout << fmt::format(
                             "distill {:>2}  : Hero goal {:.1f}%, collision {:.1f}%; {} decisions, "
                             "{} relabelled; label agreement {:.1f}% -> {:.1f}%; {:.1f} s\n",
                             i + 1, 100 * f.hero_goal_rate, 100 * f.hero_collision_rate,
                             f.decisions, f.relabelled, 100 * f.accuracy_before, 100 * f.accuracy,
                             f.seconds)
                      << std::flush;
          });
      std::cout << fmt::format("distilled in {:.1f} s  -> {}\n", r.seconds,
                               training::robustDistilledPath(plan));
    } catch (const scenario::ScenarioError& e) {
      std::cerr << e.what() << "\n";
      return kExitBadInput;
    } catch (const std::exception& e) {
      std::cerr << "utm train: distill: " << e.what() << "\n";
      return kExitFailure;
    }
  }
  if (o.robust || o.distill) {
    const auto copy = [](const std::string& from, const std::string& to) {
      std::filesystem::copy_file(from, to, std::filesystem::copy_options::overwrite_existing);
      std::cout << fmt::format("{} -> {}\n", from, to);
    };
    copy(training::lastRoundHero(plan), training::robustHeroPath(plan));
    if (o.robust) copy(training::lastRoundAdversary(plan), training::robustAdversaryPath(plan));
  }
  return kExitOk;
}

}  // namespace

void addTrainCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<TrainCliOptions>();
  auto* cmd = app.add_subcommand(
      "train", "Train policies with PPO: one curriculum phase or the whole curriculum");
  cmd->add_option("--phase", o->phase,
                  "Phase to train: 1, 2, s1, s2 (the paper's), corridor (fine-tunes the "
                  "Scenario 2 Hero in corridor traffic) or fleet (the dense-traffic policy: "
                  "multi-agent PPO in corridor fleets, docs/fleet-policy.md)");
  cmd->add_flag("--curriculum", o->curriculum, "Train the paper's four phases in order");
  cmd->add_flag("--robust", o->robust,
                "Train the robust curriculum: a Hero on generated encounters with the ego-centric "
                "observation, then adversarial rounds (docs/robust.md)");
  cmd->add_flag("--distill", o->distill,
                "Only the robust curriculum's expert iterations (--distill-iterations), from the "
                "last round's Hero and Adversaries in <policy-dir>/robust");
  cmd->add_option("--distill-iterations", o->distill_iterations,
                  "--robust / --distill: expert iterations after the last round: the clairvoyant "
                  "planner labels the Hero's decisions, the Hero is fitted to them (0 = none)")
      ->capture_default_str();
  cmd->add_option("--distill-episodes", o->distill_episodes,
                  "--robust / --distill: Hero episodes per expert iteration")
      ->capture_default_str();
  cmd->add_option("--distill-blame-window", o->distill_blame_window,
                  "--robust / --distill: relabel a decision only when the Hero's own future "
                  "collides within this many steps")
      ->capture_default_str();
  cmd->add_option("--rounds", o->rounds, "--robust: adversarial rounds after round 0")
      ->capture_default_str();
  cmd->add_option("--clone-episodes", o->clone_episodes,
                  "--robust: start round 0 from the reference evader cloned over N episodes "
                  "(0: from scratch)")
      ->capture_default_str();
  cmd->add_option("--entropy", o->entropy, "--robust: PPO entropy coefficient")
      ->capture_default_str();
  cmd->add_option("--paper-fraction", o->paper_fraction,
                  "--robust: fraction of every phase's episodes flown on the paper's own "
                  "encounters (scenario1/2 for the Hero, phase2 for the Adversary), in [0, 1]")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_flag("--paper-layout-adversaries,!--no-paper-layout-adversaries",
                o->paper_layout_adversaries,
                "--robust: each round also trains an Adversary on the paper's 18-D observation "
                "(absolute positions), added to the Hero's population (default: on)");
  cmd->add_option("--exploiter-rounds", o->exploiter_rounds,
                  "--robust: exploiter rounds after the adversarial rounds (fresh Adversaries on "
                  "the paper's encounter, then the Hero against them; 0: none)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--exploiters", o->exploiters, "--robust: fresh Adversaries per exploiter round")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--exploiter-hero-episodes", o->exploiter_hero_episodes,
                  "--robust: Hero episodes per exploiter round")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--exploiter-fraction", o->exploiter_fraction,
                  "--robust: share of the Hero's exploiter-round episodes flown on the paper's "
                  "Scenario 1/2 encounters against the exploiters, in (0, 1]")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--paper-adversary", o->paper_adversary,
                  "--robust: the paper's Phase 2 Adversary, also flown in those episodes (\"\": "
                  "none; skipped when the default file is missing)")
      ->capture_default_str();
  cmd->add_option("--robust-scenario", o->robust_scenario,
                  "--robust: scenario file with generated encounters")
      ->capture_default_str();
  cmd->add_option("--episodes", o->episodes,
                  "Episodes per phase (default: the paper's 1000/1000/7000/7000; corridor 6000)");
  cmd->add_option("--episode-scale", o->episode_scale,
                  "Multiply the paper's episode counts (e.g. 0.01 for a smoke run)")
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "Training seed")->capture_default_str();
  cmd->add_option("--scenario-dir", o->scenario_dir, "Folder of the phase scenario files")
      ->capture_default_str();
  cmd->add_option("--corridor", o->corridor, "Corridor file of the corridor phase")
      ->capture_default_str();
  cmd->add_option("--policy-dir", o->policy_dir, "Folder for checkpoints and training logs")
      ->capture_default_str();
  cmd->add_option("--threads", o->threads, "Parallel environments / collection threads")
      ->capture_default_str();
  cmd->add_option("--checkpoint-every", o->checkpoint_every,
                  "PPO updates between resume checkpoints (<output>.resume)")
      ->capture_default_str();
  cmd->add_option("--updates", o->fleet.updates, "--phase fleet: PPO updates after cloning")
      ->capture_default_str();
  cmd->add_option("--clone-runs", o->fleet.clone_episodes,
                  "--phase fleet: fleet runs of the cloned teacher (six-move MVP; 0: no cloning)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--fleet-corridor", o->fleet.corridors,
                  "--phase fleet: corridor files of the training pool (repeat the option)")
      ->capture_default_str();
  cmd->add_option("--generated", o->fleet.generated,
                  "--phase fleet: generated corridor shapes in the pool (generator seeds 5000..)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--pool", o->fleet.pool, "--phase fleet: fleets in the training pool")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--densities", o->fleet.densities,
                  "--phase fleet: flights per pool fleet, cycled over the pool")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--episode-steps", o->fleet.ppo.episode_steps,
                  "--phase fleet: steps per fleet run (truncation)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-intruders", o->max_intruders,
                  "--phase fleet: K, intruder slots of the observation")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  cmd->add_flag(
      "--no-guard", [o](std::int64_t) { o->fleet.ppo.guard = false; },
      "--phase fleet: learners fly without the collision guard's action mask (ablation; the "
      "fleet controller always flies through it)");
  cmd->add_flag("--resume", o->resume,
                "Continue an interrupted phase from its last checkpoint (<output>.resume)");
  cmd->callback([o, &exit_code] { exit_code = runTrain(*o, commandLine()); });
}

}  // namespace utm::tools
