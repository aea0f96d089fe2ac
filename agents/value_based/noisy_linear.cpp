#include "agents/value_based/noisy_linear.hpp"

#include <cmath>
#include <stdexcept>

namespace rl {

NoisyLinearImpl::NoisyLinearImpl(int in, int out, double sigma0)
    : mean_(register_module("mean", torch::nn::Linear(in, out))) {
  if (!(sigma0 >= 0)) throw std::invalid_argument("NoisyLinear: sigma0 must be >= 0");
  if (sigma0 == 0) return;
  const double sigma = sigma0 / std::sqrt(static_cast<double>(in));
  weight_sigma_ = register_parameter("weight_sigma", torch::full({out, in}, sigma));
  bias_sigma_ = register_parameter("bias_sigma", torch::full({out}, sigma));
  weight_epsilon_ = register_buffer("weight_epsilon", torch::zeros({out, in}));
  bias_epsilon_ = register_buffer("bias_epsilon", torch::zeros({out}));
}

torch::Tensor NoisyLinearImpl::forward(const torch::Tensor& x) {
  if (!noisy() || !is_training()) return mean_->forward(x);
  return torch::linear(x, torch::addcmul(mean_->weight, weight_sigma_, weight_epsilon_),
                       torch::addcmul(mean_->bias, bias_sigma_, bias_epsilon_));
}

std::int64_t NoisyLinearImpl::noise_size() const {
  return noisy() ? weight_epsilon_.size(0) + weight_epsilon_.size(1) : 0;
}

void NoisyLinearImpl::set_noise(const torch::Tensor& normals) {
  if (!noisy()) return;
  if (normals.numel() != noise_size()) {
    throw std::invalid_argument("NoisyLinear::set_noise: needs in + out normals");
  }
  torch::NoGradGuard no_grad;
  const auto f = normals.sign() * normals.abs().sqrt();  // f(x) = sign(x) sqrt(|x|)
  const auto in = weight_epsilon_.size(1);
  const auto eps_in = f.narrow(0, 0, in);
  const auto eps_out = f.narrow(0, in, weight_epsilon_.size(0));
  at::outer_out(weight_epsilon_, eps_out, eps_in);
  bias_epsilon_.copy_(eps_out);
}

}  // namespace rl
