#include "agents/policy_gradient/policy_gradient_agent.hpp"

#include <stdexcept>
#include <typeinfo>

#include "agents/torch_generator.hpp"
#include "rl/random.hpp"

namespace rl {

OptimizerKind parse_optimizer(const std::string& text) {
  if (text == "adam") return OptimizerKind::kAdam;
  if (text == "rmsprop") return OptimizerKind::kRmsprop;
  throw std::invalid_argument("optimizer must be adam or rmsprop, got '" + text + "'");
}

PolicyGradientAgent::PolicyGradientAgent(int observation_size, const Space& action_space,
                                         std::uint64_t seed, const std::string& name,
                                         OptimizerSettings optimizer)
    : observation_size_(observation_size),
      actions_(action_space),
      generator_(make_cpu_generator(derive_seed(seed, name))),
      init_generator_(make_cpu_generator(derive_seed(seed, name + "_network"))),
      optimizer_settings_(optimizer) {}

PolicyGradientAgent& PolicyGradientAgent::built() {
  if (optimizer_) return *this;  // the last thing built: a failed build is tried again
  with_generator(init_generator_, [&] { network_ = make_network(); });
  if (!network_) throw std::logic_error("make_network() returned an empty network");
  flat_.emplace(*network_);
  const std::vector<torch::Tensor> parameters{flat_->values()};
  const auto& o = optimizer_settings_;
  if (o.kind == OptimizerKind::kAdam) {
    optimizer_ = std::make_unique<torch::optim::Adam>(
        parameters, torch::optim::AdamOptions(o.learning_rate).eps(o.eps));
  } else {
    optimizer_ = std::make_unique<torch::optim::RMSprop>(
        parameters, torch::optim::RMSpropOptions(o.learning_rate).alpha(0.99).eps(o.eps));
  }
  on_built();
  return *this;
}

bool PolicyGradientAgent::network_is_builtin() const {
  return network_ && typeid(*network_.ptr()) == typeid(ActorCriticImpl);
}

void PolicyGradientAgent::set_learning_rate(double lr) {
  for (auto& group : optimizer_->param_groups()) {
    if (optimizer_settings_.kind == OptimizerKind::kAdam) {
      static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
    } else {
      static_cast<torch::optim::RMSpropOptions&>(group.options()).lr(lr);
    }
  }
}

torch::Tensor PolicyGradientAgent::act_deterministic(const torch::Tensor& observations) {
  return built().network_->deterministic(observations);
}

void PolicyGradientAgent::export_policy(const std::filesystem::path& path,
                                        const PolicyExportOptions& options) {
  built();
  if (!network_is_builtin()) {
    throw std::logic_error(
        "export_policy: make_network() returned a class derived from ActorCriticImpl, which "
        "the built-in export cannot write out; override export_policy() for it");
  }
  save_actor_critic_policy(network_, path, options);
}

}  // namespace rl
