#include "agents/training/team_trainee.hpp"

namespace rl {

MultiAgentVectorEnv multi_agent_vector_of(const MultiAgentEnvMaker& make, int count,
                                          AutoReset mode) {
  std::vector<std::unique_ptr<MultiAgentEnv>> envs;
  for (int e = 0; e < count; ++e) envs.push_back(make());
  return MultiAgentVectorEnv(std::move(envs), mode);
}

}  // namespace rl
