#include "rl/run_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace rl {
namespace {

/// What the lock file says of its holder ("process 1234"), or "another process".
std::string holder_of(int fd) {
  char text[64] = {};
  const ssize_t n = pread(fd, text, sizeof text - 1, 0);
  if (n <= 0) return "another process";
  std::string holder(text, static_cast<std::size_t>(n));
  while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
  return holder.empty() ? "another process" : holder;
}

/// Whether `fd` is still the file at `path` (not one a releasing holder
/// unlinked after this process opened it).
bool still_at(int fd, const std::filesystem::path& path) {
  struct stat open_file {
  }, named{};
  return fstat(fd, &open_file) == 0 && stat(path.c_str(), &named) == 0 &&
         open_file.st_ino == named.st_ino && open_file.st_dev == named.st_dev;
}

}  // namespace

RunLock::RunLock(const std::filesystem::path& dir) : file_(dir / "run.lock") {
  for (;;) {
    fd_ = open(file_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) {
      throw std::runtime_error(file_.string() + ": cannot make the run's lock file (" +
                               std::strerror(errno) + ")");
    }
    if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      const std::string holder = error == EWOULDBLOCK ? holder_of(fd_) : "";
      close(fd_);
      fd_ = -1;
      if (error != EWOULDBLOCK) {
        throw std::runtime_error(file_.string() + ": cannot lock the run folder (" +
                                 std::strerror(error) + ")");
      }
      throw std::runtime_error(dir.string() + " is in use: " + holder + " is running in it (" +
                               file_.string() + "); wait for it to end, or give another --out");
    }
    if (still_at(fd_, file_)) break;
    close(fd_);  // the holder removed this file as we opened it: lock the new one
    fd_ = -1;
  }
  const std::string holder = "process " + std::to_string(getpid()) + "\n";
  if (ftruncate(fd_, 0) != 0 ||
      pwrite(fd_, holder.data(), holder.size(), 0) != static_cast<ssize_t>(holder.size())) {
    const int error = errno;
    release();
    throw std::runtime_error(file_.string() + ": cannot write the run's lock file (" +
                             std::strerror(error) + ")");
  }
}

RunLock::~RunLock() { release(); }

RunLock::RunLock(RunLock&& other) noexcept : file_(std::move(other.file_)), fd_(other.fd_) {
  other.fd_ = -1;
}

RunLock& RunLock::operator=(RunLock&& other) noexcept {
  if (this != &other) {
    release();
    file_ = std::move(other.file_);
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

void RunLock::release() noexcept {
  if (fd_ < 0) return;
  unlink(file_.c_str());  // while still holding it: whoever opened it sees it gone and retries
  close(fd_);
  fd_ = -1;
}

}  // namespace rl
