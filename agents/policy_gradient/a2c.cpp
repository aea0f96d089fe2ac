#include "agents/policy_gradient/a2c.hpp"

#include <typeinfo>

namespace rl {

A2cConfig::A2cConfig() {
  n_steps = 5;
  gae_lambda = 1.0;
  learning_rate = Schedule::constant(7e-4);
  optimizer = "rmsprop";
  ent_coef = 0.0;
  vf_coef = 0.5;
  max_grad_norm = 0.5;
  normalize_advantage = false;
}

A2c::A2c(int observation_size, const Space& action_space, A2cConfig config, std::uint64_t seed)
    : RolloutAgent(observation_size, action_space, (config.validate(), config), seed, "a2c"),
      config_(std::move(config)) {}

ActorCritic A2c::make_network() const {
  return ActorCritic(actor_critic_options(observation_size_, actions_, config_.hidden,
                                          config_.activation, config_.log_std_init));
}

bool A2c::loss_is_builtin() const { return typeid(*this) == typeid(A2c); }

torch::Tensor A2c::compute_loss(const RolloutBatch& batch, UpdateStats& stats) {
  const auto evaluation = network()->evaluate(batch.observations, batch.actions);
  auto advantages = batch.advantages;
  if (config_.normalize_advantage && advantages.size(0) > 1) {
    advantages = (advantages - advantages.mean()) / (advantages.std() + 1e-8);
  }
  const auto policy_loss = -(advantages * evaluation.log_prob).mean();
  const auto value_loss = torch::mse_loss(evaluation.value, batch.returns);
  const auto entropy = evaluation.entropy.mean();
  {
    torch::NoGradGuard no_grad;
    stats.policy_loss = policy_loss.item<double>();
    stats.value_loss = value_loss.item<double>();
    stats.entropy = entropy.item<double>();
    stats.approx_kl = 0.0;  // one step from the collecting policy: nothing to compare yet
    stats.clip_fraction = 0.0;
  }
  return policy_loss + config_.vf_coef * value_loss - config_.ent_coef * entropy;
}

PolicyGradientLoss A2c::closed_form_loss() const {
  PolicyGradientLoss loss;
  loss.surrogate = PolicyGradientLoss::Surrogate::kLogProb;
  loss.clip_range = 0.0;
  loss.clip_range_vf = 0.0;
  loss.ent_coef = config_.ent_coef;
  loss.vf_coef = config_.vf_coef;
  loss.normalize_advantage = config_.normalize_advantage;
  return loss;
}

void A2c::learn() {
  const double lr = prepare_rollout();
  UpdateStats stats;
  compute_gradient(rollout_->all(), stats);
  GradientNorms norms(config_.max_grad_norm);
  norms.add(apply_gradient());
  norms.write(stats);
  stats.explained_variance = rollout_->explained_variance();
  stats.learning_rate = lr;
  stats.epochs = 1;
  stats_ = stats;
}

}  // namespace rl
