// Journal of a running regression (`utm regress DIR [--resume]`), in DIR/.regress.journal/: a
// `parameters` file (the recorded parameters: --update and its reason, every case file with
// its checksum and, without --update, its golden's), the provenance the goldens record (source
// commit and command line, so every golden of one run names the same ones) and one record per
// finished case (`case_<index>.rec`, tools/experiments/journal_record.h: the case's result
// lines), each written atomically as soon as the case ends. A run killed at any point and
// resumed with the same arguments runs only the cases without a record; its lines and summary
// are those of an uninterrupted run. The journal is removed when the run ends.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "tools/experiments/regression.h"

namespace utm::experiments {

/// The parameters the results of a regression over `files` depend on, as "key=value" lines.
std::string regressJournalParameters(const std::vector<std::filesystem::path>& files, bool update,
                                     const std::string& reason);

class RegressJournal {
 public:
  /// Opens DIR/.regress.journal for a run of `options` (dir, update, provenance); the folder
  /// is written with the first case saved. Without `resume` an old journal is discarded. With
  /// `resume` an existing journal's parameters must equal regressJournalParameters: otherwise
  /// throws std::invalid_argument naming the journal and the first differing line; without a
  /// journal the run starts from the first case.
  RegressJournal(const RegressionOptions& options, bool resume);

  const std::filesystem::path& dir() const;
  /// Cases recorded when the journal was opened.
  int recordedCases() const { return recorded_; }
  /// The provenance the goldens record: the interrupted run's when resuming, else the options'.
  const GoldenProvenance& provenance() const;

  /// find: reads a case's record (std::runtime_error naming a damaged one); save: writes one
  /// atomically (std::runtime_error when the folder cannot be written).
  CaseStore store() const;

  /// Deletes the journal (when the run has ended).
  void remove() const;

 private:
  struct State;  // shared with the store's functions
  std::shared_ptr<State> state_;
  int recorded_ = 0;
};

}  // namespace utm::experiments
