#pragma once
// One exercise's app, run by the workshop as a child process that Ctrl-C
// reaches through the workshop alone: the app has a process group of its own,
// so a terminal's interrupt comes only to the workshop, which passes it on
// once (as SIGTERM: the app finishes its step, checkpoints and exits with
// rl::kInterruptedStatus). A second Ctrl-C quits the workshop at once, and the
// app with it (PR_SET_PDEATHSIG), as a second Ctrl-C quits an app.

#include <filesystem>
#include <string>
#include <vector>

namespace rl::app::workshop {

/// Runs `argv` (argv[0] the executable) with its stdout and stderr in `log`
/// (appended to when `append`, else replaced) and returns its exit status, or
/// 128 plus the signal that ended it; 127 if it cannot be executed (the log
/// says so), as a shell's. Throws std::runtime_error naming the log if it
/// cannot be written, or if no process can be started.
int run_app_process(const std::vector<std::string>& argv, const std::filesystem::path& log,
                    bool append);

}  // namespace rl::app::workshop
