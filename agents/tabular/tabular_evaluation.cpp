#include "agents/tabular/tabular_evaluation.hpp"

#include <stdexcept>

namespace rl {

TabularEvaluation evaluate_greedy(const TabularAgent& agent, DiscreteEnv& env, int episodes,
                                  std::uint64_t seed,
                                  const std::function<bool(int final_state)>& is_success) {
  if (episodes <= 0) throw std::invalid_argument("evaluate_greedy: episodes must be positive");
  Rng tie_rng(derive_seed(seed, "evaluation ties"));
  TabularEvaluation result;
  result.returns.reserve(static_cast<std::size_t>(episodes));
  result.lengths.reserve(static_cast<std::size_t>(episodes));
  for (int episode = 0; episode < episodes; ++episode) {
    int state = env.reset(seed + static_cast<std::uint64_t>(episode));
    double total = 0.0;
    int length = 0;
    while (true) {
      const auto step = env.step(agent.greedy(state, tie_rng));
      total += step.reward;
      ++length;
      state = step.observation;
      if (step.done()) {
        if (step.terminated && is_success(state)) ++result.successes;
        result.terminated.push_back(step.terminated ? 1 : 0);
        break;
      }
    }
    result.returns.push_back(total);
    result.lengths.push_back(length);
  }
  return result;
}

}  // namespace rl
