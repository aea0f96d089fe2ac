#include "agents/actor_critic/twin_q.hpp"

namespace rl {

TwinQImpl::TwinQImpl(int observation_size, int action_dims, const std::vector<int>& hidden,
                     bool twin) {
  q1_ = register_module("q1", Mlp(observation_size + action_dims, hidden, 1));
  if (twin) q2_ = register_module("q2", Mlp(observation_size + action_dims, hidden, 1));
}

std::pair<torch::Tensor, torch::Tensor> TwinQImpl::forward(const torch::Tensor& observations,
                                                           const torch::Tensor& actions) {
  const auto input = torch::cat({observations, actions}, /*dim=*/1);
  const auto first = q1_->forward(input).squeeze(1);
  return {first, twin() ? q2_->forward(input).squeeze(1) : first};
}

torch::Tensor TwinQImpl::min_q(const torch::Tensor& observations, const torch::Tensor& actions) {
  const auto [first, second] = forward(observations, actions);
  return twin() ? torch::min(first, second) : first;
}

torch::Tensor TwinQImpl::q1(const torch::Tensor& observations, const torch::Tensor& actions) {
  return q1_->forward(torch::cat({observations, actions}, /*dim=*/1)).squeeze(1);
}

}  // namespace rl
