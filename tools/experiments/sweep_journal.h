// Journal of a running sweep (`utm sweep --out DIR [--resume]`), in DIR/sweep.journal/: a
// `parameters` file (the recorded parameters, one "key=value" line each) and one record per
// finished run (`d<density index>_s<seed>_<controller>.cell`, tools/experiments/
// journal_record.h: every metric and the sampled decisions, bit-exact), each written
// atomically as soon as the run finishes. A sweep killed at any point and resumed with the same
// arguments flies only the runs without a record and ends with the same outputs, byte for
// byte, as an uninterrupted one. The journal is removed once the final outputs are written.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "tools/experiments/sweep.h"

namespace utm::experiments {

/// The parameters the results of `config` depend on, as "key=value" lines: the corridor file's
/// checksum (tools/experiments/checksum.h), densities, seeds, controllers, interceptors, the
/// checksums of the checkpoints the controllers and interceptors fly, the XAI sample count and
/// the steady fraction. Not the thread count (results do not depend on it) nor file paths.
std::string sweepJournalParameters(const SweepConfig& config);

class SweepJournal {
 public:
  /// Opens `out_dir`/sweep.journal for `config`; the folder is written with the first run
  /// saved (a sweep that fails before flying writes nothing). Without `resume` an old journal
  /// is discarded. With `resume` an existing journal's parameters must equal
  /// sweepJournalParameters(config): otherwise throws std::invalid_argument naming the journal
  /// and the first differing line; without a journal the sweep starts from the beginning.
  SweepJournal(const std::filesystem::path& out_dir, const SweepConfig& config, bool resume);

  /// The folder of the journal.
  const std::filesystem::path& dir() const;
  /// Runs recorded when the journal was opened.
  int recordedRuns() const { return recorded_; }

  /// find: reads a run's record (std::runtime_error naming a damaged record);
  /// save: writes one atomically (thread-safe, one file per run; std::runtime_error when the
  /// folder cannot be written).
  SweepCellStore store() const;

  /// Deletes the journal (after the final outputs are written).
  void remove() const;

 private:
  struct State;  // shared with the store's functions
  std::shared_ptr<State> state_;
  int recorded_ = 0;
};

}  // namespace utm::experiments
