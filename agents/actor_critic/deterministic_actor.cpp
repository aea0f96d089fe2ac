#include "agents/actor_critic/deterministic_actor.hpp"

namespace rl {

DeterministicActorImpl::DeterministicActorImpl(int observation_size, int action_dims,
                                               const std::vector<int>& hidden)
    : action_dims_(action_dims) {
  network_ = register_module("network", Mlp(observation_size, hidden, action_dims));
}

torch::Tensor DeterministicActorImpl::forward(torch::Tensor observations) {
  return torch::tanh(network_->forward(observations));
}

}  // namespace rl
