#pragma once
// A scratch folder per test program and process, under the system's temp
// folder. It is removed when the process ends if every test passed; after a
// failure (or with RL_KEEP_SCRATCH set) it is kept for a look, and its path
// printed.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>
#include <system_error>

namespace rl::testing {
namespace detail {

/// The scratch roots this process made, removed at its exit (and only by it:
/// a forked child that exits normally leaves its parent's alone).
class ScratchRoots {
 public:
  void add(const std::filesystem::path& root) { roots_.insert(root); }
  ~ScratchRoots() {
    if (::getpid() != owner_) return;
    const bool keep =
        std::getenv("RL_KEEP_SCRATCH") != nullptr || ::testing::UnitTest::GetInstance()->Failed();
    for (const auto& root : roots_) {
      if (keep) {
        std::fprintf(stderr, "scratch kept: %s\n", root.c_str());
        continue;
      }
      std::error_code ignored;
      std::filesystem::remove_all(root, ignored);
    }
  }

 private:
  pid_t owner_ = ::getpid();
  std::set<std::filesystem::path> roots_;
};

inline ScratchRoots& scratch_roots() {
  static ScratchRoots roots;
  return roots;
}

}  // namespace detail

/// <tmp>/rl_<program>_<pid>/<name>; the folder is created, the file is not.
inline std::filesystem::path scratch_path(const std::string& program, const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("rl_" + program + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  detail::scratch_roots().add(dir);
  return dir / name;
}

}  // namespace rl::testing
