#include "agents/policy_gradient/actor_critic.hpp"

#include <cmath>
#include <stdexcept>

namespace rl {
namespace {

std::vector<torch::nn::Linear> make_mlp(torch::nn::Module& owner, const std::string& name,
                                        int inputs, const std::vector<int>& hidden, int outputs,
                                        double head_gain, bool orthogonal) {
  std::vector<torch::nn::Linear> layers;
  int width = inputs;
  auto add = [&](int out, double gain) {
    auto layer =
        owner.register_module(name + std::to_string(layers.size()), torch::nn::Linear(width, out));
    if (orthogonal) {
      torch::NoGradGuard no_grad;
      torch::nn::init::orthogonal_(layer->weight, gain);
      layer->bias.zero_();
    }
    layers.push_back(layer);
    width = out;
  };
  for (int h : hidden) {
    if (h <= 0) throw std::invalid_argument("ActorCritic: hidden widths must be positive");
    add(h, std::sqrt(2.0));
  }
  add(outputs, head_gain);
  return layers;
}

constexpr double kLogSqrtTwoPi = 0.91893853320467274178;  // log(sqrt(2 pi))

}  // namespace

ActorCriticImpl::ActorCriticImpl(ActorCriticOptions options) : options_(std::move(options)) {
  if (options_.observation_size <= 0 || options_.num_actions <= 0) {
    throw std::invalid_argument("ActorCritic: observation size and action count must be positive");
  }
  if (options_.activation != "tanh" && options_.activation != "relu") {
    throw std::invalid_argument("ActorCritic: activation '" + options_.activation +
                                "' is not one of tanh, relu");
  }
  actor_ = make_mlp(*this, "actor", options_.observation_size, options_.hidden,
                    options_.num_actions, 0.01, options_.orthogonal_init);
  critic_ = make_mlp(*this, "critic", options_.observation_size, options_.hidden, 1, 1.0,
                     options_.orthogonal_init);
  if (options_.continuous) {
    log_std_ = register_parameter(
        "log_std", torch::full({options_.num_actions}, options_.log_std_init, torch::kFloat32));
  }
}

torch::Tensor ActorCriticImpl::run(const std::vector<torch::nn::Linear>& layers,
                                   torch::Tensor x) const {
  const bool tanh = options_.activation == "tanh";
  for (std::size_t i = 0; i + 1 < layers.size(); ++i) {
    x = torch::linear(x, layers[i]->weight, layers[i]->bias);
    x = tanh ? torch::tanh(x) : torch::relu(x);
  }
  return torch::linear(x, layers.back()->weight, layers.back()->bias);
}

torch::Tensor ActorCriticImpl::value(const torch::Tensor& observations) {
  return run(critic_, observations).squeeze(1);
}

torch::Tensor ActorCriticImpl::policy_output(const torch::Tensor& observations) {
  return run(actor_, observations);
}

torch::Tensor ActorCriticImpl::log_prob_of(const torch::Tensor& output,
                                           const torch::Tensor& actions) const {
  if (!options_.continuous) {
    return torch::log_softmax(output, 1).gather(1, actions.view({-1, 1})).squeeze(1);
  }
  const auto z = (actions - output) * torch::exp(-log_std_);
  return (-0.5 * z * z - log_std_ - kLogSqrtTwoPi).sum(1);
}

std::pair<torch::Tensor, torch::Tensor> ActorCriticImpl::sample(const torch::Tensor& observations,
                                                                at::Generator& generator) {
  torch::NoGradGuard no_grad;
  const auto output = policy_output(observations);
  torch::Tensor actions;
  if (!options_.continuous) {
    actions = torch::multinomial(torch::softmax(output, 1), 1, false, generator).squeeze(1);
  } else {
    const auto noise = at::randn(output.sizes(), generator, output.options());
    actions = output + noise * torch::exp(log_std_);
  }
  return {actions, log_prob_of(output, actions)};
}

torch::Tensor ActorCriticImpl::deterministic(const torch::Tensor& observations) {
  torch::NoGradGuard no_grad;
  const auto output = policy_output(observations);
  return options_.continuous ? output : output.argmax(1);
}

PolicyEvaluation ActorCriticImpl::evaluate(const torch::Tensor& observations,
                                           const torch::Tensor& actions) {
  const auto output = policy_output(observations);
  PolicyEvaluation result;
  result.log_prob = log_prob_of(output, actions);
  if (!options_.continuous) {
    const auto log_p = torch::log_softmax(output, 1);
    result.entropy = -(log_p.exp() * log_p).sum(1);
  } else {
    result.entropy = (log_std_ + 0.5 + kLogSqrtTwoPi).sum().expand({observations.size(0)});
  }
  result.value = value(observations);
  return result;
}

ActorCriticOptions actor_critic_options(int observation_size, const PolicyActions& actions,
                                        const std::vector<int>& hidden,
                                        const std::string& activation, double log_std_init) {
  ActorCriticOptions options;
  options.observation_size = observation_size;
  options.num_actions = actions.dims;
  options.continuous = actions.continuous;
  options.hidden = hidden;
  options.activation = activation;
  options.log_std_init = log_std_init;
  return options;
}

template <>
std::vector<int> to_env_actions<int>(const torch::Tensor& actions, const Eigen::VectorXf&,
                                     const Eigen::VectorXf&) {
  const auto ints = actions.to(torch::kLong).contiguous();
  const auto* data = ints.data_ptr<std::int64_t>();
  return std::vector<int>(data, data + ints.size(0));
}

template <>
std::vector<Eigen::VectorXf> to_env_actions<Eigen::VectorXf>(const torch::Tensor& actions,
                                                             const Eigen::VectorXf& low,
                                                             const Eigen::VectorXf& high) {
  const auto floats = actions.to(torch::kFloat32).contiguous();
  const auto rows = floats.size(0), dims = floats.size(1);
  const float* data = floats.data_ptr<float>();
  std::vector<Eigen::VectorXf> result(static_cast<std::size_t>(rows));
  for (std::int64_t i = 0; i < rows; ++i) {
    result[static_cast<std::size_t>(i)] =
        Eigen::Map<const Eigen::VectorXf>(data + i * dims, dims).cwiseMax(low).cwiseMin(high);
  }
  return result;
}

PolicyActions::PolicyActions(const Space& space) : continuous(std::holds_alternative<Box>(space)) {
  if (const auto* discrete = std::get_if<Discrete>(&space)) {
    dims = discrete->n;
  } else {
    const Box& box = std::get<Box>(space);
    dims = box.size();
    low = box.low;
    high = box.high;
  }
}

}  // namespace rl
