#pragma once
// Internal to envs/: how each env family adds its IDs to the registry. One
// register_* function per family, called once by registry.cpp; explicit calls
// rather than static initialisers, which a static library's linker may drop.

#include <memory>
#include <vector>

#include "envs/registry.hpp"
#include "rl/wrappers.hpp"

namespace rl {

/// The TimeLimit factory for envs with discrete observations and actions.
inline std::unique_ptr<AnyEnv> limit_discrete(std::unique_ptr<AnyEnv> env, int steps) {
  std::unique_ptr<DiscreteEnv> typed(static_cast<DiscreteEnv*>(env.release()));
  return std::make_unique<TimeLimit<int, int>>(std::move(typed), steps);
}

void register_frozen_lake(std::vector<EnvSpec>& specs);

}  // namespace rl
