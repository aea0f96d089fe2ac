#include "rl/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace rl {

ProgressLine::ProgressLine(std::string label, std::int64_t total, std::string unit)
    : label_(std::move(label)),
      total_(std::max<std::int64_t>(total, 1)),
      unit_(std::move(unit)),
      terminal_(isatty(fileno(stderr)) != 0),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

void ProgressLine::update(std::int64_t done, std::int64_t env_steps, double recent_return) {
  const auto now = std::chrono::steady_clock::now();
  const int tenth = static_cast<int>(10 * done / total_);
  const bool due =
      terminal_ ? now - last_print_ > std::chrono::milliseconds(100) : tenth > last_tenth_;
  if (!due) return;
  last_print_ = now;
  last_tenth_ = tenth;
  print(done, env_steps, recent_return, false);
}

void ProgressLine::finish(std::int64_t done, std::int64_t env_steps, double recent_return) {
  if (!terminal_ && last_tenth_ == 10) return;  // the 100% line is already in the log
  print(done, env_steps, recent_return, true);
}

void ProgressLine::print(std::int64_t done, std::int64_t env_steps, double recent_return,
                         bool final) {
  constexpr int kWidth = 24;
  const double fraction = std::clamp(static_cast<double>(done) / total_, 0.0, 1.0);
  const int filled = static_cast<int>(fraction * kWidth);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = seconds > 0 ? env_steps / seconds : 0.0;
  const std::string line =
      fmt::format("{} [{}{}] {:3.0f}%  {}/{} {}  {:.3g} steps/s  recent return {:.3f}", label_,
                  std::string(filled, '#'), std::string(kWidth - filled, '.'), 100 * fraction, done,
                  total_, unit_, rate, recent_return);
  if (terminal_) {
    std::fprintf(stderr, "\r%s\033[K%s", line.c_str(), final ? "\n" : "");
  } else {
    std::fprintf(stderr, "%s\n", line.c_str());
  }
  std::fflush(stderr);
}

}  // namespace rl
