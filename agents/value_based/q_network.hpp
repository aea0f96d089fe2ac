#pragma once
// The Q-network of the DQN family: an MLP from observations to each action's
// value, with the Rainbow components as options:
//   - a dueling head (Wang et al., "Dueling Network Architectures for Deep
//     Reinforcement Learning", ICML 2016): Q(s, a) = V(s) + A(s, a) - mean_a A(s, a);
//   - a distribution per action instead of one value: C51's categorical logits
//     or QR-DQN's quantiles (agents/value_based/distributional.hpp); with a
//     dueling head the streams combine per atom, before the softmax;
//   - noisy layers (agents/value_based/noisy_linear.hpp) in place of the
//     linear ones after the first (the feature layer, as the convolutions are
//     in Fortunato et al.'s Atari networks), noisy in training mode and their
//     means in eval mode.

#include <ATen/core/Generator.h>
#include <torch/torch.h>

#include <vector>

#include "agents/value_based/noisy_linear.hpp"

namespace rl {

/// What the network outputs per action.
enum class ValueDistribution {
  kExpected,     ///< one value, Q(s, a)
  kCategorical,  ///< C51: logits over `atoms` values from v_min to v_max
  kQuantile,     ///< QR-DQN: `atoms` quantiles
};

struct QNetworkOptions {
  int observation_size = 4;
  int num_actions = 2;
  std::vector<int> hidden = {64, 64};  ///< widths of the ReLU layers
  bool dueling = false;
  ValueDistribution distribution = ValueDistribution::kExpected;
  int atoms = 1;                   ///< outputs per action; 1 for kExpected
  double v_min = -10, v_max = 10;  ///< kCategorical's support
  double noisy_sigma = 0;          ///< the noisy layers' sigma0; 0 = plain linear layers
};

class QNetworkImpl : public torch::nn::Module {
 public:
  explicit QNetworkImpl(QNetworkOptions options);

  /// [B, observation_size] -> [B, num_actions]: each action's expected value.
  virtual torch::Tensor forward(torch::Tensor observations);
  /// [B, observation_size] -> [B, num_actions, atoms]: the categorical logits,
  /// the quantiles, or (kExpected) the Q-values with one atom. A subclass that
  /// overrides forward() for a distributional config overrides this too.
  virtual torch::Tensor outputs(torch::Tensor observations);
  /// outputs() -> each action's expected value, [B, num_actions].
  torch::Tensor expected_values(const torch::Tensor& outputs) const;
  /// Draws new noise in every noisy layer; nothing without them.
  void reset_noise(at::Generator& generator);

  const QNetworkOptions& options() const { return options_; }
  /// kCategorical's atom values, [atoms]; undefined otherwise.
  const torch::Tensor& support() const { return support_; }
  /// The layers' means in order, for export: hidden layers, then the head(s).
  std::vector<torch::nn::Linear> hidden_layers() const;
  torch::nn::Linear head() const { return head_->mean(); }  ///< Q (plain) or advantage (dueling)
  torch::nn::Linear value() const;                          ///< dueling only; null otherwise
  /// Every layer with its noise, hidden layers then head(s).
  std::vector<NoisyLinear> layers() const;

 private:
  QNetworkOptions options_;
  std::vector<NoisyLinear> hidden_;
  NoisyLinear head_{nullptr};
  NoisyLinear value_{nullptr};
  torch::Tensor support_;
};
TORCH_MODULE(QNetwork);

}  // namespace rl
