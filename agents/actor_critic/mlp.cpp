#include "agents/actor_critic/mlp.hpp"

#include <stdexcept>

namespace rl {

MlpImpl::MlpImpl(int inputs, const std::vector<int>& hidden, int outputs) {
  if (inputs <= 0 || outputs <= 0) throw std::invalid_argument("Mlp: sizes must be positive");
  int width = inputs;
  for (const int next : hidden) {
    if (next <= 0) throw std::invalid_argument("Mlp: hidden widths must be positive");
    layers_.push_back(
        register_module("layer" + std::to_string(layers_.size()), torch::nn::Linear(width, next)));
    width = next;
  }
  layers_.push_back(
      register_module("layer" + std::to_string(layers_.size()), torch::nn::Linear(width, outputs)));
}

torch::Tensor MlpImpl::features(torch::Tensor x) {
  for (std::size_t i = 0; i + 1 < layers_.size(); ++i) x = torch::relu(layers_[i]->forward(x));
  return x;
}

torch::Tensor MlpImpl::forward(torch::Tensor x) { return layers_.back()->forward(features(x)); }

}  // namespace rl
