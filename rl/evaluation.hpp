#pragma once
// Evaluating a policy on an env for a number of episodes: the returns and lengths.

#include <cstdint>
#include <functional>
#include <vector>

#include "rl/env.hpp"

namespace rl {

struct Evaluation {
  std::vector<double> returns;
  std::vector<int> lengths;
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
      if (status.done()) break;
    }
    result.returns.push_back(total);
    result.lengths.push_back(length);
  }
  return result;
}

}  // namespace rl
