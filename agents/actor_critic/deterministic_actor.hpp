#pragma once
// TD3's and DDPG's actor: an MLP from observations to one action in
// [-1, 1]^dims through tanh, rescaled to the env's Box by the agent.

#include <torch/torch.h>

#include <vector>

#include "agents/actor_critic/mlp.hpp"

namespace rl {

class DeterministicActorImpl : public torch::nn::Module {
 public:
  DeterministicActorImpl(int observation_size, int action_dims, const std::vector<int>& hidden);

  /// [B, obs] -> [B, dims] in [-1, 1].
  virtual torch::Tensor forward(torch::Tensor observations);

  int action_dims() const { return action_dims_; }
  /// The MLP before the tanh (for export).
  Mlp network() const { return network_; }

 private:
  int action_dims_;
  Mlp network_{nullptr};
};
TORCH_MODULE(DeterministicActor);

}  // namespace rl
