// Ctrl-C's handling: the first interrupt only asks the run to stop (the
// process goes on); the second exits at once with kInterruptedStatus.
#include "rl/interrupt.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>

namespace rl {
namespace {

TEST(Interrupt_Unit, TheFirstInterruptAsksTheSecondExitsAtOnce) {
  // In a child, so that the handlers and the exit stay out of the test binary.
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    install_interrupt_handlers();
    if (interrupt_requested()) _exit(2);  // nothing asked yet
    raise(SIGINT);
    if (!interrupt_requested()) _exit(3);  // the first interrupt must be seen
    raise(SIGTERM);                        // the second, of either kind
    _exit(0);                              // not reached
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << "the first interrupt must not kill the process";
  EXPECT_EQ(WEXITSTATUS(status), kInterruptedStatus);
}

}  // namespace
}  // namespace rl
