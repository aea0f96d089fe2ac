#pragma once
// Internal to envs/: how each env family adds its IDs to the registry. One
// register_* function per family, called once by registry.cpp; explicit calls
// rather than static initialisers, which a static library's linker may drop.

#include <memory>
#include <vector>

#include "envs/registry.hpp"
#include "rl/wrappers.hpp"

namespace rl {

/// The TimeLimit factory for envs of the given types.
template <class Obs, class Act>
std::unique_ptr<AnyEnv> limit_env(std::unique_ptr<AnyEnv> env, int steps) {
  std::unique_ptr<Env<Obs, Act>> typed(static_cast<Env<Obs, Act>*>(env.release()));
  return std::make_unique<TimeLimit<Obs, Act>>(std::move(typed), steps);
}

void register_frozen_lake(std::vector<EnvSpec>& specs);
void register_cart_pole(std::vector<EnvSpec>& specs);
void register_lunar_lander(std::vector<EnvSpec>& specs);
void register_mountain_car(std::vector<EnvSpec>& specs);
void register_finance(std::vector<EnvSpec>& specs);
void register_pendulum(std::vector<EnvSpec>& specs);
void register_acrobot(std::vector<EnvSpec>& specs);
void register_multi_agent(std::vector<MultiAgentEnvSpec>& specs);

}  // namespace rl
