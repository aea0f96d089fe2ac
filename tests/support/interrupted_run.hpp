#pragma once
// Ctrl-C during a run, for the app tests: the app is started as a user starts
// it, and SIGINT reaches it once it is some way in: its progress line (printed
// each tenth of the budget when the output is not a terminal) says so, or,
// for a quiet run, its first checkpoint is written.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <regex>
#include <string>

#include "rl/files.hpp"
#include "tests/support/app_process.hpp"

namespace rl::testing {

/// The largest "NN%" a progress line in `log` shows (0 before the first).
inline int percent_done(const std::filesystem::path& log) {
  std::error_code ignored;
  if (!std::filesystem::exists(log, ignored)) return 0;
  const std::string text = read_text_file(log);
  static const std::regex percent(R"(\] +(\d+)%)");
  int most = 0;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), percent);
       it != std::sregex_iterator(); ++it) {
    most = std::max(most, std::stoi((*it)[1].str()));
  }
  return most;
}

/// Whether a checkpoint (its manifest) is anywhere under `dir`.
inline bool checkpoint_written(const std::filesystem::path& dir) {
  std::error_code ignored;
  if (!std::filesystem::exists(dir, ignored)) return false;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir, ignored)) {
    if (entry.path().filename() == "manifest.json") return true;
  }
  return false;
}

/// Runs `command`, interrupts it with SIGINT once `ready()`, and returns its
/// exit status (-1 if it did not exit) and output, kept in `log`. A run that
/// ends first returns its own status.
inline CommandResult run_interrupted(const std::string& command, const std::function<bool()>& ready,
                                     const std::filesystem::path& log) {
  const std::string shell = "exec " + command + " > " + log.string() + " 2>&1";
  const pid_t child = fork();
  if (child == 0) {
    execl("/bin/sh", "sh", "-c", shell.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  for (int wait = 0; wait < 12000 && !ready(); ++wait) {
    if (waitpid(child, &status, WNOHANG) == child) {
      return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text_file(log)};
    }
    usleep(5000);
  }
  kill(child, SIGINT);
  waitpid(child, &status, 0);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text_file(log)};
}

/// As above, once the progress line in `log` reaches `percent`.
inline CommandResult run_interrupted(const std::string& command, int percent,
                                     const std::filesystem::path& log) {
  return run_interrupted(
      command, [&] { return percent_done(log) >= percent; }, log);
}

}  // namespace rl::testing
