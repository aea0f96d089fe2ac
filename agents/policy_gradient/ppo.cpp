#include "agents/policy_gradient/ppo.hpp"

#include <ATen/CPUGeneratorImpl.h>
#include <fmt/format.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "agents/learner_checkpoint.hpp"
#include "rl/config.hpp"
#include "rl/files.hpp"
#include "rl/random.hpp"

namespace rl {

void PpoConfig::validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("ppo: " + what); };
  if (hidden.empty()) fail("hidden needs at least one layer");
  if (activation != "tanh" && activation != "relu") fail("activation must be tanh or relu");
  if (n_steps < 1) fail(fmt::format("n_steps must be at least 1, got {}", n_steps));
  if (total_steps < 1) fail(fmt::format("total_steps must be at least 1, got {}", total_steps));
  if (!(gamma >= 0 && gamma <= 1)) fail(fmt::format("gamma must be in [0, 1], got {}", gamma));
  if (!(gae_lambda >= 0 && gae_lambda <= 1)) {
    fail(fmt::format("gae_lambda must be in [0, 1], got {}", gae_lambda));
  }
  if (!(learning_rate > 0)) fail(fmt::format("learning_rate must be > 0, got {}", learning_rate));
  if (!(learning_rate_end >= 0)) fail("learning_rate_end must be >= 0");
  if (optimizer != "adam" && optimizer != "rmsprop") fail("optimizer must be adam or rmsprop");
  if (n_epochs < 1) fail(fmt::format("n_epochs must be at least 1, got {}", n_epochs));
  if (batch_size < 1) fail(fmt::format("batch_size must be at least 1, got {}", batch_size));
  if (!(clip_range >= 0) || !(clip_range_vf >= 0)) fail("clip ranges must be >= 0");
  if (!(max_grad_norm >= 0)) fail("max_grad_norm must be >= 0");
  if (!(target_kl >= 0)) fail("target_kl must be >= 0");
}

void PpoConfig::bind(Config& config, const std::string& p) {
  config.bind(p + "hidden", &hidden, "actor and critic layer widths, e.g. 64,64");
  config.bind_choice(p + "activation", &activation, {"tanh", "relu"}, "hidden activation");
  config.bind(p + "log_std_init", &log_std_init, "Gaussian policy: initial log std");
  config.bind(p + "n_steps", &n_steps, "env steps per env in a rollout");
  config.bind(p + "total_steps", &total_steps, "env steps of training, over all envs");
  config.bind(p + "gamma", &gamma, "discount factor");
  config.bind(p + "gae_lambda", &gae_lambda, "GAE lambda");
  config.bind(p + "learning_rate", &learning_rate, "step size at the start");
  config.bind(p + "learning_rate_end", &learning_rate_end, "step size at total_steps (linear)");
  config.bind_choice(p + "optimizer", &optimizer, {"adam", "rmsprop"}, "optimizer");
  config.bind(p + "n_epochs", &n_epochs, "passes over each rollout");
  config.bind(p + "batch_size", &batch_size, "minibatch size");
  config.bind(p + "clip_range", &clip_range, "surrogate clipping (0 = none)");
  config.bind(p + "clip_range_vf", &clip_range_vf, "value clipping (0 = off)");
  config.bind(p + "ent_coef", &ent_coef, "entropy bonus weight");
  config.bind(p + "vf_coef", &vf_coef, "value loss weight");
  config.bind(p + "max_grad_norm", &max_grad_norm, "gradient clipping (0 = off)");
  config.bind(p + "normalize_reward", &normalize_reward,
              "scale stored rewards by the running std of the discounted return");
  config.bind(p + "normalize_advantage", &normalize_advantage,
              "normalise advantages per minibatch");
  config.bind(p + "target_kl", &target_kl, "stop the epochs past 1.5 x this KL (0 = off)");
  config.bind(p + "closed_form_gradient", &closed_form_gradient,
              "minibatch gradients written out by hand, checked against autograd once");
}

Ppo::Ppo(int observation_size, const Space& action_space, PpoConfig config, std::uint64_t seed)
    : config_((config.validate(), std::move(config))),
      observation_size_(observation_size),
      actions_(action_space),
      generator_(at::make_generator<at::CPUGeneratorImpl>(derive_seed(seed, "ppo"))) {
  {
    // The initial weights come from torch's global generator: seed it here so
    // that the network is a function of the seed.
    torch::manual_seed(derive_seed(seed, "ppo_network"));
    network_ = make_network();
  }
  flat_.emplace(*network_);
  fast_.emplace(network_);
  if (config_.closed_form_gradient) closed_form_state_ = ClosedForm::kUntried;
  const std::vector<torch::Tensor> parameters{flat_->values()};
  if (config_.optimizer == "adam") {
    optimizer_ = std::make_unique<torch::optim::Adam>(
        parameters, torch::optim::AdamOptions(config_.learning_rate).eps(1e-5));
  } else {
    optimizer_ = std::make_unique<torch::optim::RMSprop>(
        parameters, torch::optim::RMSpropOptions(config_.learning_rate).alpha(0.99).eps(1e-5));
  }
}

