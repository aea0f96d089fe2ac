#include "agents/policy_gradient/rollout_agent.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "agents/learner_checkpoint.hpp"
#include "rl/config.hpp"

namespace rl {

void RolloutConfig::validate(const std::string& algorithm) const {
  auto fail = [&](const std::string& what) {
    throw std::invalid_argument(algorithm + ": " + what);
  };
  if (hidden.empty()) fail("hidden needs at least one layer");
  if (activation != "tanh" && activation != "relu") fail("activation must be tanh or relu");
  if (n_steps < 1) fail(fmt::format("n_steps must be at least 1, got {}", n_steps));
  if (total_steps < 1) fail(fmt::format("total_steps must be at least 1, got {}", total_steps));
  if (!(gamma >= 0 && gamma <= 1)) fail(fmt::format("gamma must be in [0, 1], got {}", gamma));
  if (!(gae_lambda >= 0 && gae_lambda <= 1)) {
    fail(fmt::format("gae_lambda must be in [0, 1], got {}", gae_lambda));
  }
  validate_step_size(learning_rate, algorithm + ": learning_rate", /*counts_episodes=*/false);
  if (optimizer != "adam" && optimizer != "rmsprop") fail("optimizer must be adam or rmsprop");
  if (!(max_grad_norm >= 0)) fail("max_grad_norm must be >= 0");
  if (!(reward_scale > 0) || !std::isfinite(reward_scale)) {
    fail(fmt::format("reward_scale must be a positive number, got {}", reward_scale));
  }
}

void RolloutConfig::bind(Config& config, const std::string& p) {
  config.bind(p + "hidden", &hidden, "actor and critic layer widths, e.g. 64,64");
  config.bind_choice(p + "activation", &activation, {"tanh", "relu"}, "hidden activation");
  config.bind(p + "log_std_init", &log_std_init, "Gaussian policy: initial log std");
  config.bind(p + "n_steps", &n_steps, "env steps per env in a rollout");
  config.bind(p + "total_steps", &total_steps, "env steps of training, over all envs");
  config.bind(p + "gamma", &gamma, "discount factor");
  config.bind(p + "gae_lambda", &gae_lambda, "GAE lambda");
  bind_schedule(config, p + "learning_rate", &learning_rate);
  config.bind_choice(p + "optimizer", &optimizer, {"adam", "rmsprop"}, "optimizer");
  config.bind(p + "ent_coef", &ent_coef, "entropy bonus weight");
  config.bind(p + "vf_coef", &vf_coef, "value loss weight");
  config.bind(p + "max_grad_norm", &max_grad_norm, "gradient clipping (0 = off)");
  config.bind(p + "normalize_reward", &normalize_reward,
              "scale stored rewards by the running std of the discounted return");
  config.bind(p + "reward_scale", &reward_scale,
              "multiply stored rewards by this (reported returns stay raw)");
  config.bind(p + "normalize_advantage", &normalize_advantage,
              "normalise advantages per minibatch");
  config.bind(p + "closed_form_gradient", &closed_form_gradient,
              "minibatch gradients written out by hand where exact (built-in network and loss)");
}

RolloutAgent::RolloutAgent(int observation_size, const Space& action_space,
                           const RolloutConfig& config, std::uint64_t seed, const std::string& name)
    : PolicyGradientAgent(
          observation_size, action_space, seed, name,
          {parse_optimizer(config.optimizer), config.learning_rate.value(0, 0, 0), 1e-5}),
      rollout_config_(config) {}

void RolloutAgent::on_built() {
  if (!network_is_builtin()) return;  // a derived network samples and learns itself
  fast_.emplace(network_);
  if (rollout_config_.closed_form_gradient && loss_is_builtin()) {
    closed_form_ = ClosedForm::kUntried;
  }
}

bool RolloutAgent::uses_closed_form_gradient() {
  built();
  return closed_form_ != ClosedForm::kOff;
}

bool RolloutAgent::samples_in_closed_form() {
  built();
  return fast_.has_value();
}

namespace {

torch::Tensor observations_of(
    const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>& obs) {
  return torch::from_blob(const_cast<float*>(obs.data()), {obs.rows(), obs.cols()});
}

}  // namespace

template <class Act>
void RolloutAgent::begin(VectorEnv<Act>& env, std::uint64_t seed) {
  if (env.mode() != AutoReset::kSameStep) {
    throw std::invalid_argument(
        "the vector env must use AutoReset::kSameStep (truncated episodes are "
        "bootstrapped from their final observation)");
  }
  if (env.observation_size() != observation_size_) {
    throw std::invalid_argument(fmt::format("env observations have {} values, the agent {}",
                                            env.observation_size(), observation_size_));
  }
  built();
  num_envs_ = env.num_envs();
  rollout_.emplace(rollout_config_.n_steps, num_envs_, observation_size_,
                   actions_.continuous ? actions_.dims : 0);
  if (rollout_config_.normalize_reward) reward_scaler_.emplace(num_envs_, rollout_config_.gamma);
  env.reset(seed);
}

void RolloutAgent::sample(const torch::Tensor& observations) {
  if (fast_) {
    fast_->sample(observations, generator_, step_actions_, step_log_probs_);
  } else {
    std::tie(step_actions_, step_log_probs_) = network_->sample(observations, generator_);
  }
}

void RolloutAgent::value(const torch::Tensor& observations, torch::Tensor& values) {
  if (fast_) {
    fast_->value(observations, values);
  } else {
    values = network_->value(observations).contiguous();
  }
}

template <class Act>
void RolloutAgent::collect(VectorEnv<Act>& env) {
  if (num_envs_ == 0) throw std::logic_error("collect() before begin()");
  if (env.num_envs() != num_envs_) throw std::invalid_argument("collect(): a different vector env");
  torch::NoGradGuard no_grad;
  finished_.clear();
  const int n = num_envs_;
  const double reward_scale = rollout_config_.reward_scale;
  const bool rescaled = reward_scaler_ || reward_scale != 1.0;
  std::vector<float> scaled(rescaled ? static_cast<std::size_t>(n) : 0);
  // Episodes the time limit cut: (step, env) and the final observation, valued
  // with the rest after the last step.
  std::vector<std::pair<int, int>> cut;
  std::vector<float> cut_observations;
  for (int t = 0; t < rollout_config_.n_steps; ++t) {
    const auto observations = observations_of(env.observations());
    sample(observations);
    rollout_->record_policy(t, observations, step_actions_, step_log_probs_);

    env.step(to_env_actions<Act>(step_actions_, actions_.low, actions_.high));
    env_steps_ += n;
    if (rescaled) {
      for (int i = 0; i < n; ++i) {
        const double reward = reward_scale * env.rewards()[i];
        scaled[static_cast<std::size_t>(i)] = static_cast<float>(
            reward_scaler_ ? reward_scaler_->scale(i, reward, env.done(i)) : reward);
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
  value(rollout_->observations(), rollout_values_);
  value(observations_of(env.observations()), last_values_);
  rollout_->record_values(rollout_values_, last_values_);
  if (!cut.empty()) {
    const auto final_obs = torch::from_blob(
        cut_observations.data(), {static_cast<std::int64_t>(cut.size()), observation_size_});
    value(final_obs, last_values_);
    for (std::size_t k = 0; k < cut.size(); ++k) {
      rollout_->next_values(cut[k].first)[cut[k].second] = last_values_[k];
    }
  }
}

void RolloutAgent::compute_gradient(const RolloutBatch& batch, UpdateStats& stats) {
  if (closed_form_ == ClosedForm::kOn) {
    fast_->gradient(batch, closed_form_loss(), stats);
    return;
  }
  const auto loss = compute_loss(batch, stats);
  zero_grad();
  loss.backward();
  if (closed_form_ == ClosedForm::kUntried) verify_closed_form(batch, stats);
}

void RolloutAgent::verify_closed_form(const RolloutBatch& batch, UpdateStats& stats) {
  torch::NoGradGuard no_grad;
  const auto by_autograd = flat_->gradients().clone();
  UpdateStats closed_form_stats;
  fast_->gradient(batch, closed_form_loss(), closed_form_stats);
  const double scale = by_autograd.abs().max().item<double>();
  const double difference = (flat_->gradients() - by_autograd).abs().max().item<double>();
  // Float rounding makes the two differ by ~1e-7 of the largest entry. The
  // closed form is only tried for the built-in network and loss, so a larger
  // difference is a bug in it: say so and stay on autograd.
  if (difference <= 1e-5 * scale + 1e-9) {
    // Continue exactly as every later minibatch will: on the closed form's numbers.
    closed_form_ = ClosedForm::kOn;
    stats = closed_form_stats;
    return;
  }
  closed_form_ = ClosedForm::kOff;
  flat_->gradients().copy_(by_autograd);
  fmt::print(stderr,
             "the closed-form gradient differs from autograd's by up to {:.3g} (largest entry "
             "{:.3g}); training through autograd\n",
             difference, scale);
}

double RolloutAgent::apply_gradient() {
  const double norm = flat_->clip_gradient_norm(rollout_config_.max_grad_norm);
  optimizer_->step();
  ++updates_;
  return norm;
}

double RolloutAgent::prepare_rollout() {
  if (!rollout_) throw std::logic_error("learn() before collect()");
  rollout_->compute_advantages(rollout_config_.gamma, rollout_config_.gae_lambda);
  const double progress =
      std::min(1.0, static_cast<double>(env_steps_) / rollout_config_.total_steps);
  const double lr = rollout_config_.learning_rate.value(env_steps_, 0, progress);
  set_learning_rate(lr);
  return lr;
}

template <class Act>
void RolloutAgent::save_checkpoint(const std::filesystem::path& dir, const VectorEnv<Act>& env,
                                   const std::function<void(const std::filesystem::path&)>& extra) {
  if (num_envs_ == 0) throw std::logic_error("nothing to checkpoint before begin()");
  write_agent_checkpoint(
      dir, *flat_, *optimizer_, generator_,
      [&](std::ostream& state) {
        state << "rollout " << env_steps_ << ' ' << updates_ << ' ' << num_envs_ << '\n';
        if (reward_scaler_) reward_scaler_->save(state);
        env.save(state);
      },
      extra);
}

template <class Act>
void RolloutAgent::load_checkpoint(const std::filesystem::path& dir, VectorEnv<Act>& env) {
  begin(env, 0);  // sizes the rollout; the env's state is overwritten below
  auto state = read_agent_checkpoint(dir, *flat_, *optimizer_, generator_);
  std::string tag;
  int num_envs = 0;
  state >> tag >> env_steps_ >> updates_ >> num_envs;
  // "ppo": the same state, written before A2C and PPO shared RolloutAgent.
  if ((tag != "rollout" && tag != "ppo") || !state) {
    throw std::runtime_error(dir.string() + "/state.txt is malformed");
  }
  if (num_envs != num_envs_) {
    throw std::runtime_error(fmt::format("{}: the checkpoint has {} envs, this config {}",
                                         dir.string(), num_envs, num_envs_));
  }
  if (reward_scaler_) reward_scaler_->load(state);
  if (!state) throw std::runtime_error(dir.string() + "/state.txt: bad reward statistics");
  env.load(state);
}

template void RolloutAgent::save_checkpoint<int>(
    const std::filesystem::path&, const VectorEnv<int>&,
    const std::function<void(const std::filesystem::path&)>&);
template void RolloutAgent::save_checkpoint<Eigen::VectorXf>(
    const std::filesystem::path&, const VectorEnv<Eigen::VectorXf>&,
    const std::function<void(const std::filesystem::path&)>&);
template void RolloutAgent::load_checkpoint<int>(const std::filesystem::path&, VectorEnv<int>&);
template void RolloutAgent::load_checkpoint<Eigen::VectorXf>(const std::filesystem::path&,
                                                             VectorEnv<Eigen::VectorXf>&);
template void RolloutAgent::begin<int>(VectorEnv<int>&, std::uint64_t);
template void RolloutAgent::begin<Eigen::VectorXf>(VectorEnv<Eigen::VectorXf>&, std::uint64_t);
template void RolloutAgent::collect<int>(VectorEnv<int>&);
template void RolloutAgent::collect<Eigen::VectorXf>(VectorEnv<Eigen::VectorXf>&);

}  // namespace rl
