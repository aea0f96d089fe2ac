#include "agents/policy_gradient/reinforce.hpp"

#include <ATen/CPUGeneratorImpl.h>
#include <fmt/format.h>

#include <sstream>
#include <stdexcept>

#include "agents/learner_checkpoint.hpp"
#include "rl/config.hpp"
#include "rl/files.hpp"
#include "rl/random.hpp"

namespace rl {

void ReinforceConfig::validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("reinforce: " + what); };
  if (hidden.empty()) fail("hidden needs at least one layer");
  if (activation != "tanh" && activation != "relu") fail("activation must be tanh or relu");
  if (!(gamma >= 0 && gamma <= 1)) fail(fmt::format("gamma must be in [0, 1], got {}", gamma));
  validate_step_size(learning_rate, "reinforce: learning_rate", /*counts_episodes=*/true);
  if (baseline != "none" && baseline != "value") fail("baseline must be none or value");
  if (reduction != "sum" && reduction != "mean") fail("reduction must be sum or mean");
  if (!(max_grad_norm >= 0)) fail("max_grad_norm must be >= 0");
  if (max_episodes < 1) fail(fmt::format("max_episodes must be at least 1, got {}", max_episodes));
}

void ReinforceConfig::bind(Config& config, const std::string& p) {
  config.bind(p + "hidden", &hidden, "policy (and critic) layer widths, e.g. 128,128");
  config.bind_choice(p + "activation", &activation, {"relu", "tanh"}, "hidden activation");
  config.bind(p + "orthogonal_init", &orthogonal_init,
              "orthogonal initialisation (false: LibTorch's default)");
  config.bind(p + "log_std_init", &log_std_init, "Gaussian policy: initial log std");
  config.bind(p + "gamma", &gamma, "discount factor");
  bind_schedule(config, p + "learning_rate", &learning_rate);
  config.bind(p + "reward_to_go", &reward_to_go,
              "weight step t by the return from t (false: the whole episode's return)");
  config.bind_choice(p + "baseline", &baseline, {"none", "value"},
                     "subtract a learned V(s) from the returns");
  config.bind(p + "normalize", &normalize, "standardise the weights over the batch");
  config.bind_choice(p + "reduction", &reduction, {"sum", "mean"},
                     "policy loss: sum over steps (mean over episodes), or mean over steps");
  config.bind(p + "ent_coef", &ent_coef, "entropy bonus weight");
  config.bind(p + "vf_coef", &vf_coef, "critic loss weight");
  config.bind(p + "max_grad_norm", &max_grad_norm, "gradient clipping (0 = off)");
  config.bind(p + "max_episodes", &max_episodes, "training episodes at most");
}

Reinforce::Reinforce(int observation_size, const Space& action_space, ReinforceConfig config,
                     std::uint64_t seed)
    : PolicyGradientAgent(
          observation_size, action_space, seed, "reinforce",
          {OptimizerKind::kAdam, (config.validate(), config).learning_rate.value(0, 0, 0),
           /*eps=*/1e-8}),
      config_(std::move(config)) {}

ActorCritic Reinforce::make_network() const {
  auto options = actor_critic_options(observation_size_, actions_, config_.hidden,
                                      config_.activation, config_.log_std_init);
  options.orthogonal_init = config_.orthogonal_init;
  return ActorCritic(options);
}

template <class Act>
void Reinforce::begin(VectorEnv<Act>& env, std::uint64_t seed) {
  if (env.observation_size() != observation_size_) {
    throw std::invalid_argument(
        fmt::format("Reinforce: env observations have {} values, the agent {}",
                    env.observation_size(), observation_size_));
  }
  built();
  first_seed_ = seed;
}

