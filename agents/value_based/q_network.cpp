#include "agents/value_based/q_network.hpp"

#include <stdexcept>

#include "agents/value_based/distributional.hpp"

namespace rl {

QNetworkImpl::QNetworkImpl(QNetworkOptions options) : options_(std::move(options)) {
  if (options_.observation_size <= 0 || options_.num_actions <= 0) {
    throw std::invalid_argument("QNetwork: observation size and action count must be positive");
  }
  if (options_.atoms < 1 ||
      (options_.distribution == ValueDistribution::kExpected && options_.atoms != 1)) {
    throw std::invalid_argument("QNetwork: atoms must be 1 for expected values, >= 1 otherwise");
  }
  const double sigma = options_.noisy_sigma;
  int width = options_.observation_size;
  for (std::size_t i = 0; i < options_.hidden.size(); ++i) {
    if (options_.hidden[i] <= 0)
      throw std::invalid_argument("QNetwork: hidden widths must be positive");
    // The first layer stays plain: it is the feature layer, as the
    // convolutions are in the noisy Atari networks.
    hidden_.push_back(
        register_module("hidden" + std::to_string(i),
                        NoisyLinear(width, options_.hidden[i], i == 0 ? 0.0 : sigma)));
    width = options_.hidden[i];
  }
  const int atoms = options_.atoms;
  head_ = register_module("head", NoisyLinear(width, options_.num_actions * atoms, sigma));
  if (options_.dueling) value_ = register_module("value", NoisyLinear(width, atoms, sigma));
  if (options_.distribution == ValueDistribution::kCategorical) {
    support_ =
        register_buffer("support", categorical_support(atoms, options_.v_min, options_.v_max));
  }
}

torch::Tensor QNetworkImpl::forward(torch::Tensor x) {
  if (options_.distribution != ValueDistribution::kExpected) return expected_values(outputs(x));
  for (auto& layer : hidden_) x = torch::relu(layer->forward(x));
  if (!options_.dueling) return head_->forward(x);
  const auto advantage = head_->forward(x);
  return value_->forward(x) + advantage - advantage.mean(/*dim=*/1, /*keepdim=*/true);
}

torch::Tensor QNetworkImpl::outputs(torch::Tensor x) {
  if (options_.distribution == ValueDistribution::kExpected) return forward(x).unsqueeze(2);
  for (auto& layer : hidden_) x = torch::relu(layer->forward(x));
  const auto advantage = head_->forward(x).view({-1, options_.num_actions, options_.atoms});
  if (!options_.dueling) return advantage;
  return value_->forward(x).unsqueeze(1) + advantage - advantage.mean(1, /*keepdim=*/true);
}

torch::Tensor QNetworkImpl::expected_values(const torch::Tensor& outputs) const {
  switch (options_.distribution) {
    case ValueDistribution::kCategorical:
      return categorical_mean(outputs, support_);
    case ValueDistribution::kQuantile:
      return outputs.mean(2);
    case ValueDistribution::kExpected:
      break;
  }
  return outputs.squeeze(2);
}

void QNetworkImpl::reset_noise(at::Generator& generator) {
  if (options_.noisy_sigma == 0) return;
  auto all = layers();
  std::int64_t total = 0;
  for (const auto& layer : all) total += layer->noise_size();
  // One draw for every layer: small networks are bound by per-operation cost.
  const auto normals = torch::randn({total}, generator);
  std::int64_t offset = 0;
  for (auto& layer : all) {
    layer->set_noise(normals.narrow(0, offset, layer->noise_size()));
    offset += layer->noise_size();
  }
}

std::vector<torch::nn::Linear> QNetworkImpl::hidden_layers() const {
  std::vector<torch::nn::Linear> means;
  for (const auto& layer : hidden_) means.push_back(layer->mean());
  return means;
}

torch::nn::Linear QNetworkImpl::value() const {
  return value_ ? value_->mean() : torch::nn::Linear(nullptr);
}

std::vector<NoisyLinear> QNetworkImpl::layers() const {
  std::vector<NoisyLinear> all = hidden_;
  all.push_back(head_);
  if (value_) all.push_back(value_);
  return all;
}

}  // namespace rl
