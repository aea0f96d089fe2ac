#pragma once
// The env checker for multi-agent envs (rl/multi_agent_env.hpp), as
// check_env() is for single-agent ones: it plays envs through the interface
// and reports what breaks the contract.

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "rl/env_checker.hpp"
#include "rl/multi_agent_env.hpp"

namespace rl {

/// Runs every check on envs from `make_env` (called for each fresh env a
/// check needs); `seed` fixes the trajectories played.
std::vector<CheckResult> check_multi_agent_env(
    const std::function<std::unique_ptr<MultiAgentEnv>()>& make_env, std::uint64_t seed = 0);

}  // namespace rl
