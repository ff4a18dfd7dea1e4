// A progress line on stderr for long work: redrawn in place on a terminal, one line per update
// otherwise (logs, CI).
#pragma once

#include <chrono>
#include <string>

namespace jointly {

class ProgressBar {
 public:
  explicit ProgressBar(long total);
  // `done` of `total` units finished; `detail` follows the bar.
  void update(long done, const std::string& detail);
  void finish();
  // Work units per second since the bar was made.
  double rate(long units) const;

 private:
  long total_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace jointly
