// `utm regress DIR [--update --reason TEXT] [--resume]`: batch scenario regression against golden
// metrics and invariants (tools/experiments/regression.h). Prints one line per case and per
// invariant (PASS / FAIL / NEW / STALE / ERROR, or UPDATE) and exits 1 on any failure, missing
// golden or stale golden. --update rewrites every golden file from the current run and requires
// --reason, which is stored in each golden with the source commit and this command line.
// Every finished case is journaled in DIR/.regress.journal as it ends
// (tools/experiments/regress_journal.h), so a killed run continues with --resume (same
// arguments) to the lines, summary and goldens of an uninterrupted one.
#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "tools/commands.h"
#include "tools/experiments/regress_journal.h"
#include "tools/experiments/regression.h"
#include "tools/provenance.h"

namespace utm::tools {
namespace {

struct Options {
  std::string dir;
  bool update = false;
  std::string reason;
  bool resume = false;  ///< continue the journal of an interrupted run in DIR
};

// This program's command line without --resume (a resumed run's goldens record the command of
// the run it continues).
std::string commandWithoutResume() {
  std::string c = commandLine();
  for (std::size_t at; (at = c.find(" --resume")) != std::string::npos;) c.erase(at, 9);
  return c;
}

int runRegress(const Options& o) {
  if (o.update && o.reason.empty()) {
    std::cerr << "utm regress: --update needs --reason TEXT (why the goldens change; it is "
                 "stored in every golden file)\n";
    return kExitBadInput;
  }
  experiments::RegressionOptions ro;
  ro.dir = o.dir;
  ro.update = o.update;
  ro.provenance = {o.reason, gitShortCommit(), commandWithoutResume()};
  const experiments::RegressJournal journal(ro, o.resume);
  if (journal.recordedCases() > 0) {
    std::cerr << fmt::format("utm regress: resuming, {} cases recorded in {}\n",
                             journal.recordedCases(), journal.dir().string());
  }
  ro.provenance = journal.provenance();
  ro.store = journal.store();
  // A folder that cannot be written (e.g. read-only) still runs, without a journal.
  ro.store.save = [save = ro.store.save, warned = false](
                      const std::string& name,
                      const std::vector<experiments::CaseReport>& lines) mutable {
    try {
      save(name, lines);
    } catch (const std::exception& e) {
      if (!warned) std::cerr << "utm regress: no journal (" << e.what() << ")\n";
      warned = true;
    }
  };
  std::cout << fmt::format("{:<40} {:<6} {:>8}  {}\n", "scenario", "result", "time_s", "detail");
  const auto print = [](const experiments::CaseReport& r) {
    const std::string secs = r.seconds > 0 ? fmt::format("{:.2f}", r.seconds) : "-";
    std::cout << fmt::format("{:<40} {:<6} {:>8}  {}\n", r.name,
                             experiments::caseStatusName(r.status), secs, r.detail)
              << std::flush;
  };
  const experiments::RegressionSummary s = experiments::runRegression(ro, print);
  journal.remove();
  std::cout << fmt::format("{} scenarios, {} failed, {} stale\n", s.cases, s.failed, s.stale);
  return s.ok() ? kExitOk : kExitFailure;
}

}  // namespace

void addRegressCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<Options>();
  CLI::App* cmd =
      app.add_subcommand("regress", "Run every scenario in DIR and compare with golden metrics");
  cmd->add_option("dir", o->dir, "regression folder")->required()->check(CLI::ExistingDirectory);
  cmd->add_flag("--update", o->update, "rewrite the golden files from this run (needs --reason)");
  cmd->add_option("--reason", o->reason, "why the goldens change (stored in each golden file)");
  cmd->add_flag("--resume", o->resume,
                "continue an interrupted run from DIR/.regress.journal (same arguments; cases "
                "already finished are replayed, not run again)");
  cmd->callback([o, &exit_code] {
    try {
      exit_code = runRegress(*o);
    } catch (const std::invalid_argument& e) {
      std::cerr << "utm regress: " << e.what() << "\n";
      exit_code = kExitBadInput;
    } catch (const std::exception& e) {
      std::cerr << "utm regress: " << e.what() << "\n";
      exit_code = kExitFailure;
    }
  });
}

}  // namespace utm::tools
