#pragma once
// Two Q-networks over (observation, action), trained on one target that takes
// the smaller of their estimates (clipped double Q-learning: Fujimoto et al.,
// "Addressing Function Approximation Error in Actor-Critic Methods", ICML
// 2018), as SAC and TD3 do. Each is an MLP from [obs, action] to one value.
// Built with twin = false it holds one network whose estimate stands for
// both (DDPG): the smaller of the two is that one, and a loss summed over
// both counts it twice.

#include <torch/torch.h>

#include <utility>
#include <vector>

#include "agents/actor_critic/mlp.hpp"

namespace rl {

class TwinQImpl : public torch::nn::Module {
 public:
  TwinQImpl(int observation_size, int action_dims, const std::vector<int>& hidden,
            bool twin = true);

  /// Both estimates, [B] each, for observations [B, obs] and actions [B, dims].
  virtual std::pair<torch::Tensor, torch::Tensor> forward(const torch::Tensor& observations,
                                                          const torch::Tensor& actions);
  /// The smaller of the two, [B].
  torch::Tensor min_q(const torch::Tensor& observations, const torch::Tensor& actions);
  /// The first alone, [B] (TD3's actor follows it).
  torch::Tensor q1(const torch::Tensor& observations, const torch::Tensor& actions);
  bool twin() const { return !q2_.is_empty(); }
  /// The two networks (for closed-form gradients); second() is empty unless twin().
  Mlp first() const { return q1_; }
  Mlp second() const { return q2_; }

 private:
  Mlp q1_{nullptr}, q2_{nullptr};
};
TORCH_MODULE(TwinQ);

}  // namespace rl
