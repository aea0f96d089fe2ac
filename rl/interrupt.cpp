#include "rl/interrupt.hpp"

#include <unistd.h>

#include <atomic>
#include <csignal>

namespace rl {
namespace {

std::atomic<int> interrupts{0};

extern "C" void on_interrupt(int) {
  if (interrupts.fetch_add(1) > 0) _exit(kInterruptedStatus);  // the second: at once
  constexpr char kNote[] =
      "\ninterrupted: finishing this step, then stopping with the work kept (interrupt again to "
      "quit at once)\n";
  (void)!write(STDERR_FILENO, kNote, sizeof kNote - 1);  // async-signal-safe, unlike stdio
}

extern "C" void on_worker_interrupt(int) { interrupts.store(1); }

}  // namespace

void install_worker_interrupt_handlers() {
  interrupts.store(0);  // the command's count is its own
  struct sigaction action {};
  action.sa_handler = on_worker_interrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  sigaction(SIGTERM, &action, nullptr);
  signal(SIGINT, SIG_IGN);
}

void install_interrupt_handlers() {
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  const sigset_t interrupts = interrupt_signals();
  sigprocmask(SIG_UNBLOCK, &interrupts, nullptr);
}

sigset_t interrupt_signals() {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  return signals;
}

bool interrupt_requested() { return interrupts.load() > 0; }

}  // namespace rl
