#include "agents/actor_critic/squashed_gaussian_actor.hpp"

#include <cmath>
#include <stdexcept>

namespace rl {

torch::Tensor squashed_gaussian_log_prob(const torch::Tensor& u, const torch::Tensor& mean,
                                         const torch::Tensor& log_std) {
  const double log_sqrt_2pi = 0.5 * std::log(2.0 * M_PI);
  const auto z = (u - mean) * torch::exp(-log_std);
  const auto gaussian = -0.5 * z * z - log_std - log_sqrt_2pi;
  const auto log_det = 2.0 * (std::log(2.0) - u - torch::nn::functional::softplus(-2.0 * u));
  return (gaussian - log_det).sum(/*dim=*/1);
}

SquashedGaussianActorImpl::SquashedGaussianActorImpl(int observation_size, int action_dims,
                                                     const std::vector<int>& hidden)
    : action_dims_(action_dims) {
  if (action_dims <= 0) throw std::invalid_argument("SquashedGaussianActor: no action dims");
  network_ = register_module("network", Mlp(observation_size, hidden, 2 * action_dims));
}

std::pair<torch::Tensor, torch::Tensor> SquashedGaussianActorImpl::forward(
    torch::Tensor observations) {
  const auto output = network_->forward(observations);
  return {output.narrow(1, 0, action_dims_),
          output.narrow(1, action_dims_, action_dims_).clamp(kLogStdMin, kLogStdMax)};
}

SquashedSample SquashedGaussianActorImpl::sample(const torch::Tensor& observations,
                                                 at::Generator& generator) {
  const auto [mean, log_std] = forward(observations);
  const auto noise = at::randn(mean.sizes(), generator, mean.options());
  const auto u = mean + torch::exp(log_std) * noise;
  return {torch::tanh(u), squashed_gaussian_log_prob(u, mean, log_std)};
}

torch::Tensor SquashedGaussianActorImpl::deterministic(const torch::Tensor& observations) {
  return torch::tanh(forward(observations).first);
}

}  // namespace rl
