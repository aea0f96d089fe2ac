#pragma once
// An env checker in the spirit of Gymnasium's check_env: it plays an env through
// its interface and reports what breaks the contract.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "rl/env.hpp"

namespace rl {

struct CheckResult {
  enum class Status { kPass, kWarn, kFail };
  std::string name;
  Status status;
  std::string detail;
};

/// Runs every check on envs from `make_env` (it is called for each fresh env a check
/// needs). `seed` fixes the trajectories played.
std::vector<CheckResult> check_env(const std::function<std::unique_ptr<AnyEnv>()>& make_env,
                                   std::uint64_t seed = 0);

/// True if no check failed (warnings allowed).
bool all_passed(const std::vector<CheckResult>& results);

const char* to_string(CheckResult::Status status);

}  // namespace rl
