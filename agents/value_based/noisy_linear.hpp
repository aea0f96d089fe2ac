#pragma once
// A linear layer with factorised Gaussian noise on its weights (Fortunato et
// al., "Noisy Networks for Exploration", ICLR 2018, section 3.2):
//
//   y = (mu_W + sigma_W * eps_W) x + mu_b + sigma_b * eps_b,
//   eps_W = f(eps_out) f(eps_in)^T,  eps_b = f(eps_out),  f(x) = sign(x) sqrt(|x|),
//
// with eps_in ~ N(0, I_p) and eps_out ~ N(0, I_q) given to set_noise(). The
// means start as torch::nn::Linear's weights do (uniform in +-1/sqrt(p), the
// paper's choice too), the sigmas at sigma0 / sqrt(p). The noise is used only
// in training mode; in eval mode (greedy actions, the exported policy) the
// layer is the linear map of its means. With sigma0 = 0 it has no noise
// parameters at all and is torch::nn::Linear.

#include <torch/torch.h>

namespace rl {

class NoisyLinearImpl : public torch::nn::Module {
 public:
  /// `in` -> `out` features; sigma0 = 0 makes an ordinary linear layer.
  NoisyLinearImpl(int in, int out, double sigma0);

  torch::Tensor forward(const torch::Tensor& x);
  /// Sets the noise from standard normals, [in + out] (eps_in first); nothing
  /// if not noisy. QNetwork::reset_noise draws all its layers' normals at once.
  void set_noise(const torch::Tensor& normals);
  /// in + out: the normals set_noise() takes; 0 if not noisy.
  std::int64_t noise_size() const;

  bool noisy() const { return weight_sigma_.defined(); }
  /// The means: the layer the greedy policy uses.
  const torch::nn::Linear& mean() const { return mean_; }
  const torch::Tensor& weight_sigma() const { return weight_sigma_; }
  const torch::Tensor& bias_sigma() const { return bias_sigma_; }
  /// The current noise, [out, in] and [out] (zeros before the first set_noise).
  const torch::Tensor& weight_epsilon() const { return weight_epsilon_; }
  const torch::Tensor& bias_epsilon() const { return bias_epsilon_; }

 private:
  torch::nn::Linear mean_;
  torch::Tensor weight_sigma_, bias_sigma_;
  torch::Tensor weight_epsilon_, bias_epsilon_;
};
TORCH_MODULE(NoisyLinear);

}  // namespace rl
