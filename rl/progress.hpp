#pragma once
// The console progress line for long loops: bar, percent, steps/s and the recent
// mean return. On a terminal it redraws one line at most ten times a second; in a
// log file (CI) it prints a line at every tenth of the way.

#include <chrono>
#include <cstdint>
#include <string>

namespace rl {

class ProgressLine {
 public:
  /// `total` units of work (episodes or steps), named `unit` in the output.
  ProgressLine(std::string label, std::int64_t total, std::string unit);

  /// Reports `done` units and `env_steps` env steps so far; cheap when it prints nothing.
  void update(std::int64_t done, std::int64_t env_steps, double recent_return);
  /// Prints the final line (`done` units: fewer than the total when the run
  /// stopped early) and a newline.
  void finish(std::int64_t done, std::int64_t env_steps, double recent_return);

 private:
  void print(std::int64_t done, std::int64_t env_steps, double recent_return, bool final);

  std::string label_;
  std::int64_t total_;
  std::string unit_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
  int last_tenth_ = -1;
};

}  // namespace rl
