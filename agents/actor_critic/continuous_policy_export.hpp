#pragma once
// A deterministic continuous policy as a self-contained TorchScript module:
// `policy.pt` holds copies of the actor's weights and the whole computation,
// so torch::jit::load in C++ and torch.jit.load in Python run it unchanged:
//   forward(obs: Tensor[B, obs_size]) -> Tensor[B, dims], the action in the
//   env's units: low + (tanh(mean) + 1) / 2 * (high - low)
// Observations of any dtype are converted to float32; a single observation
// [obs_size] is treated as a batch of one.

#include <torch/script.h>

#include <Eigen/Core>
#include <filesystem>

#include "agents/actor_critic/squashed_gaussian_actor.hpp"

namespace rl {

/// SAC's actor: the mean of its Gaussian, squashed and rescaled to [low, high].
torch::jit::Module export_squashed_policy(const SquashedGaussianActor& actor,
                                          const Eigen::VectorXf& low, const Eigen::VectorXf& high);

/// export_squashed_policy, saved atomically to `path`.
void save_squashed_policy(const SquashedGaussianActor& actor, const Eigen::VectorXf& low,
                          const Eigen::VectorXf& high, const std::filesystem::path& path);

}  // namespace rl
