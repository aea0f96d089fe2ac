#include "apps/hyperparameter_study/workers.hpp"

#include <fmt/format.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include "rl/interrupt.hpp"

namespace rl::app::study {

void run_in_workers(int workers, int jobs, const std::function<void(int job)>& run_job) {
  if (workers < 1) throw std::invalid_argument("workers must be at least 1");
  if (workers == 1) {
    for (int job = 0; job < jobs; ++job) run_job(job);
    return;
  }
  std::fflush(nullptr);  // or buffered output would be printed once per child
  const pid_t parent = getpid();
  // Interrupts wait while workers are forked, until each has its handlers.
  const sigset_t interrupts = interrupt_signals();
  sigset_t unblocked;
  sigprocmask(SIG_BLOCK, &interrupts, &unblocked);
  std::vector<pid_t> children;
  for (int worker = 0; worker < workers; ++worker) {
    const pid_t pid = fork();
    if (pid < 0) {
      for (const pid_t child : children) kill(child, SIGTERM);  // each checkpoints and stops
      for (const pid_t child : children) waitpid(child, nullptr, 0);
      sigprocmask(SIG_SETMASK, &unblocked, nullptr);
      throw std::runtime_error("fork failed: cannot start a worker process");
    }
    if (pid == 0) {
      // Interrupts come from the parent (install_worker_interrupt_handlers);
      // a parent that quits at once takes its workers with it.
      install_worker_interrupt_handlers();
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      sigprocmask(SIG_SETMASK, &unblocked, nullptr);
      if (getppid() != parent) _exit(1);  // it quit before prctl
      int status = 0;
      try {
        for (int job = worker; job < jobs; job += workers) run_job(job);
      } catch (const std::exception& error) {
        const std::string what = error.what();
        std::fprintf(stderr, "worker %d: error: %s\n", worker,
                     what.substr(0, what.find('\n')).c_str());
        status = 1;
      }
      std::fflush(nullptr);
      _exit(status);  // not exit(): the parent's atexit handlers and static objects are its own
    }
    children.push_back(pid);
  }
  sigprocmask(SIG_SETMASK, &unblocked, nullptr);
  // Waits for every worker, passing an interrupt (Ctrl-C, SIGTERM) on to each
  // once as SIGTERM: each finishes its step, checkpoints and returns.
  std::vector<int> failed;
  std::vector<bool> running(children.size(), true);
  bool passed_on = false;
  for (std::size_t left = children.size(); left > 0;) {
    if (interrupt_requested() && !passed_on) {
      for (std::size_t k = 0; k < children.size(); ++k) {
        if (running[k]) kill(children[k], SIGTERM);
      }
      passed_on = true;
    }
    bool reaped = false;
    for (std::size_t k = 0; k < children.size(); ++k) {
      if (!running[k]) continue;
      int status = 0;
      const pid_t done = waitpid(children[k], &status, WNOHANG);
      if (done == 0) continue;
      running[k] = false;
      reaped = true;
      --left;
      if (done < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        failed.push_back(static_cast<int>(k));
      }
    }
    if (!reaped && left > 0) usleep(20'000);  // polled: a blocking wait would not see interrupts
  }
  std::sort(failed.begin(), failed.end());
  if (!failed.empty()) {
    throw std::runtime_error(fmt::format("{} of {} workers failed (workers {})", failed.size(),
                                         workers, fmt::join(failed, ", ")));
  }
}

}  // namespace rl::app::study
