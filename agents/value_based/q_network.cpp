#include "agents/value_based/q_network.hpp"

#include <stdexcept>

namespace rl {

QNetworkImpl::QNetworkImpl(QNetworkOptions options) : options_(std::move(options)) {
  if (options_.observation_size <= 0 || options_.num_actions <= 0) {
    throw std::invalid_argument("QNetwork: observation size and action count must be positive");
  }
  int width = options_.observation_size;
  for (std::size_t i = 0; i < options_.hidden.size(); ++i) {
    if (options_.hidden[i] <= 0)
      throw std::invalid_argument("QNetwork: hidden widths must be positive");
    hidden_.push_back(register_module("hidden" + std::to_string(i),
                                      torch::nn::Linear(width, options_.hidden[i])));
    width = options_.hidden[i];
  }
  head_ = register_module("head", torch::nn::Linear(width, options_.num_actions));
  if (options_.dueling) value_ = register_module("value", torch::nn::Linear(width, 1));
}

torch::Tensor QNetworkImpl::forward(torch::Tensor x) {
  for (auto& layer : hidden_) x = torch::relu(layer->forward(x));
  if (!options_.dueling) return head_->forward(x);
  const auto advantage = head_->forward(x);
  return value_->forward(x) + advantage - advantage.mean(/*dim=*/1, /*keepdim=*/true);
}

}  // namespace rl
