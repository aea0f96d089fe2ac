#include "agents/training/team_trainee.hpp"

namespace rl {

MultiAgentVectorEnv multi_agent_vector_of(const MultiAgentEnvMaker& make, int count,
                                          AutoReset mode) {
  std::vector<std::unique_ptr<MultiAgentEnv>> envs;
  for (int e = 0; e < count; ++e) envs.push_back(make());
  return MultiAgentVectorEnv(std::move(envs), mode);
}

TeamAct policy_file_actor(TorchScriptPolicy& policy, const TeamEvaluation& evaluation, Rng& rng,
                          torch::Tensor& memory) {
  return [&policy, evaluation, &rng, &memory](const MultiAgentEnv::Observations& observations,
                                              const MultiAgentEnv::ActionMasks& masks) {
    if (evaluation.deterministic_policy()) {
      return policy.act(observation_tensor(observations), mask_tensor(masks), memory);
    }
    return team_actions(policy.scores(observation_tensor(observations), memory), masks, evaluation,
                        rng);
  };
}

}  // namespace rl
