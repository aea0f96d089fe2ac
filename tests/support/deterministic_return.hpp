#pragma once
// The mean return of a policy-gradient agent's deterministic policy (argmax, or
// the Gaussian mean clipped to the action Box) over fresh evaluation episodes.
#include <Eigen/Core>
#include <string>
#include <variant>

#include "agents/policy_gradient/actor_critic.hpp"
#include "envs/registry.hpp"
#include "rl/evaluation.hpp"
#include "rl/stats.hpp"

namespace rl::testing {

template <class Act, class Agent>
double deterministic_mean_return(Agent& agent, const std::string& id, const Kwargs& kwargs,
                                 int episodes, std::uint64_t seed = 1000) {
  auto env = make_env<Eigen::VectorXf, Act>(id, kwargs);
  Eigen::VectorXf low, high;
  if (const auto* box = std::get_if<Box>(&env->action_space())) low = box->low, high = box->high;
  const auto result =
      evaluate<Eigen::VectorXf, Act>(*env, episodes, seed, [&](const Eigen::VectorXf& obs) {
        const auto input = torch::from_blob(const_cast<float*>(obs.data()), {1, obs.size()});
        return to_env_actions<Act>(agent.act_deterministic(input), low, high)[0];
      });
  return mean_std(result.returns).mean;
}

}  // namespace rl::testing
