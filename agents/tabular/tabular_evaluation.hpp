#pragma once
// Greedy evaluation of a tabular agent: many episodes, no exploration, no learning.

#include <cstdint>
#include <functional>
#include <vector>

#include "agents/tabular/tabular_agent.hpp"
#include "rl/evaluation.hpp"

namespace rl {

struct TabularEvaluation : Evaluation {
  int successes = 0;  ///< episodes that ended in a state `is_success` accepts
  double success_rate() const {
    return returns.empty() ? 0.0
                           : static_cast<double>(successes) / static_cast<double>(returns.size());
  }
};

/// Plays `episodes` greedy episodes; episode i resets the env with seed + i, and
/// ties are broken with a generator seeded from `seed`, so the result depends only
/// on the Q-table and the seed.
TabularEvaluation evaluate_greedy(const TabularAgent& agent, DiscreteEnv& env, int episodes,
                                  std::uint64_t seed,
                                  const std::function<bool(int final_state)>& is_success);

}  // namespace rl
