// A terminal progress bar for long commands: `[=====>    ] 45/100  12.3s  eta 15.0s  extra`.
// Drawn on stderr only when stderr is a terminal, at most 10 times a second, so logs and CI
// output stay clean.
#pragma once

#include <chrono>
#include <string>

namespace utm::tools {

class ProgressBar {
 public:
  /// `total` >= 1 units of work; `label` prefixes the bar.
  ProgressBar(long total, std::string label);
  /// Ends the line if anything was drawn.
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  /// Reports `done` units finished; `extra` is shown after the timing (e.g. rates).
  void update(long done, const std::string& extra = {});
  /// Seconds since construction.
  double elapsed() const;

 private:
  long total_;
  std::string label_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace utm::tools
