// One process per run folder: a second lock is refused naming the holder, in
// this process or another; a released lock's file is gone; a lock file left by
// a dead process is taken over.
#include "rl/run_lock.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <stdexcept>
#include <string>

#include "rl/files.hpp"
#include "tests/support/scratch.hpp"

namespace rl {
namespace {
namespace fs = std::filesystem;

fs::path fresh(const std::string& name) {
  const auto dir = testing::scratch_path("run_lock_test", name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string refusal(const fs::path& dir) {
  try {
    RunLock second(dir);
  } catch (const std::runtime_error& error) {
    return error.what();
  }
  return "";
}

TEST(RunLock_Unit, ASecondLockIsRefusedNamingTheHolderUntilTheFirstEnds) {
  const auto dir = fresh("second");
  {
    RunLock first(dir);
    EXPECT_EQ(read_text_file(first.file()), "process " + std::to_string(getpid()) + "\n");
    const std::string message = refusal(dir);
    EXPECT_NE(message.find("is in use"), std::string::npos) << message;
    EXPECT_NE(message.find("process " + std::to_string(getpid())), std::string::npos) << message;
    EXPECT_NE(message.find("--out"), std::string::npos) << message;
  }
  EXPECT_FALSE(fs::exists(dir / "run.lock")) << "a released lock leaves no file";
  EXPECT_EQ(refusal(dir), "") << "free again";
}

TEST(RunLock_Unit, AnotherProcesssLockIsRefusedNamingIt) {
  const auto dir = fresh("other_process");
  int ready[2], done[2];
  ASSERT_EQ(pipe(ready), 0);
  ASSERT_EQ(pipe(done), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {  // holds the lock until the parent has tried
    RunLock held(dir);
    char byte = 1;
    (void)!write(ready[1], &byte, 1);
    (void)!read(done[0], &byte, 1);
    _exit(0);
  }
  char byte = 0;
  ASSERT_EQ(read(ready[0], &byte, 1), 1);
  const std::string message = refusal(dir);
  (void)!write(done[1], &byte, 1);
  int status = 0;
  waitpid(child, &status, 0);
  EXPECT_NE(message.find("process " + std::to_string(child)), std::string::npos) << message;
  EXPECT_EQ(refusal(dir), "") << "the child's end released it";
}

TEST(RunLock_Unit, ALockFileOfADeadProcessIsTakenOver) {
  const auto dir = fresh("stale");
  std::ofstream(dir / "run.lock") << "process 999999999\n";  // no flock behind it
  RunLock lock(dir);
  EXPECT_EQ(read_text_file(lock.file()), "process " + std::to_string(getpid()) + "\n");
}

TEST(RunLock_Unit, AFolderThatCannotHoldALockIsNamed) {
  const auto missing = fresh("parent") / "missing";
  try {
    RunLock lock(missing);
    FAIL() << "locked a folder that does not exist";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find((missing / "run.lock").string()), std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace rl