template <class Act>
void Reinforce::collect(VectorEnv<Act>& env) {
  using Observations = typename VectorEnv<Act>::Observations;
  const int n = env.num_envs();
  Observations observations = env.reset(first_seed_);
  first_seed_.reset();
  trajectories_.assign(static_cast<std::size_t>(n), {});
  finished_.assign(static_cast<std::size_t>(n), {});
  const bool bootstrap = config_.baseline == "value";
  torch::NoGradGuard no_grad;
  std::vector<int> running(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) running[static_cast<std::size_t>(i)] = i;
  auto row = [&](int i) {
    return Eigen::Map<Eigen::VectorXf>(observations.data() + std::int64_t{i} * observation_size_,
                                       observation_size_);
  };
  auto input = torch::empty({n, observation_size_});
  std::vector<int> still_running;
  still_running.reserve(static_cast<std::size_t>(n));
  while (!running.empty()) {
    const auto m = static_cast<std::int64_t>(running.size());
    auto batch = input.narrow(0, 0, m);
    float* rows = batch.data_ptr<float>();
    for (std::int64_t j = 0; j < m; ++j) {
      Eigen::Map<Eigen::VectorXf>(rows + j * observation_size_, observation_size_) =
          row(running[static_cast<std::size_t>(j)]);
    }
    const auto sampled = network_->sample(batch, generator_).first;
    const auto env_actions = to_env_actions<Act>(sampled, actions_.low, actions_.high);
    const auto stored = sampled.to(torch::kFloat32).contiguous().view({m, -1});
    const float* action_values = stored.data_ptr<float>();
    const auto action_width = stored.size(1);

    still_running.clear();
    for (std::int64_t j = 0; j < m; ++j) {
      const int i = running[static_cast<std::size_t>(j)];
      Trajectory& trajectory = trajectories_[static_cast<std::size_t>(i)];
      const float* obs = rows + j * observation_size_;
      trajectory.observations.insert(trajectory.observations.end(), obs, obs + observation_size_);
      trajectory.actions.insert(trajectory.actions.end(), action_values + j * action_width,
                                action_values + (j + 1) * action_width);
      const StepStatus status = env.env(i).step(env_actions[static_cast<std::size_t>(j)], row(i));
      trajectory.rewards.push_back(static_cast<float>(status.reward));
      EpisodeRecord& record = finished_[static_cast<std::size_t>(i)];
      record.episode_return += status.reward;
      record.length += 1;
      ++env_steps_;
      if (!status.done()) {
        still_running.push_back(i);
        continue;
      }
      record.terminated = status.terminated;
      if (bootstrap && !status.terminated) {
        const torch::Tensor final_obs = torch::from_blob(row(i).data(), {1, observation_size_});
        trajectory.tail_value = network_->value(final_obs).item<float>();
      }
    }
    running.swap(still_running);
  }
  episodes_ += n;
}

EpisodeBatch Reinforce::batch() const {
  std::int64_t steps = 0;
  for (const auto& trajectory : trajectories_) steps += trajectory.rewards.size();
  if (steps == 0) throw std::logic_error("Reinforce::learn before collect()");
  EpisodeBatch batch;
  batch.episodes = static_cast<int>(trajectories_.size());
  batch.observations = torch::empty({steps, observation_size_});
  batch.actions =
      actions_.continuous ? torch::empty({steps, actions_.dims}) : torch::empty({steps});
  batch.returns = torch::empty({steps});
  batch.episode_of = torch::empty({steps}, torch::kLong);
  float* obs = batch.observations.data_ptr<float>();
  float* actions = batch.actions.data_ptr<float>();
  float* returns = batch.returns.data_ptr<float>();
  std::int64_t* episode_of = batch.episode_of.data_ptr<std::int64_t>();
  std::int64_t start = 0;
  for (std::size_t e = 0; e < trajectories_.size(); ++e) {
    const Trajectory& trajectory = trajectories_[e];
    const auto length = static_cast<std::int64_t>(trajectory.rewards.size());
    std::copy(trajectory.observations.begin(), trajectory.observations.end(),
              obs + start * observation_size_);
    std::copy(trajectory.actions.begin(), trajectory.actions.end(),
              actions + start * (actions_.continuous ? actions_.dims : 1));
    double g = trajectory.tail_value;
    for (std::int64_t t = length - 1; t >= 0; --t) {
      g = trajectory.rewards[static_cast<std::size_t>(t)] + config_.gamma * g;
      returns[start + t] = static_cast<float>(g);
      episode_of[start + t] = static_cast<std::int64_t>(e);
    }
    if (!config_.reward_to_go) std::fill(returns + start, returns + start + length, returns[start]);
    start += length;
  }
  if (!actions_.continuous) batch.actions = batch.actions.to(torch::kLong);
  return batch;
}

