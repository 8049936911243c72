// Sub-commands of the `utm` program. Each registers its options on the CLI11 app and returns
// the callback's exit code through the shared `exit_code`.
#pragma once

#include <CLI/CLI.hpp>

namespace utm::tools {

/// Exit codes shared by every sub-command.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;   ///< runtime failure (I/O, missing checkpoint...)
inline constexpr int kExitBadInput = 2;  ///< invalid scenario/config: nothing was written

/// `utm validate FILE...`
void addValidateCommand(CLI::App& app, int& exit_code);
/// `utm run FILE [--seed N] [--episodes N] [--fcd-output F] [--json]`
void addRunCommand(CLI::App& app, int& exit_code);
/// `utm train --phase {1,2,s1,s2} | --curriculum [...]`
void addTrainCommand(CLI::App& app, int& exit_code);
/// `utm evaluate [--episodes N] [--seed N] [--json]`: Table I
void addEvaluateCommand(CLI::App& app, int& exit_code);
/// `utm exploit`: exploitability of a Hero against fresh adversaries.
void addExploitCommand(CLI::App& app, int& exit_code);
/// `utm bench [--json]`: Table II decision latency and batched throughput
void addBenchCommand(CLI::App& app, int& exit_code);
/// `utm explain --scenario {1,2} [--episodes N] --out DIR [--json]`: XAI report, Table III
void addExplainCommand(CLI::App& app, int& exit_code);
/// `utm serve SCENARIO [--port 8813] [--bind 127.0.0.1] [--num-clients 1] [--fcd-output F]
/// [--controller hero|mvp|mvp-moves|orca|guard|none] [--interceptor policy|pursuit]` (three-agent
/// or corridor files), with the server's caps and timeouts as options (--max-commands,
/// --max-subscriptions, --max-string-bytes, --max-list-items, --max-parameter-bytes,
/// --max-message-bytes, --max-receive-buffer, --max-send-buffer, --max-clients, --idle-timeout,
/// --message-timeout, --connection-idle-timeout; docs/traci.md "Limits")
void addServeCommand(CLI::App& app, int& exit_code);
/// `utm cosim SCENARIO --sumo-cfg FILE.sumocfg [--steps N]`: lockstep co-simulation with SUMO
void addCosimCommand(CLI::App& app, int& exit_code);
/// `utm bench-fleet [--json]`: fleet step cost at 100/1,000/10,000 drones (docs/corridors.md)
void addFleetBenchCommand(CLI::App& app, int& exit_code);
/// The default fleet benchmark (100/1,000/10,000 drones), for a `utm bench --fleet` hook;
/// prints the table (or JSON with fleet.<N>.step_ms / bruteforce_step_ms) and returns the exit
/// code.
int runFleetBenchDefault(bool json);
/// `utm sweep CORRIDOR --densities LIST ... --out DIR [--resume]`: density sweep
/// (docs/corridors.md); runs journaled in DIR/sweep.journal, --resume continues a killed sweep
void addSweepCommand(CLI::App& app, int& exit_code);
/// `utm regress DIR [--update --reason TEXT] [--resume]`: batch scenario regression against
/// golden metrics and invariants; cases journaled in DIR/.regress.journal, --resume continues
/// a killed run
void addRegressCommand(CLI::App& app, int& exit_code);
/// `utm generate-corridor --seed N [--kind box|tube|any] [--flights N] --out FILE.pbtxt`
void addGenerateCorridorCommand(CLI::App& app, int& exit_code);
/// `utm shield --hero IN --out OUT [--slack S] [--depth D] | --remove`: a Hero's evasion shield
void addShieldCommand(CLI::App& app, int& exit_code);
/// `utm view INPUT -o OUT.html [--scenario FILE | --corridor FILE] [--density N] [--seed K]
/// [--controller NAME] [--stride N]`: 3-D replay page of an FCD file or a sweep run
void addViewCommand(CLI::App& app, int& exit_code);

}  // namespace utm::tools
