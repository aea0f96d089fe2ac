#include "agents/policy_gradient/ppo.hpp"

#include <fmt/format.h>

#include <stdexcept>
#include <typeinfo>

#include "rl/config.hpp"

namespace rl {

void PpoConfig::validate() const {
  RolloutConfig::validate("ppo");
  auto fail = [](const std::string& what) { throw std::invalid_argument("ppo: " + what); };
  if (n_epochs < 1) fail(fmt::format("n_epochs must be at least 1, got {}", n_epochs));
  if (batch_size < 1) fail(fmt::format("batch_size must be at least 1, got {}", batch_size));
  if (!(clip_range >= 0) || !(clip_range_vf >= 0)) fail("clip ranges must be >= 0");
  if (!(target_kl >= 0)) fail("target_kl must be >= 0");
}

void PpoConfig::bind(Config& config, const std::string& p) {
  RolloutConfig::bind(config, p);
  config.bind(p + "n_epochs", &n_epochs, "passes over each rollout");
  config.bind(p + "batch_size", &batch_size, "minibatch size");
  config.bind(p + "clip_range", &clip_range, "surrogate clipping (0 = none)");
  config.bind(p + "clip_range_vf", &clip_range_vf, "value clipping (0 = off)");
  config.bind(p + "target_kl", &target_kl, "stop the epochs past 1.5 x this KL (0 = off)");
}

Ppo::Ppo(int observation_size, const Space& action_space, PpoConfig config, std::uint64_t seed)
    : RolloutAgent(observation_size, action_space, (config.validate(), config), seed, "ppo"),
      config_(std::move(config)) {}

ActorCritic Ppo::make_network() const {
  return ActorCritic(actor_critic_options(observation_size_, actions_, config_.hidden,
                                          config_.activation, config_.log_std_init));
}

bool Ppo::loss_is_builtin() const { return typeid(*this) == typeid(Ppo); }

torch::Tensor Ppo::compute_loss(const RolloutBatch& batch, UpdateStats& stats) {
  const auto evaluation = network()->evaluate(batch.observations, batch.actions);
  auto advantages = batch.advantages;
  if (config_.normalize_advantage && advantages.size(0) > 1) {
    advantages = (advantages - advantages.mean()) / (advantages.std() + 1e-8);
  }
  const auto log_ratio = evaluation.log_prob - batch.log_probs;
  const auto ratio = torch::exp(log_ratio);
  torch::Tensor policy_loss;
  if (config_.clip_range > 0) {
    const auto clipped = torch::clamp(ratio, 1.0 - config_.clip_range, 1.0 + config_.clip_range);
    policy_loss = -torch::min(advantages * ratio, advantages * clipped).mean();
  } else {
    policy_loss = -(advantages * ratio).mean();
  }
  auto predicted = evaluation.value;
  if (config_.clip_range_vf > 0) {
    predicted = batch.values + torch::clamp(predicted - batch.values, -config_.clip_range_vf,
                                            config_.clip_range_vf);
  }
  const auto value_loss = torch::mse_loss(predicted, batch.returns);
  const auto entropy = evaluation.entropy.mean();
  {
    torch::NoGradGuard no_grad;
    stats.policy_loss = policy_loss.item<double>();
    stats.value_loss = value_loss.item<double>();
    stats.entropy = entropy.item<double>();
    stats.approx_kl = ((ratio - 1) - log_ratio).mean().item<double>();
    stats.clip_fraction =
        config_.clip_range > 0
            ? ((ratio - 1).abs() > config_.clip_range).to(torch::kFloat32).mean().item<double>()
            : 0.0;
  }
  return policy_loss + config_.vf_coef * value_loss - config_.ent_coef * entropy;
}

PolicyGradientLoss Ppo::closed_form_loss() const {
  PolicyGradientLoss loss;
  loss.surrogate = PolicyGradientLoss::Surrogate::kClippedRatio;
  loss.clip_range = config_.clip_range;
  loss.clip_range_vf = config_.clip_range_vf;
  loss.ent_coef = config_.ent_coef;
  loss.vf_coef = config_.vf_coef;
  loss.normalize_advantage = config_.normalize_advantage;
  return loss;
}

void Ppo::learn() {
  const double lr = prepare_rollout();
  const std::int64_t rows = rollout_->rows();
  UpdateStats sums, batch_stats;
  GradientNorms norms(config_.max_grad_norm);
  int batches = 0, epochs = 0;
  bool kl_stop = false;
  // A minibatch as large as the rollout is the whole rollout in every epoch:
  // its loss is a mean over rows, which no order changes, so it is neither
  // shuffled nor gathered.
  const bool whole_rollout = config_.batch_size >= rows;
  const RolloutBatch everything = whole_rollout ? rollout_->all() : RolloutBatch{};
  for (int epoch = 0; epoch < config_.n_epochs && !kl_stop; ++epoch) {
    const auto order =
        whole_rollout ? torch::Tensor() : torch::randperm(rows, generator_, torch::kLong);
    for (std::int64_t start = 0; start < rows; start += config_.batch_size) {
      const auto size = std::min<std::int64_t>(config_.batch_size, rows - start);
      compute_gradient(whole_rollout ? everything : rollout_->select(order.narrow(0, start, size)),
                       batch_stats);
      if (config_.target_kl > 0 && batch_stats.approx_kl > 1.5 * config_.target_kl) {
        kl_stop = true;  // this minibatch's step is not taken
        break;
      }
      norms.add(apply_gradient());
      sums.policy_loss += batch_stats.policy_loss;
      sums.value_loss += batch_stats.value_loss;
      sums.entropy += batch_stats.entropy;
      sums.approx_kl += batch_stats.approx_kl;
      sums.clip_fraction += batch_stats.clip_fraction;
      ++batches;
    }
    ++epochs;
  }
  const double count = std::max(batches, 1);
  stats_ = {sums.policy_loss / count,
            sums.value_loss / count,
            sums.entropy / count,
            sums.approx_kl / count,
            sums.clip_fraction / count,
            rollout_->explained_variance(),
            lr,
            epochs};
  norms.write(stats_);
}

}  // namespace rl
