#include "agents/off_policy_agent.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "rl/checkpoint_folder.hpp"
#include "rl/config.hpp"
#include "rl/files.hpp"

namespace rl {

void OffPolicyConfig::validate() const {
  auto fail = [](const std::string& message) { throw std::invalid_argument(message); };
  if (total_steps <= 0) fail(fmt::format("total_steps must be positive, got {}", total_steps));
  if (!(gamma >= 0 && gamma <= 1)) fail(fmt::format("gamma must be in [0, 1], got {}", gamma));
  if (buffer_size <= 0) fail(fmt::format("buffer_size must be positive, got {}", buffer_size));
  if (batch_size <= 0) fail(fmt::format("batch_size must be positive, got {}", batch_size));
  if (learning_starts < 0)
    fail(fmt::format("learning_starts must be >= 0, got {}", learning_starts));
  if (train_freq <= 0) fail(fmt::format("train_freq must be positive, got {}", train_freq));
  if (gradient_steps < 0) fail(fmt::format("gradient_steps must be >= 0, got {}", gradient_steps));
  if (n_step < 1) fail(fmt::format("n_step must be at least 1, got {}", n_step));
  if (!(prioritized_alpha >= 0))
    fail(fmt::format("prioritized_alpha must be >= 0, got {}", prioritized_alpha));
  if (!(prioritized_beta >= 0 && prioritized_beta <= 1)) {
    fail(fmt::format("prioritized_beta must be in [0, 1], got {}", prioritized_beta));
  }
}

void OffPolicyConfig::bind(Config& config, const std::string& p) {
  config.bind(p + "total_steps", &total_steps, "env steps of training, over all envs");
  config.bind(p + "gamma", &gamma, "discount factor");
  config.bind(p + "buffer_size", &buffer_size, "replay capacity");
  config.bind(p + "batch_size", &batch_size, "minibatch size");
  config.bind(p + "learning_starts", &learning_starts, "env steps before learning");
  config.bind(p + "train_freq", &train_freq, "env steps between update rounds");
  config.bind(p + "gradient_steps", &gradient_steps, "updates per round");
  config.bind(p + "n_step", &n_step, "n-step returns");
  config.bind(p + "prioritized", &prioritized, "prioritized replay");
  config.bind(p + "prioritized_alpha", &prioritized_alpha, "priority exponent");
  config.bind(p + "prioritized_beta", &prioritized_beta,
              "importance exponent at the start (to 1 at the end)");
}

namespace {

int product(const std::vector<int>& shape) {
  return std::accumulate(shape.begin(), shape.end(), 1, std::multiplies<>());
}

}  // namespace

template <class Act>
OffPolicyAgent<Act>::OffPolicyAgent(std::vector<int> observation_shape, ActionSpec actions,
                                    OffPolicyConfig config, std::uint64_t seed, std::string name)
    : rng_(derive_seed(seed, name)),
      config_((config.validate(), std::move(config))),
      name_(std::move(name)),
      observation_size_(product(observation_shape)),
      replay_(config_.buffer_size, std::move(observation_shape), actions,
              derive_seed(seed, "replay"),
              PrioritizedReplay{config_.prioritized, config_.prioritized_alpha}) {
  if (!std::is_same_v<Act, int> && config_.n_step != 1) {
    throw std::invalid_argument(fmt::format(
        "{}: n_step returns need discrete actions; got n_step {}", name_, config_.n_step));
  }
}

template <class Act>
double OffPolicyAgent<Act>::progress() const {
  return std::min(1.0, static_cast<double>(env_steps_) / config_.total_steps);
}

template <class Act>
void OffPolicyAgent<Act>::begin(VectorEnv<Act>& env, std::uint64_t seed) {
  prepare(env);
  env.reset(seed);
  if constexpr (std::is_same_v<Act, int>) {
    n_step_.emplace(env.num_envs(), config_.n_step, config_.gamma, observation_size_);
  }
  last_actions_.assign(static_cast<std::size_t>(env.num_envs()), Act{});
  next_train_ = std::max<std::int64_t>(config_.learning_starts, 1);
}

template <class Act>
void OffPolicyAgent<Act>::step(VectorEnv<Act>& env) {
  if (last_actions_.empty()) {
    throw std::logic_error(name_ + ": call begin(env, seed) before step()");
  }
  previous_observations_ = env.observations();
  // A view of the copy just taken, not another copy.
  std::vector<std::int64_t> shape{env.num_envs()};
  for (int d : replay_.observation_shape()) shape.push_back(d);
  const auto observations = torch::from_blob(previous_observations_.data(), shape, torch::kFloat32);
  last_actions_ = explore(observations);
  env.step(last_actions_);
  store(env);
  env_steps_ += env.num_envs();
  for (int i = 0; i < env.num_envs(); ++i) {
    if (env.done(i)) on_episode_end(i);
  }

  // Updates are due every train_freq env steps after learning_starts, however many
  // envs step together: 4 envs with train_freq 2 run two rounds per vector step.
  while (env_steps_ >= next_train_) {
    next_train_ += config_.train_freq;
    for (int g = 0; g < config_.gradient_steps; ++g) update();
  }
  after_updates();
}

template <class Act>
void OffPolicyAgent<Act>::store(VectorEnv<Act>& env) {
  const bool same_step = env.mode() == AutoReset::kSameStep;
  for (int i = 0; i < env.num_envs(); ++i) {
    const auto offset = static_cast<Eigen::Index>(i) * observation_size_;
    const float* observation = previous_observations_.data() + offset;
    // With next-step autoreset the step after an episode's end only resets.
    const float* next =
        (same_step && env.done(i) ? env.final_observations() : env.observations()).data() + offset;
    const Act& action = last_actions_[static_cast<std::size_t>(i)];
    const float reward = env.rewards()[i];
    if constexpr (std::is_same_v<Act, int>) {
      n_step_->add(i, observation, action, reward, next, env.terminated(i), env.truncated(i),
                   [&](const NStepTransition& t) {
                     replay_.add(t.observation, t.action, t.reward, t.next_observation,
                                 t.terminated, t.truncated, t.discount);
                   });
    } else {
      replay_.add(observation, action.data(), reward, next, env.terminated(i), env.truncated(i),
                  static_cast<float>(config_.gamma));
    }
  }
}

template <class Act>
void OffPolicyAgent<Act>::save_checkpoint(
    const std::filesystem::path& dir, const VectorEnv<Act>& env,
    const std::function<void(const std::filesystem::path&)>& extra) const {
  if (last_actions_.empty()) {
    throw std::logic_error(name_ + ": nothing to checkpoint before begin()");
  }
  write_checkpoint_folder(dir, [&](const std::filesystem::path& temporary) {
    replay_.save(temporary / "replay.pt");
    std::ostringstream state;
    state << name_ << ' ' << env_steps_ << ' ' << updates_ << ' ' << next_train_ << ' ';
    save_learner(temporary, state);
    state << rng_ << '\n';
    if (n_step_) n_step_->save(state);
    env.save(state);
    write_file_atomically(temporary / "state.txt", state.str());
    if (extra) extra(temporary);
  });
}

template <class Act>
void OffPolicyAgent<Act>::load_checkpoint(const std::filesystem::path& dir, VectorEnv<Act>& env) {
  verify_checkpoint_folder(dir);
  begin(env, 0);  // builds the learner and shapes the n-step queues; the env is overwritten below
  replay_.load(dir / "replay.pt");
  std::istringstream state(read_text_file(dir / "state.txt"));
  std::string tag;
  state >> tag >> env_steps_ >> updates_ >> next_train_;
  if (tag != name_ || !state) {
    throw std::runtime_error(
        fmt::format("{}/state.txt is not a {} checkpoint, or is malformed", dir.string(), name_));
  }
  load_learner(dir, state);
  state >> rng_;
  if (!state) throw std::runtime_error(dir.string() + "/state.txt is malformed");
  if (n_step_) n_step_->load(state);
  env.load(state);
}

template class OffPolicyAgent<int>;
template class OffPolicyAgent<Eigen::VectorXf>;

}  // namespace rl
