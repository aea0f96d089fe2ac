#include "agents/actor_critic/twin_q.hpp"

namespace rl {

TwinQImpl::TwinQImpl(int observation_size, int action_dims, const std::vector<int>& hidden) {
  q1_ = register_module("q1", Mlp(observation_size + action_dims, hidden, 1));
  q2_ = register_module("q2", Mlp(observation_size + action_dims, hidden, 1));
}

std::pair<torch::Tensor, torch::Tensor> TwinQImpl::forward(const torch::Tensor& observations,
                                                           const torch::Tensor& actions) {
  const auto input = torch::cat({observations, actions}, /*dim=*/1);
  return {q1_->forward(input).squeeze(1), q2_->forward(input).squeeze(1)};
}

torch::Tensor TwinQImpl::min_q(const torch::Tensor& observations, const torch::Tensor& actions) {
  const auto [q1, q2] = forward(observations, actions);
  return torch::min(q1, q2);
}

}  // namespace rl
