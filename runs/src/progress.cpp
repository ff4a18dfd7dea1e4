#include "progress.hpp"

#include <algorithm>
#include <cstdio>
#include <unistd.h>

namespace jointly {

ProgressBar::ProgressBar(long total)
    : total_(total), terminal_(::isatty(STDERR_FILENO) != 0), start_(std::chrono::steady_clock::now()) {}

void ProgressBar::update(long done, const std::string& detail) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double share = total_ > 0 ? static_cast<double>(done) / static_cast<double>(total_) : 1.0;
  const double eta = done > 0 ? elapsed / static_cast<double>(done) * static_cast<double>(total_ - done) : 0.0;
  constexpr int kWidth = 24;
  const int filled = static_cast<int>(share * kWidth + 0.5);
  std::fprintf(stderr, "%s[%-*s] %3.0f%% %s | ETA %dm%02ds%s", terminal_ ? "\r" : "", kWidth,
               std::string(filled, '#').c_str(), 100 * share, detail.c_str(), static_cast<int>(eta) / 60,
               static_cast<int>(eta) % 60, terminal_ ? "\033[K" : "\n");
  std::fflush(stderr);
}

double ProgressBar::rate(long units) const {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  return static_cast<double>(units) / std::max(elapsed, 1e-9);
}

void ProgressBar::finish() {
  if (terminal_) std::fputc('\n', stderr);
}

}  // namespace jointly