torch::Tensor Reinforce::compute_loss(const EpisodeBatch& batch, UpdateStats& stats) {
  const auto evaluation = network()->evaluate(batch.observations, batch.actions);
  auto weights = batch.returns;
  const bool critic = config_.baseline == "value";
  if (critic) weights = weights - evaluation.value.detach();
  if (config_.normalize && weights.size(0) > 1) {
    weights = (weights - weights.mean()) / (weights.std() + 1e-8);
  }
  const auto per_step = -weights * evaluation.log_prob;
  const auto policy_loss =
      config_.reduction == "sum" ? per_step.sum() / batch.episodes : per_step.mean();
  const auto entropy = evaluation.entropy.mean();
  auto loss = policy_loss - config_.ent_coef * entropy;
  torch::Tensor value_loss;
  if (critic) {
    value_loss = torch::mse_loss(evaluation.value, batch.returns);
    loss = loss + config_.vf_coef * value_loss;
  }
  {
    torch::NoGradGuard no_grad;
    stats.policy_loss = policy_loss.item<double>();
    stats.value_loss = critic ? value_loss.item<double>() : 0.0;
    stats.entropy = entropy.item<double>();
    const double returns_var = batch.returns.var().item<double>();
    stats.explained_variance =
        critic && returns_var > 0
            ? 1.0 - (batch.returns - evaluation.value).var().item<double>() / returns_var
            : 0.0;
  }
  return loss;
}

void Reinforce::learn() {
  built();
  const double progress = std::min(1.0, static_cast<double>(episodes_) / config_.max_episodes);
  const double lr = config_.learning_rate.value(env_steps_, episodes_, progress);
  set_learning_rate(lr);
  UpdateStats stats;
  const auto loss = compute_loss(batch(), stats);
  zero_grad();
  loss.backward();
  GradientNorms norms(config_.max_grad_norm);
  norms.add(flat_->clip_gradient_norm(config_.max_grad_norm));
  norms.write(stats);
  optimizer_->step();
  ++updates_;
  stats.learning_rate = lr;
  stats.epochs = 1;
  stats_ = stats;
}

template <class Act>
void Reinforce::save_checkpoint(const std::filesystem::path& dir, const VectorEnv<Act>& env,
                                const std::function<void(const std::filesystem::path&)>& extra) {
  write_agent_checkpoint(
      dir, *flat_, *optimizer_, generator_,
      [&](std::ostream& state) {
        state << "reinforce " << env_steps_ << ' ' << episodes_ << ' ' << updates_ << ' '
              << first_seed_.has_value() << ' ' << first_seed_.value_or(0) << '\n';
        env.save(state);
      },
      extra);
}

template <class Act>
void Reinforce::load_checkpoint(const std::filesystem::path& dir, VectorEnv<Act>& env) {
  begin(env, 0);
  auto state = read_agent_checkpoint(dir, *flat_, *optimizer_, generator_);
  std::string tag;
  bool has_first_seed = false;
  std::uint64_t first_seed = 0;
  state >> tag >> env_steps_ >> episodes_ >> updates_ >> has_first_seed >> first_seed;
  if (tag != "reinforce" || !state) {
    throw std::runtime_error(dir.string() + "/state.txt is malformed");
  }
  first_seed_ = has_first_seed ? std::optional<std::uint64_t>(first_seed) : std::nullopt;
  env.load(state);
}

template void Reinforce::save_checkpoint<int>(
    const std::filesystem::path&, const VectorEnv<int>&,
    const std::function<void(const std::filesystem::path&)>&);
template void Reinforce::save_checkpoint<Eigen::VectorXf>(
    const std::filesystem::path&, const VectorEnv<Eigen::VectorXf>&,
    const std::function<void(const std::filesystem::path&)>&);
template void Reinforce::load_checkpoint<int>(const std::filesystem::path&, VectorEnv<int>&);
template void Reinforce::load_checkpoint<Eigen::VectorXf>(const std::filesystem::path&,
                                                          VectorEnv<Eigen::VectorXf>&);
template void Reinforce::begin<int>(VectorEnv<int>&, std::uint64_t);
template void Reinforce::begin<Eigen::VectorXf>(VectorEnv<Eigen::VectorXf>&, std::uint64_t);
template void Reinforce::collect<int>(VectorEnv<int>&);
template void Reinforce::collect<Eigen::VectorXf>(VectorEnv<Eigen::VectorXf>&);

}  // namespace rl
