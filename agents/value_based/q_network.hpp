#pragma once
// The Q-network of the DQN family: an MLP from observations to one value per
// action, with an optional dueling head (Wang et al., "Dueling Network
// Architectures for Deep Reinforcement Learning", ICML 2016):
// Q(s, a) = V(s) + A(s, a) - mean_a A(s, a).

#include <torch/torch.h>

#include <string>
#include <vector>

namespace rl {

struct QNetworkOptions {
  int observation_size = 4;
  int num_actions = 2;
  std::vector<int> hidden = {64, 64};  ///< widths of the ReLU layers
  bool dueling = false;
};

class QNetworkImpl : public torch::nn::Module {
 public:
  explicit QNetworkImpl(QNetworkOptions options);

  /// [B, observation_size] -> [B, num_actions]
  virtual torch::Tensor forward(torch::Tensor observations);

  const QNetworkOptions& options() const { return options_; }
  /// The layers in order, for export: hidden layers, then the head(s).
  std::vector<torch::nn::Linear> hidden_layers() const { return hidden_; }
  torch::nn::Linear head() const { return head_; }    ///< Q (plain) or advantage (dueling)
  torch::nn::Linear value() const { return value_; }  ///< dueling only; null otherwise

 private:
  QNetworkOptions options_;
  std::vector<torch::nn::Linear> hidden_;
  torch::nn::Linear head_{nullptr};
  torch::nn::Linear value_{nullptr};
};
TORCH_MODULE(QNetwork);

}  // namespace rl
