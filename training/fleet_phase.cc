#include "training/fleet_phase.h"

#include <fmt/format.h>

#include <chrono>
#include <fstream>
#include <stdexcept>

#include "policy/checkpoint.h"
#include "scenarios/corridor_builder.h"
#include "scenarios/corridor_generator.h"
#include "scenarios/corridor_loader.h"

namespace utm::training {

std::vector<Fleet> buildFleetPool(const FleetPhasePlan& plan) {
  if (plan.pool < 1) throw std::invalid_argument("fleet phase: pool must be >= 1");
  if (plan.generated < 0) throw std::invalid_argument("fleet phase: generated must be >= 0");
  if (plan.densities.empty()) throw std::invalid_argument("fleet phase: no densities");
  for (const int d : plan.densities) {
    if (d < 1) throw std::invalid_argument("fleet phase: densities must be >= 1");
  }
  std::vector<scenario::CorridorScenario> shapes;
  std::vector<std::string> names;
  for (const std::string& f : plan.corridors) {
    shapes.push_back(scenario::loadCorridor(f));
    names.push_back(f);
  }
  for (int g = 0; g < plan.generated; ++g) {
    const std::uint64_t s = plan.generated_seed_base + static_cast<std::uint64_t>(g);
    shapes.push_back(scenario::generateCorridor(s));
    names.push_back(fmt::format("<generated corridor {}>", s));
  }
  if (shapes.empty()) throw std::invalid_argument("fleet phase: no corridor in the pool");
  const int ns = static_cast<int>(shapes.size());
  const int nd = static_cast<int>(plan.densities.size());
  std::vector<Fleet> pool;
  pool.reserve(static_cast<std::size_t>(plan.pool));
  for (int j = 0; j < plan.pool; ++j) {
    scenario::CorridorOptions o;
    o.flights = plan.densities[(j / ns) % nd];
    pool.push_back(scenario::buildCorridorFleet(
        shapes[j % ns], plan.pool_seed_base + static_cast<std::uint64_t>(j), o, names[j % ns]));
  }
  return pool;
}

FleetPhaseResult trainFleetPhase(const FleetPhasePlan& plan, std::uint64_t seed,
                                 const std::string& command_line, const std::string& git_commit,
                                 const std::function<void(const FleetPhaseProgress&)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  auto report = [&](const FleetPhaseProgress& p) {
    if (progress) progress(p);
  };
  FleetPhaseResult res;
  report({"pool", 0, 1, fmt::format("building {} fleets", plan.pool)});
  auto pool = std::make_shared<const std::vector<Fleet>>(buildFleetPool(plan));
  res.pool_fleets = static_cast<int>(pool->size());
  report({"pool", 1, 1, fmt::format("{} fleets", res.pool_fleets)});

  FleetPpoConfig cfg = plan.ppo;
  cfg.seed = seed;
  cfg.observation.zones = pool->front().conflict;
  FleetPpoTrainer trainer(pool, cfg);
  std::vector<std::string> rounds;
  if (plan.clone_episodes > 0) {
    trainer.clone(plan.teacher, plan.clone_episodes, [&](const FleetCloneStats& s) {
      res.clone_samples = s.samples;
      res.clone_accuracy = s.accuracy;
      report({"clone", static_cast<std::uint64_t>(s.epoch + 1),
              static_cast<std::uint64_t>(cfg.clone_epochs),
              fmt::format("{} decisions, loss {:.3f}, agreement {:.1f}%", s.samples, s.loss,
                          100 * s.accuracy)});
    });
    rounds.push_back(fmt::format("clone {}: {} fleet runs, {} decisions, agreement {:.4f}",
                                 policy::avoidanceModeName(plan.teacher), plan.clone_episodes,
                                 res.clone_samples, res.clone_accuracy));
  }
  // Writes plan.output with the stages so far plus `last` (also mid-run, so that a long run can
  // be evaluated and is not lost).
  auto save = [&](const std::string& last) {
    policy::Checkpoint ck;
    trainer.exportTo(ck);
    ck.provenance.command_line = command_line;
    ck.provenance.seed = seed;
    ck.provenance.git_commit = git_commit;
    ck.provenance.phase = "fleet";
    ck.provenance.rounds = rounds;
    ck.provenance.rounds.push_back(last);
    ck.provenance.final_metrics["goal_rate"] = res.last_goal_rate;
    ck.provenance.final_metrics["crash_rate"] = res.last_crash_rate;
    ck.provenance.final_metrics["clone_accuracy"] = res.clone_accuracy;
    policy::saveCheckpoint(plan.output, ck);
  };
  std::ofstream log(plan.log_csv);
  if (!log) throw std::runtime_error("cannot write " + plan.log_csv);
  log << "update,episodes,samples,learners,goal_rate,crash_rate,los_share,guarded_share,"
         "mean_reward,"
         "policy_loss,value_loss,entropy,approx_kl,clip_fraction,explained_variance,value_only,"
         "seconds\n";
  int learners = 0, goals = 0, crashes = 0;
  double los = 0, guarded = 0, reward = 0;
  int eps = 0;
  trainer.train(
      plan.updates,
      [&](const FleetEpisodeStats& e) {
        learners += e.learners;
        goals += e.goals;
        crashes += e.crashes;
        los += e.los_share;
        guarded += e.guarded_share;
        reward += e.mean_reward;
        ++eps;
      },
      [&](const FleetUpdateStats& u) {
        const double goal_rate = learners > 0 ? double(goals) / learners : 0.0;
        const double crash_rate = learners > 0 ? double(crashes) / learners : 0.0;
        log << fmt::format(
            "{},{},{},{},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6g},{:.6g},{:.6g},{:.6g},"
            "{:.6g},{:.6g},{},{:.3f}\n",
            u.update, trainer.episodesDone(), u.samples, learners, goal_rate, crash_rate,
            los / std::max(eps, 1), guarded / std::max(eps, 1), reward / std::max(eps, 1),
            u.policy_loss, u.value_loss, u.entropy, u.approx_kl, u.clip_fraction,
            u.explained_variance, u.value_only ? 1 : 0, u.seconds);
        log.flush();
        res.last_goal_rate = goal_rate;
        res.last_crash_rate = crash_rate;
        report({"ppo", u.update + 1, plan.updates,
                fmt::format("goal {:5.1f}%  crash {:5.2f}%  LoS {:5.2f}%  guarded {:5.2f}%  ent "
                            "{:.3f}  kl {:.4f}",
                            100 * goal_rate, 100 * crash_rate, 100 * los / std::max(eps, 1),
                            100 * guarded / std::max(eps, 1), u.entropy, u.approx_kl)});
        learners = goals = crashes = eps = 0;
        los = guarded = reward = 0;
        if (plan.checkpoint_every > 0 && (u.update + 1) % plan.checkpoint_every == 0) {
          save(fmt::format("mappo: {} of {} updates", u.update + 1, plan.updates));
        }
      });
  res.updates = trainer.updatesDone();
  save(fmt::format("mappo: {} updates x {} fleet runs of {} steps", res.updates,
                   cfg.episodes_per_update, cfg.episode_steps));
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace utm::training
