#pragma once
// A scratch folder per test program and process, under the system's temp folder.

#include <unistd.h>

#include <filesystem>
#include <string>

namespace rl::testing {

/// <tmp>/rl_<program>_<pid>/<name>; the folder is created, the file is not.
inline std::filesystem::path scratch_path(const std::string& program, const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("rl_" + program + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

}  // namespace rl::testing
