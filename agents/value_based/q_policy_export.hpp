#pragma once
// A Q-network as a self-contained TorchScript policy: `policy.pt` holds copies of
// the weights and the whole predict() in TorchScript, so torch::jit::load in C++
// and torch.jit.load in Python run it unchanged:
//   forward(obs: Tensor[B, obs_size]) -> Tensor[B] (int64 greedy actions)
//   q_values(obs: Tensor[B, obs_size]) -> Tensor[B, num_actions]
// It is the greedy policy: a noisy network's means, and a distributional
// network's expected values (C51's softmax over the support, the mean of the
// quantiles).
// Observations of any dtype are converted to float32 inside; a single
// observation [obs_size] is treated as a batch of one.

#include <torch/script.h>

#include <filesystem>

#include "agents/value_based/q_network.hpp"

namespace rl {

torch::jit::Module export_q_policy(const QNetwork& network);

/// export_q_policy, saved atomically to `path`.
void save_q_policy(const QNetwork& network, const std::filesystem::path& path);

}  // namespace rl
