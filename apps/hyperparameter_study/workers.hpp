#pragma once
// Jobs shared out among worker processes on this machine: worker k of N runs
// jobs k, k + N, k + 2N, ... in its own process, so trials that each use one
// core run side by side without sharing LibTorch's global state.
// Results travel through files (each job writes its own run folder).

#include <functional>

namespace rl::app::study {

/// Runs `run_job(0) ... run_job(jobs - 1)`: in this process with one worker,
/// otherwise in `workers` forked processes, waiting for all of them. Throws
/// std::runtime_error naming the workers that failed (each prints its reason).
/// An interrupt of this process (rl/interrupt.hpp) is passed on to each worker
/// once, and jobs see it as interrupt_requested(); a second one quits this
/// process and its workers at once.
void run_in_workers(int workers, int jobs, const std::function<void(int job)>& run_job);

}  // namespace rl::app::study
