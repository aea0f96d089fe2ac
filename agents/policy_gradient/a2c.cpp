#include "agents/policy_gradient/a2c.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace rl {

PpoConfig a2c_config() {
  PpoConfig config;
  config.n_steps = 5;
  config.gae_lambda = 1.0;
  config.learning_rate = 7e-4;
  config.learning_rate_end = 7e-4;
  config.optimizer = "rmsprop";
  config.n_epochs = 1;
  config.clip_range = 0.0;
  config.ent_coef = 0.0;
  config.vf_coef = 0.5;
  config.max_grad_norm = 0.5;
  config.normalize_advantage = false;
  return config;
}

namespace {

PpoConfig checked_for_a2c(PpoConfig config) {
  auto reject = [](const char* key, double value, double expected) {
    throw std::invalid_argument(fmt::format(
        "a2c: {} is a PPO setting; A2C takes one step per rollout, so it must be {} (got {})", key,
        expected, value));
  };
  if (config.n_epochs != 1) reject("n_epochs", config.n_epochs, 1);
  if (config.clip_range != 0) reject("clip_range", config.clip_range, 0);
  if (config.clip_range_vf != 0) reject("clip_range_vf", config.clip_range_vf, 0);
  if (config.target_kl != 0) reject("target_kl", config.target_kl, 0);
  return config;
}

}  // namespace

A2c::A2c(int observation_size, const Space& action_space, PpoConfig config, std::uint64_t seed)
    : Ppo(observation_size, action_space, checked_for_a2c(std::move(config)), seed) {}

torch::Tensor A2c::compute_loss(const RolloutBatch& batch, UpdateStats& stats) {
  const auto evaluation = network_->evaluate(batch.observations, batch.actions);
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
  auto loss = Ppo::closed_form_loss();
  loss.surrogate = PolicyGradientLoss::Surrogate::kLogProb;
  return loss;
}

void A2c::learn() {
  const double lr = prepare_rollout();
  UpdateStats stats;
  compute_gradient(rollout_->all(), stats);
  apply_gradient();
  stats.explained_variance = rollout_->explained_variance();
  stats.learning_rate = lr;
  stats.epochs = 1;
  stats_ = stats;
}

}  // namespace rl
