#pragma once
// Evaluating a policy on an env for a number of episodes: the returns and lengths.
// evaluate() plays them one after another, evaluate_batched() side by side.

#include <cstdint>
#include <functional>
#include <vector>

#include "rl/env.hpp"
#include "rl/vector_env.hpp"

namespace rl {

struct Evaluation {
  std::vector<double> returns;
  std::vector<int> lengths;
  std::vector<std::uint8_t> terminated;  ///< 1: ended by the env (not by the time limit)
};

/// Plays `episodes` episodes; episode i resets with `seed + i`. `act` maps one
/// observation to an action.
template <class Obs, class Act>
Evaluation evaluate(Env<Obs, Act>& env, int episodes, std::uint64_t seed,
                    const std::function<Act(const Obs&)>& act) {
  Evaluation result;
  Obs observation = env.blank_observation();
  for (int e = 0; e < episodes; ++e) {
    env.reset(seed + static_cast<std::uint64_t>(e), observation);
    double total = 0.0;
    int length = 0;
    while (true) {
      const StepStatus status = env.step(act(observation), observation);
      total += status.reward;
      ++length;
      if (status.done()) {
        result.terminated.push_back(status.terminated);
        break;
      }
    }
    result.returns.push_back(total);
    result.lengths.push_back(length);
  }
  return result;
}

/// Plays one episode in each env of `env` at once, env i reset with `seed + i`,
/// so that a batched policy does one forward pass per step for all of them.
/// `act` maps the [num_envs, obs] observations to one action per env; envs whose
/// episode has ended keep stepping (their results are not counted) until the
/// last one ends. Either autoreset mode works: rewards and done flags are read
/// on the step an episode ends.
template <class Act>
Evaluation evaluate_batched(
    VectorEnv<Act>& env, std::uint64_t seed,
    const std::function<std::vector<Act>(const typename VectorEnv<Act>::Observations&)>& act) {
  const int n = env.num_envs();
  Evaluation result;
  result.returns.assign(static_cast<std::size_t>(n), 0.0);
  result.lengths.assign(static_cast<std::size_t>(n), 0);
  result.terminated.assign(static_cast<std::size_t>(n), 0);
  std::vector<std::uint8_t> running(static_cast<std::size_t>(n), 1);
  int still_running = n;
  env.reset(seed);
  while (still_running > 0) {
    env.step(act(env.observations()));
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (!running[k]) continue;
      result.returns[k] += env.rewards()[i];
      result.lengths[k] += 1;
      if (env.done(i)) {
        result.terminated[k] = env.terminated(i);
        running[k] = 0;
        --still_running;
      }
    }
  }
  return result;
}

}  // namespace rl
