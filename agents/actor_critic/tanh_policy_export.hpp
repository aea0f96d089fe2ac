#pragma once
// A deterministic continuous policy as a self-contained TorchScript module:
// `policy.pt` holds copies of the actor's weights and the whole computation,
// so torch::jit::load in C++ and torch.jit.load in Python run it unchanged:
//   forward(obs: Tensor[B, obs_size]) -> Tensor[B, dims], the action in the
//   env's units: low + (tanh(y) + 1) / 2 * (high - low), where y is the first
//   dims outputs of the actor's MLP (SAC's Gaussian mean, TD3's action).
// Observations of any dtype are converted to float32; a single observation
// [obs_size] is treated as a batch of one.

#include <torch/script.h>

#include <filesystem>

#include "agents/actor_critic/mlp.hpp"
#include "rl/spaces.hpp"

namespace rl {

torch::jit::Module export_tanh_policy(const Mlp& network, const Box& actions);

/// export_tanh_policy, saved atomically to `path`.
void save_tanh_policy(const Mlp& network, const Box& actions, const std::filesystem::path& path);

}  // namespace rl
