#pragma once
// The learning check the actor-critic tests share: train an agent on
// Pendulum-v1 in rounds of 2,000 steps and, after each, play its
// deterministic policy on 10 fresh episodes; the best such mean so far.
#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "envs/registry.hpp"
#include "rl/evaluation.hpp"
#include "rl/stats.hpp"

namespace rl::testing {

/// Trains `agent` (SAC or TD3) until its best check mean reaches `goal` or it
/// has used `budget` env steps; returns that best mean.
template <class Agent>
double best_swing_up(Agent& agent, std::uint64_t seed, std::int64_t budget, double goal) {
  auto env = make_vector_env<Eigen::VectorXf>("Pendulum-v1", {}, 1, AutoReset::kSameStep);
  auto check_envs = make_vector_env<Eigen::VectorXf>("Pendulum-v1", {}, 10, AutoReset::kNextStep);
  agent.begin(env, seed);
  double best = -INFINITY;
  while (agent.env_steps() < budget && best < goal) {
    for (int i = 0; i < 2000; ++i) agent.step(env);
    const auto evaluation = evaluate_batched<Eigen::VectorXf>(
        check_envs, 1000 + static_cast<std::uint64_t>(agent.env_steps()),
        [&](const VectorEnv<Eigen::VectorXf>::Observations& obs) {
          return agent.act_deterministic(
              torch::from_blob(const_cast<float*>(obs.data()), {obs.rows(), obs.cols()}));
        });
    best = std::max(best, mean_std(evaluation.returns).mean);
  }
  return best;
}

}  // namespace rl::testing
