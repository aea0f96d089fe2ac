#include "rl/multi_agent_evaluation.hpp"

namespace rl {

Evaluation evaluate_team_batched(MultiAgentVectorEnv& envs, std::uint64_t seed, const TeamAct& act,
                                 const TeamWatch& watch) {
  const auto n = static_cast<std::size_t>(envs.num_envs());
  Evaluation result;
  result.returns.assign(n, 0.0);
  result.lengths.assign(n, 0);
  result.terminated.assign(n, 0);
  std::vector<std::uint8_t> running(n, 1);
  std::size_t still_running = n;
  envs.reset(seed);
  if (watch) watch(envs);
  while (still_running > 0) {
    envs.step(act(envs.observations(), envs.action_masks()));
    if (watch) watch(envs);
    for (std::size_t k = 0; k < n; ++k) {
      if (!running[k]) continue;
      const int e = static_cast<int>(k);
      result.returns[k] += envs.rewards().row(e).sum();
      result.lengths[k] += 1;
      if (envs.done(e)) {
        result.terminated[k] = envs.terminated(e);
        running[k] = 0;
        --still_running;
      }
    }
  }
  return result;
}

}  // namespace rl