ActorCritic Ppo::make_network() const {
  ActorCriticOptions options;
  options.observation_size = observation_size_;
  options.num_actions = actions_.dims;
  options.continuous = actions_.continuous;
  options.hidden = config_.hidden;
  options.activation = config_.activation;
  options.log_std_init = config_.log_std_init;
  return ActorCritic(options);
}

namespace {

torch::Tensor observations_of(
    const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>& obs) {
  return torch::from_blob(const_cast<float*>(obs.data()), {obs.rows(), obs.cols()});
}

}  // namespace

template <class Act>
void Ppo::begin(VectorEnv<Act>& env, std::uint64_t seed) {
  if (env.mode() != AutoReset::kSameStep) {
    throw std::invalid_argument(
        "Ppo: the vector env must use AutoReset::kSameStep (truncated episodes are "
        "bootstrapped from their final observation)");
  }
  if (env.observation_size() != observation_size_) {
    throw std::invalid_argument(fmt::format("Ppo: env observations have {} values, the agent {}",
                                            env.observation_size(), observation_size_));
  }
  num_envs_ = env.num_envs();
  rollout_.emplace(config_.n_steps, num_envs_, observation_size_,
                   actions_.continuous ? actions_.dims : 0);
  if (config_.normalize_reward) reward_scaler_.emplace(num_envs_, config_.gamma);
  env.reset(seed);
}

template <class Act>
void Ppo::collect(VectorEnv<Act>& env) {
  if (num_envs_ == 0) throw std::logic_error("Ppo::collect before begin()");
  if (env.num_envs() != num_envs_) throw std::invalid_argument("Ppo: a different vector env");
  torch::NoGradGuard no_grad;
  finished_.clear();
  const int n = num_envs_;
  std::vector<float> scaled(reward_scaler_ ? static_cast<std::size_t>(n) : 0);
  // Episodes the time limit cut: (step, env) and the final observation, valued
  // with the rest after the last step.
  std::vector<std::pair<int, int>> cut;
  std::vector<float> cut_observations;
  for (int t = 0; t < config_.n_steps; ++t) {
    const auto observations = observations_of(env.observations());
    fast_->sample(observations, generator_, step_actions_, step_log_probs_);
    rollout_->record_policy(t, observations, step_actions_, step_log_probs_);

    env.step(to_env_actions<Act>(step_actions_, actions_.low, actions_.high));
    env_steps_ += n;
    if (reward_scaler_) {
      for (int i = 0; i < n; ++i) {
        scaled[static_cast<std::size_t>(i)] =
            static_cast<float>(reward_scaler_->scale(i, env.rewards()[i], env.done(i)));
      }
      rollout_->record_rewards(t, scaled.data());
    } else {
      rollout_->record_rewards(t, env.rewards().data());
    }
    for (int i = 0; i < n; ++i) {
      rollout_->record_done(t, i, env.terminated(i), env.truncated(i));
      if (env.truncated(i) && !env.terminated(i)) {
        cut.emplace_back(t, i);
        const float* final_obs = env.final_observations().row(i).data();
        cut_observations.insert(cut_observations.end(), final_obs, final_obs + observation_size_);
      }
    }
    for (const auto& episode : env.finished_episodes()) finished_.push_back(episode);
  }
  // One batch of values for the whole rollout, under the network that collected it.
  fast_->value(rollout_->observations(), rollout_values_);
  fast_->value(observations_of(env.observations()), last_values_);
  rollout_->record_values(rollout_values_, last_values_);
  if (!cut.empty()) {
    const auto final_obs = torch::from_blob(
        cut_observations.data(), {static_cast<std::int64_t>(cut.size()), observation_size_});
    fast_->value(final_obs, last_values_);
    for (std::size_t k = 0; k < cut.size(); ++k) {
      rollout_->next_values(cut[k].first)[cut[k].second] = last_values_[k];
    }
  }
}

