#include "agents/multi_agent/mixers.hpp"

#include <stdexcept>

namespace rl {

namespace nn = torch::nn;

QmixMixerImpl::QmixMixerImpl(int num_agents, int state_size, int embed, int hypernet_hidden)
    : agents_(num_agents), embed_(embed) {
  const auto hypernetwork = [&](int outputs) {
    return nn::Sequential(nn::Linear(state_size, hypernet_hidden), nn::ReLU(),
                          nn::Linear(hypernet_hidden, outputs));
  };
  hyper_w1_ = register_module("hyper_w1", hypernetwork(embed * num_agents));
  hyper_w2_ = register_module("hyper_w2", hypernetwork(embed));
  hyper_b1_ = register_module("hyper_b1", nn::Linear(state_size, embed));
  value_ = register_module(
      "value", nn::Sequential(nn::Linear(state_size, embed), nn::ReLU(), nn::Linear(embed, 1)));
  // The mix starts at zero wherever the agents' values are zero: the state
  // terms (the hidden layer's bias and V(s)) start at zero. With their default
  // initialisation Q_tot starts near 1 on any state, far above the returns of
  // a sparse task, and bootstrapping (gamma 0.99) sheds such an offset only a
  // percent per target update, while it keeps growing by overestimation.
  torch::NoGradGuard no_grad;
  for (auto& parameter : hyper_b1_->parameters()) parameter.zero_();
  for (auto& parameter : value_[2]->parameters()) parameter.zero_();
}

torch::Tensor QmixMixerImpl::forward(const torch::Tensor& agent_values,
                                     const torch::Tensor& states) {
  const auto batch = agent_values.size(0);
  const auto w1 = torch::abs(hyper_w1_->forward(states)).view({batch, agents_, embed_});
  const auto b1 = hyper_b1_->forward(states).view({batch, 1, embed_});
  const auto hidden = torch::elu(torch::bmm(agent_values.view({batch, 1, agents_}), w1) + b1);
  const auto w2 = torch::abs(hyper_w2_->forward(states)).view({batch, embed_, 1});
  const auto v = value_->forward(states).view({batch, 1, 1});
  return (torch::bmm(hidden, w2) + v).view({batch, 1});
}

std::shared_ptr<MixerImpl> make_mixer(const std::string& name, int num_agents, int state_size,
                                      int embed, int hypernet_hidden) {
  if (name == "iql") return std::make_shared<IndependentMixerImpl>();
  if (name == "vdn") return std::make_shared<VdnMixerImpl>();
  if (name == "qmix") {
    return std::make_shared<QmixMixerImpl>(num_agents, state_size, embed, hypernet_hidden);
  }
  throw std::invalid_argument("mixer must be iql, vdn or qmix, got " + name);
}

}  // namespace rl
