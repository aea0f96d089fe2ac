#include "apps/workshop/app_process.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "rl/interrupt.hpp"

namespace rl::app::workshop {

int run_app_process(const std::vector<std::string>& argv, const std::filesystem::path& log,
                    bool append) {
  const int log_fd =
      open(log.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | (append ? O_APPEND : O_TRUNC), 0644);
  if (log_fd < 0) {
    throw std::runtime_error("cannot write " + log.string() + ": " + std::strerror(errno));
  }
  std::vector<char*> args;
  for (const auto& arg : argv) args.push_back(const_cast<char*>(arg.c_str()));
  args.push_back(nullptr);
  std::fflush(nullptr);  // or buffered output would be printed by the child too
  const pid_t parent = getpid();
  // The app starts with interrupts blocked, so one that comes before its
  // handlers are in (LibTorch takes a while to load) waits for them instead of
  // killing it; install_interrupt_handlers() unblocks them.
  const sigset_t interrupts = interrupt_signals();
  sigset_t unblocked;
  sigprocmask(SIG_BLOCK, &interrupts, &unblocked);
  const pid_t child = fork();
  if (child < 0) {
    sigprocmask(SIG_SETMASK, &unblocked, nullptr);
    close(log_fd);
    throw std::runtime_error("fork failed: cannot start " + argv.front());
  }
  if (child == 0) {
    // Only async-signal-safe calls until exec.
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);  // the workshop quit before prctl
    // Not the terminal: an app in a background process group that read it would stop.
    const int nothing = open("/dev/null", O_RDONLY);
    if (nothing >= 0) dup2(nothing, STDIN_FILENO);
    dup2(log_fd, STDOUT_FILENO);
    dup2(log_fd, STDERR_FILENO);
    execv(args.front(), args.data());
    constexpr char kNote[] = "workshop: cannot execute the app\n";
    (void)!write(STDERR_FILENO, kNote, sizeof kNote - 1);
    _exit(127);
  }
  setpgid(child, child);  // as the child does: whichever runs first, it is done before a signal
  sigprocmask(SIG_SETMASK, &unblocked, nullptr);
  close(log_fd);
  // Polled: a blocking wait would not see the workshop's own interrupt.
  bool passed_on = false;
  int status = 0;
  while (true) {
    if (interrupt_requested() && !passed_on) {
      kill(child, SIGTERM);
      passed_on = true;
    }
    const pid_t done = waitpid(child, &status, WNOHANG);
    if (done == child) break;
    if (done < 0 && errno != EINTR) {
      throw std::runtime_error("lost the app " + argv.front() + ": " + std::strerror(errno));
    }
    usleep(20'000);
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

}  // namespace rl::app::workshop