torch::Tensor Ppo::compute_loss(const RolloutBatch& batch, UpdateStats& stats) {
  const auto evaluation = network_->evaluate(batch.observations, batch.actions);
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

void Ppo::set_learning_rate(double lr) {
  for (auto& group : optimizer_->param_groups()) {
    if (config_.optimizer == "adam") {
      static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
    } else {
      static_cast<torch::optim::RMSpropOptions&>(group.options()).lr(lr);
    }
  }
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

void Ppo::compute_gradient(const RolloutBatch& batch, UpdateStats& stats) {
  if (closed_form_state_ == ClosedForm::kOn) {
    fast_->gradient(batch, closed_form_loss(), stats);
    return;
  }
  const auto loss = compute_loss(batch, stats);
  flat_->zero_grad();
  loss.backward();
  if (closed_form_state_ == ClosedForm::kUntried) verify_closed_form(batch, stats);
}

void Ppo::verify_closed_form(const RolloutBatch& batch, UpdateStats& stats) {
  torch::NoGradGuard no_grad;
  const auto by_autograd = flat_->gradients().clone();
  UpdateStats closed_form_stats;
  fast_->gradient(batch, closed_form_loss(), closed_form_stats);
  const double scale = by_autograd.abs().max().item<double>();
  const double difference = (flat_->gradients() - by_autograd).abs().max().item<double>();
  // Float rounding makes the two differ by ~1e-7 of the largest entry; a
  // different loss, even a small extra term, by far more.
  if (difference <= 1e-5 * scale + 1e-9) {
    // Continue exactly as every later minibatch will: on the closed form's numbers.
    closed_form_state_ = ClosedForm::kOn;
    stats = closed_form_stats;
    return;
  }
  closed_form_state_ = ClosedForm::kOff;
  flat_->gradients().copy_(by_autograd);
  fmt::print(stderr,
             "ppo: compute_loss() is not the loss closed_form_loss() describes (gradients "
             "differ by up to {:.3g}, largest entry {:.3g}); training through autograd\n",
             difference, scale);
}

void Ppo::apply_gradient() {
  if (config_.max_grad_norm > 0) flat_->clip_gradient_norm(config_.max_grad_norm);
  optimizer_->step();
  ++updates_;
}

double Ppo::prepare_rollout() {
  if (!rollout_) throw std::logic_error("Ppo::learn before collect()");
  rollout_->compute_advantages(config_.gamma, config_.gae_lambda);
  const double progress = std::min(1.0, static_cast<double>(env_steps_) / config_.total_steps);
  const double lr =
      config_.learning_rate + (config_.learning_rate_end - config_.learning_rate) * progress;
  set_learning_rate(lr);
  return lr;
}

void Ppo::learn() {
  const double lr = prepare_rollout();
  const std::int64_t rows = rollout_->rows();
  UpdateStats sums, batch_stats;
  int batches = 0, epochs = 0;
  bool kl_stop = false;
  for (int epoch = 0; epoch < config_.n_epochs && !kl_stop; ++epoch) {
    const auto order = torch::randperm(rows, generator_, torch::kLong);
    for (std::int64_t start = 0; start < rows; start += config_.batch_size) {
      const auto indices =
          order.narrow(0, start, std::min<std::int64_t>(config_.batch_size, rows - start));
      compute_gradient(rollout_->select(indices), batch_stats);
      if (config_.target_kl > 0 && batch_stats.approx_kl > 1.5 * config_.target_kl) {
        kl_stop = true;  // this minibatch's step is not taken
        break;
      }
      apply_gradient();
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
}

torch::Tensor Ppo::act_deterministic(const torch::Tensor& observations) {
  return network_->deterministic(observations);
}

template <class Act>
void Ppo::save_checkpoint(const std::filesystem::path& dir, const VectorEnv<Act>& env,
                          const std::function<void(const std::filesystem::path&)>& extra) {
  if (num_envs_ == 0) throw std::logic_error("Ppo: nothing to checkpoint before begin()");
  write_agent_checkpoint(
      dir, *flat_, *optimizer_, generator_,
      [&](std::ostream& state) {
        state << "ppo " << env_steps_ << ' ' << updates_ << ' ' << num_envs_ << '\n';
        if (reward_scaler_) reward_scaler_->save(state);
        env.save(state);
      },
      extra);
}

template <class Act>
void Ppo::load_checkpoint(const std::filesystem::path& dir, VectorEnv<Act>& env) {
  begin(env, 0);  // sizes the rollout; the env's state is overwritten below
  auto state = read_agent_checkpoint(dir, *flat_, *optimizer_, generator_);
  std::string tag;
  int num_envs = 0;
  state >> tag >> env_steps_ >> updates_ >> num_envs;
  if (tag != "ppo" || !state) throw std::runtime_error(dir.string() + "/state.txt is malformed");
  if (num_envs != num_envs_) {
    throw std::runtime_error(fmt::format("{}: the checkpoint has {} envs, this config {}",
                                         dir.string(), num_envs, num_envs_));
  }
  if (reward_scaler_) reward_scaler_->load(state);
  if (!state) throw std::runtime_error(dir.string() + "/state.txt: bad reward statistics");
  env.load(state);
}

template void Ppo::save_checkpoint<int>(const std::filesystem::path&, const VectorEnv<int>&,
                                        const std::function<void(const std::filesystem::path&)>&);
template void Ppo::save_checkpoint<Eigen::VectorXf>(
    const std::filesystem::path&, const VectorEnv<Eigen::VectorXf>&,
    const std::function<void(const std::filesystem::path&)>&);
template void Ppo::load_checkpoint<int>(const std::filesystem::path&, VectorEnv<int>&);
template void Ppo::load_checkpoint<Eigen::VectorXf>(const std::filesystem::path&,
                                                    VectorEnv<Eigen::VectorXf>&);
template void Ppo::begin<int>(VectorEnv<int>&, std::uint64_t);
template void Ppo::begin<Eigen::VectorXf>(VectorEnv<Eigen::VectorXf>&, std::uint64_t);
template void Ppo::collect<int>(VectorEnv<int>&);
template void Ppo::collect<Eigen::VectorXf>(VectorEnv<Eigen::VectorXf>&);

}  // namespace rl
