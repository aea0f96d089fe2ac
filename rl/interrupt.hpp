#pragma once
// Ctrl-C (SIGINT) and SIGTERM during training. The first asks the run to stop
// at the end of its current step: rl::TrainingRun then writes a checkpoint and
// the summary so far (interrupted.json, marked "interrupted", and "resumable"
// unless the trainee keeps no checkpoints, as runs of seconds do; summary.json
// is only ever a finished run's), and the app exits with kInterruptedStatus;
// `--resume DIR` continues to the numbers of a run that was never interrupted.
// The hyperparameter study pauses its trials the same way. The second exits
// at once, losing only what came after the last checkpoint.

#include <csignal>

namespace rl {

/// The exit status of an interrupted run: 128 + SIGINT, as shells report it.
constexpr int kInterruptedStatus = 130;

/// Installs the handlers (for SIGINT and SIGTERM) and unblocks both signals;
/// an app's main calls it once. A parent that starts the app with them
/// blocked (the workshop does) holds an early interrupt back until then, when
/// it is handled as any other.
void install_interrupt_handlers();
/// For a worker process a command forks (its interrupts come from the command,
/// rl::app::study::run_in_workers): SIGINT is ignored (a terminal's Ctrl-C
/// reaches the whole process group, the command included), and SIGTERM only
/// asks the worker to stop, however often it comes: the command's second
/// interrupt ends its workers with it.
void install_worker_interrupt_handlers();
/// {SIGINT, SIGTERM}: the signals to block while processes that will handle
/// them are forked.
sigset_t interrupt_signals();
/// Whether an interrupt has asked the run to stop.
bool interrupt_requested();

}  // namespace rl
