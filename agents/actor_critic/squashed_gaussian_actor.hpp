#pragma once
// SAC's actor (Haarnoja et al., "Soft Actor-Critic Algorithms and
// Applications", 2018, appendix C): an MLP from observations to the mean and
// log std of a Gaussian over u, and actions a = tanh(u) in [-1, 1]^dims,
// rescaled to the env's Box by the agent. The log std is clamped to
// [-20, 2], as Stable-Baselines3 does.

#include <ATen/core/Generator.h>
#include <torch/torch.h>

#include <utility>
#include <vector>

#include "agents/actor_critic/mlp.hpp"

namespace rl {

/// log pi(a) for a = tanh(u), u ~ N(mean, exp(log_std)^2), summed over the
/// action's dimensions: the Gaussian's log density at u minus
/// sum log(1 - tanh(u)^2) (the change of variables), the latter written as
/// 2 (log 2 - u - softplus(-2u)), which stays finite where tanh(u) rounds to
/// +-1. [B, dims] -> [B].
torch::Tensor squashed_gaussian_log_prob(const torch::Tensor& u, const torch::Tensor& mean,
                                         const torch::Tensor& log_std);

struct SquashedSample {
  torch::Tensor action;    ///< [B, dims] in [-1, 1]
  torch::Tensor log_prob;  ///< [B]
};

class SquashedGaussianActorImpl : public torch::nn::Module {
 public:
  static constexpr double kLogStdMin = -20.0;
  static constexpr double kLogStdMax = 2.0;

  SquashedGaussianActorImpl(int observation_size, int action_dims, const std::vector<int>& hidden);

  /// The Gaussian over u: mean and clamped log std, each [B, dims].
  virtual std::pair<torch::Tensor, torch::Tensor> forward(torch::Tensor observations);
  /// A reparameterised sample (gradients flow through the action) and its log-probability.
  SquashedSample sample(const torch::Tensor& observations, at::Generator& generator);
  /// The deterministic action, tanh(mean).
  torch::Tensor deterministic(const torch::Tensor& observations);

  int action_dims() const { return action_dims_; }
  /// The MLP whose output is [mean, log std] (for export).
  Mlp network() const { return network_; }

 private:
  int action_dims_;
  Mlp network_{nullptr};
};
TORCH_MODULE(SquashedGaussianActor);

}  // namespace rl
