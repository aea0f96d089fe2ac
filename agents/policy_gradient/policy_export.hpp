#pragma once
// An actor-critic's policy as a self-contained TorchScript module: `policy.pt`
// holds copies of the actor's weights and the whole deterministic predict(), so
// torch::jit::load in C++ and torch.jit.load in Python run it unchanged:
//   discrete:   forward(obs: Tensor[B, obs_size]) -> Tensor[B] (int64, argmax)
//   continuous: forward(obs: Tensor[B, obs_size]) -> Tensor[B, dims] (the
//               Gaussian's mean, clipped to the action Box)
//   both:       value(obs) -> Tensor[B], the critic's estimate
// Observations of any dtype are converted to float32 inside; a single
// observation [obs_size] is treated as a batch of one. A policy trained on
// normalised observations (rl/normalize.hpp) carries the statistics and
// normalises raw observations itself: (obs - mean) / sqrt(variance + 1e-8).

#include <torch/script.h>

#include <Eigen/Core>
#include <filesystem>

#include "agents/policy_gradient/actor_critic.hpp"

namespace rl {

struct PolicyExportOptions {
  Eigen::VectorXf action_low, action_high;  ///< bound continuous actions (unused for discrete)
  /// Observation statistics the network was trained with; empty: raw observations.
  Eigen::VectorXf observation_mean, observation_variance;
};

torch::jit::Module export_actor_critic_policy(const ActorCritic& network,
                                              const PolicyExportOptions& options = {});

/// export_actor_critic_policy, saved atomically to `path`.
void save_actor_critic_policy(const ActorCritic& network, const std::filesystem::path& path,
                              const PolicyExportOptions& options = {});

}  // namespace rl
