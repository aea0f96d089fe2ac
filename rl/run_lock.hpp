#pragma once
// One process per run folder: a RunLock holds an exclusive flock(2) on
// `<dir>/run.lock`, which names the holder's process ID, until it is
// destroyed (and then removes the file). A second process (or a second lock in
// the same process) on the same folder is refused with a message naming the
// holder. A lock file left by a process that died holds no flock (the kernel
// drops it with the process), so the next run simply takes it over.

#include <filesystem>

namespace rl {

class RunLock {
 public:
  /// Locks `dir` (which must exist); throws std::runtime_error naming the
  /// process that holds it, or why the lock file could not be made.
  explicit RunLock(const std::filesystem::path& dir);
  ~RunLock();
  RunLock(RunLock&& other) noexcept;
  RunLock& operator=(RunLock&& other) noexcept;
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

  /// `<dir>/run.lock`.
  const std::filesystem::path& file() const { return file_; }

 private:
  void release() noexcept;
  std::filesystem::path file_;
  int fd_ = -1;
};

}  // namespace rl
