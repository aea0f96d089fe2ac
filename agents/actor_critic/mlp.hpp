#pragma once
// A plain multilayer perceptron: ReLU hidden layers, a linear output. The
// building block of the actor-critic agents' networks (agents/actor_critic/).

#include <torch/torch.h>

#include <vector>

namespace rl {

class MlpImpl : public torch::nn::Module {
 public:
  /// `inputs` -> hidden widths (ReLU) -> `outputs` (linear); throws
  /// std::invalid_argument on a size that is not positive.
  MlpImpl(int inputs, const std::vector<int>& hidden, int outputs);

  /// [B, inputs] -> [B, outputs]
  torch::Tensor forward(torch::Tensor x);
  /// The hidden layers' output, [B, last hidden width] (the input if there are none).
  torch::Tensor features(torch::Tensor x);

  /// Every layer in order, the output layer last (for export).
  const std::vector<torch::nn::Linear>& layers() const { return layers_; }

 private:
  std::vector<torch::nn::Linear> layers_;
};
TORCH_MODULE(Mlp);

}  // namespace rl
