#include "tools/progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>

namespace utm::tools {

ProgressBar::ProgressBar(long total, std::string label)
    : total_(total < 1 ? 1 : total),
      label_(std::move(label)),
      enabled_(isatty(fileno(stderr)) != 0),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

ProgressBar::~ProgressBar() {
  if (drawn_) std::fputc('\n', stderr);
}

double ProgressBar::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void ProgressBar::update(long done, const std::string& extra) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (done < total_ && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  constexpr int kWidth = 30;
  const double frac = static_cast<double>(done) / static_cast<double>(total_);
  const int filled = static_cast<int>(frac * kWidth);
  std::string bar(kWidth, ' ');
  for (int i = 0; i < filled && i < kWidth; ++i) bar[i] = '=';
  if (filled < kWidth) bar[filled] = '>';
  const double t = elapsed();
  const double eta = done > 0 ? t * (static_cast<double>(total_ - done) / done) : 0.0;
  std::fprintf(stderr, "\r%s [%s] %ld/%ld  %.1fs  eta %.1fs  %s\x1b[K", label_.c_str(), bar.c_str(),
               done, total_, t, eta, extra.c_str());
  std::fflush(stderr);
  drawn_ = true;
}

}  // namespace utm::tools
