// `utm shield --hero IN --out OUT [--slack 2] [--depth 3] [--safety-margin 4]
// [--separation-weight 0.5] | --predictive [--leads 0,0.5,1] [--opponent-model CKPT]...
// [--macro-steps 10] | --remove`:
// attaches a worst-case evasion shield (policy/evasion_shield.h) or a predictive shield
// (policy/predictive_shield.h) to a Hero checkpoint, or removes both. The shield then flies
// wherever the checkpoint does (scenario files, utm evaluate / exploit, frozen opponents in
// training).
// The networks are copied unchanged; the command line and commit go to the provenance rounds.
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "policy/checkpoint.h"
#include "tools/commands.h"
#include "tools/provenance.h"

namespace utm::tools {
namespace {

struct Options {
  std::string hero;
  std::string out;
  policy::EvasionShieldParams shield;
  bool predictive = false;
  policy::PredictiveShieldParams predictive_shield;
  std::vector<std::string> opponent_models;  // Adversary checkpoint paths
  bool remove = false;
};

int runShield(const Options& o) {
  policy::Checkpoint ckpt = policy::loadCheckpoint(o.hero);
  ckpt.shield.reset();
  ckpt.predictive_shield.reset();
  if (o.predictive) {
    policy::PredictiveShieldParams params = o.predictive_shield;
    for (const std::string& path : o.opponent_models) {
      params.opponent_checkpoints.push_back(
          policy::serializeCheckpoint(policy::loadCheckpoint(path)));
    }
    policy::checkPredictiveShieldParams(params);
    ckpt.predictive_shield = params;
  } else if (!o.remove) {
    policy::checkShieldParams(o.shield);
    ckpt.shield = o.shield;
  }
  ckpt.provenance.rounds.push_back(commandLine() + " at " + gitShortCommit());
  policy::saveCheckpoint(o.out, ckpt);
  if (ckpt.shield) {
    std::cout << o.out << ": shielded, depth " << ckpt.shield->search.depth << ", slack "
              << ckpt.shield->slack << "\n";
  } else if (ckpt.predictive_shield) {
    std::cout << o.out << ": predictive shield, " << ckpt.predictive_shield->pursuit_leads_s.size()
              << " pursuit models, " << ckpt.predictive_shield->opponent_checkpoints.size()
              << " learned models, escapes held " << ckpt.predictive_shield->macro_steps
              << " steps";
    if (ckpt.predictive_shield->belief_sharpness > 0.0) {
      std::cout << ", belief sharpness " << ckpt.predictive_shield->belief_sharpness;
    }
    std::cout << "\n";
  } else {
    std::cout << o.out << ": unshielded\n";
  }
  return kExitOk;
}

}  // namespace

void addShieldCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "shield",
      "Attach a worst-case evasion shield (the reference evader's search vetoing unsafe "
      "actions) or a predictive shield (simulated futures against pursuit models) to a Hero "
      "checkpoint, or remove it");
  cmd->add_option("--hero", o->hero, "Hero checkpoint to read")->required();
  cmd->add_option("--out", o->out, "checkpoint to write (may equal --hero)")->required();
  cmd->add_option("--slack", o->shield.slack,
                  "allowed worst-case shortfall from the best action (metres of route), >= 0")
      ->capture_default_str();
  cmd->add_option("--depth", o->shield.search.depth, "search horizon [steps]")
      ->check(CLI::Range(1, policy::ReferenceEvaderParams::kMaxDepth))
      ->capture_default_str();
  cmd->add_option("--safety-margin", o->shield.search.safety_margin_m,
                  "leaf separation margin [m], > 0")
      ->capture_default_str();
  cmd->add_option("--separation-weight", o->shield.search.separation_weight,
                  "leaf penalty weight [1/m], >= 0")
      ->capture_default_str();
  cmd->add_flag("--predictive", o->predictive,
                "attach the predictive shield instead (policy/predictive_shield.h)");
  cmd->add_option("--leads", o->predictive_shield.pursuit_leads_s,
                  "predictive: the opponent models' pursuit lead times [s], 1-8 values in [0, 5]")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--opponent-model", o->opponent_models,
                  "predictive: an Adversary checkpoint embedded as one more opponent model, flown "
                  "greedy (repeatable; pursuit and learned models 1-8 in all)");
  cmd->add_option("--macro-steps", o->predictive_shield.macro_steps,
                  "predictive: steps an escape action is held, [1, 50]")
      ->capture_default_str();
  cmd->add_option("--min-fit", o->predictive_shield.min_fit,
                  "predictive: plan against a model only when it predicted this share of the "
                  "Adversary's last --fit-window moves, [0, 1] (0: always)")
      ->capture_default_str();
  cmd->add_option("--fit-window", o->predictive_shield.fit_window,
                  "predictive: moves the model fit is counted over, [1, 1000]")
      ->capture_default_str();
  cmd->add_option("--belief-sharpness", o->predictive_shield.belief_sharpness,
                  "predictive: weight each model by exp(this x the Adversary's last --fit-window "
                  "moves it predicted), [0, 20] (0: equal weights)")
      ->capture_default_str();
  cmd->add_flag("--remove", o->remove, "write the checkpoint without a shield")
      ->excludes("--predictive");
  cmd->callback([o, &exit_code] {
    try {
      exit_code = runShield(*o);
    } catch (const std::invalid_argument& e) {
      std::cerr << "utm shield: " << e.what() << "\n";
      exit_code = kExitBadInput;
    } catch (const std::exception& e) {
      std::cerr << "utm shield: " << e.what() << "\n";
      exit_code = kExitFailure;
    }
  });
}

}  // namespace utm::tools
