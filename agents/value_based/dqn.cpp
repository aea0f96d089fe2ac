#include "agents/value_based/dqn.hpp"

#include <fmt/format.h>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <typeinfo>

#include "agents/torch_generator.hpp"
#include "agents/value_based/q_policy_export.hpp"
#include "rl/config.hpp"
#include "rl/files.hpp"
#include "rl/serialize.hpp"

namespace rl {

void DqnConfig::validate() const {
  auto fail = [](const std::string& message) { throw std::invalid_argument(message); };
  if (hidden.empty()) fail("hidden must list at least one layer width");
  for (int width : hidden) {
    if (width <= 0) fail(fmt::format("hidden widths must be positive, got {}", width));
  }
  validate_step_size(learning_rate, "learning_rate", /*counts_episodes=*/false);
  if (total_steps <= 0) fail(fmt::format("total_steps must be positive, got {}", total_steps));
  if (!(gamma >= 0 && gamma <= 1)) fail(fmt::format("gamma must be in [0, 1], got {}", gamma));
  if (buffer_size <= 0) fail(fmt::format("buffer_size must be positive, got {}", buffer_size));
  if (batch_size <= 0) fail(fmt::format("batch_size must be positive, got {}", batch_size));
  if (learning_starts < 0)
    fail(fmt::format("learning_starts must be >= 0, got {}", learning_starts));
  if (train_freq <= 0) fail(fmt::format("train_freq must be positive, got {}", train_freq));
  if (gradient_steps < 0) fail(fmt::format("gradient_steps must be >= 0, got {}", gradient_steps));
  if (target_update_interval <= 0) {
    fail(fmt::format("target_update_interval must be positive, got {}", target_update_interval));
  }
  if (!(tau > 0 && tau <= 1)) fail(fmt::format("tau must be in (0, 1], got {}", tau));
  epsilon.validate("epsilon");
  if (epsilon.unit != "step") fail("epsilon.unit must be step for DQN");
  if (loss != "huber" && loss != "mse") fail("loss must be huber or mse, got " + loss);
  if (!(max_grad_norm >= 0)) fail(fmt::format("max_grad_norm must be >= 0, got {}", max_grad_norm));
  if (n_step < 1) fail(fmt::format("n_step must be at least 1, got {}", n_step));
  if (!(prioritized_alpha >= 0))
    fail(fmt::format("prioritized_alpha must be >= 0, got {}", prioritized_alpha));
  if (!(prioritized_beta >= 0 && prioritized_beta <= 1)) {
    fail(fmt::format("prioritized_beta must be in [0, 1], got {}", prioritized_beta));
  }
}

void DqnConfig::bind(Config& config, const std::string& p) {
  config.bind(p + "hidden", &hidden, "Q-network ReLU layer widths, e.g. 64,64");
  config.bind(p + "dueling", &dueling, "dueling head");
  bind_schedule(config, p + "learning_rate", &learning_rate);
  config.bind(p + "total_steps", &total_steps, "env steps of training, over all envs");
  config.bind(p + "gamma", &gamma, "discount factor");
  config.bind(p + "buffer_size", &buffer_size, "replay capacity");
  config.bind(p + "batch_size", &batch_size, "minibatch size");
  config.bind(p + "learning_starts", &learning_starts, "env steps before learning");
  config.bind(p + "train_freq", &train_freq, "env steps between update rounds");
  config.bind(p + "gradient_steps", &gradient_steps, "updates per round");
  config.bind(p + "target_update_interval", &target_update_interval,
              "env steps between target updates");
  config.bind(p + "tau", &tau, "target update rate (1 = hard copy)");
  bind_schedule(config, p + "epsilon", &epsilon);
  config.bind_choice(p + "loss", &loss, {"huber", "mse"}, "TD loss");
  config.bind(p + "max_grad_norm", &max_grad_norm, "gradient clipping (0 = off)");
  config.bind(p + "double_dqn", &double_dqn, "Double DQN targets");
  config.bind(p + "n_step", &n_step, "n-step returns");
  config.bind(p + "prioritized", &prioritized, "prioritized replay");
  config.bind(p + "prioritized_alpha", &prioritized_alpha, "priority exponent");
  config.bind(p + "prioritized_beta", &prioritized_beta,
              "importance exponent at the start (to 1 at the end)");
}

Dqn::Dqn(int observation_size, int num_actions, DqnConfig config, std::uint64_t seed)
    : config_((config.validate(), std::move(config))),
      observation_size_(observation_size),
      num_actions_(num_actions),
      rng_(derive_seed(seed, "dqn")),
      init_generator_(make_cpu_generator(derive_seed(seed, "dqn weights"))),
      loss_(config_.loss == "huber" ? Loss::kHuber : Loss::kMse),
      replay_(config_.buffer_size, observation_size, derive_seed(seed, "replay"),
              PrioritizedReplay{config_.prioritized, config_.prioritized_alpha}) {}

Dqn& Dqn::built() {
  if (optimizer_) return *this;  // the last thing built: a failed build is tried again
  with_generator(init_generator_, [&] {
    online_ = make_network();
    target_ = make_network();
  });
  online_flat_.emplace(*online_);
  target_flat_.emplace(*target_);
  if (online_flat_->size() != target_flat_->size()) {
    throw std::logic_error("Dqn: make_network() built networks of different sizes");
  }
  update_target_with(1.0);
  target_->eval();
  optimizer_ = std::make_unique<torch::optim::Adam>(
      std::vector<torch::Tensor>{online_flat_->values()},
      torch::optim::AdamOptions(config_.learning_rate.value(0, 0, 0.0)));
  return *this;
}

double Dqn::progress() const {
  return std::min(1.0, static_cast<double>(env_steps_) / config_.total_steps);
}

QNetwork Dqn::make_network() const {
  return QNetwork(
      QNetworkOptions{observation_size_, num_actions_, config_.hidden, config_.dueling});
}

void Dqn::begin(VectorEnv<int>& env, std::uint64_t seed) {
  if (std::get<Box>(env.single_observation_space()).size() != observation_size_ ||
      std::get<Discrete>(env.single_action_space()).n != num_actions_) {
    throw std::invalid_argument("Dqn: the env's spaces do not match the agent's");
  }
  built();
  env.reset(seed);
  n_step_.emplace(env.num_envs(), config_.n_step, config_.gamma, observation_size_);
  last_actions_.assign(static_cast<std::size_t>(env.num_envs()), 0);
}

torch::Tensor Dqn::q_values(const torch::Tensor& observations) {
  torch::NoGradGuard no_grad;
  return built().online_->forward(observations);
}

std::vector<int> Dqn::greedy(const torch::Tensor& observations) {
  const auto best = q_values(observations).argmax(/*dim=*/1);
  const auto* data = best.data_ptr<std::int64_t>();
  return std::vector<int>(data, data + best.size(0));
}

std::vector<int> Dqn::explore(const torch::Tensor& observations) {
  const auto n = static_cast<int>(observations.size(0));
  const double eps = epsilon();
  std::vector<int> actions(static_cast<std::size_t>(n), -1);
  bool any_greedy = false;
  for (int& a : actions) {
    if (uniform01(rng_) < eps) {
      a = uniform_int(rng_, num_actions_);
    } else {
      any_greedy = true;
    }
  }
  if (any_greedy) {  // one forward pass for the whole batch, only when needed
    const auto best = greedy(observations);
    for (int i = 0; i < n; ++i) {
      if (actions[static_cast<std::size_t>(i)] < 0)
        actions[static_cast<std::size_t>(i)] = best[static_cast<std::size_t>(i)];
    }
  }
  return actions;
}

void Dqn::step(VectorEnv<int>& env) {
  if (!n_step_) throw std::logic_error("Dqn: call begin(env, seed) before step()");
  previous_observations_ = env.observations();
  // A view of the env's contiguous buffer, not a copy.
  const auto observations = torch::from_blob(previous_observations_.data(),
                                             {env.num_envs(), observation_size_}, torch::kFloat32);
  last_actions_ = explore(observations);
  env.step(last_actions_);
  store(env);
  env_steps_ += env.num_envs();

  // Updates are due every train_freq env steps after learning_starts, however many
  // envs step together: 4 envs with train_freq 2 run two rounds per vector step.
  if (next_train_ == 0) next_train_ = std::max<std::int64_t>(config_.learning_starts, 1);
  while (env_steps_ >= next_train_) {
    next_train_ += config_.train_freq;
    for (int g = 0; g < config_.gradient_steps; ++g) update();
  }
  if (env_steps_ >= next_target_update_) {
    next_target_update_ = env_steps_ + config_.target_update_interval;
    update_target();
  }
}

void Dqn::store(VectorEnv<int>& env) {
  const bool same_step = env.mode() == AutoReset::kSameStep;
  for (int i = 0; i < env.num_envs(); ++i) {
    // With next-step autoreset the step after an episode's end only resets.
    const float* next =
        (same_step && env.done(i) ? env.final_observations() : env.observations()).data() +
        static_cast<Eigen::Index>(i) * observation_size_;
    n_step_->add(i,
                 previous_observations_.data() + static_cast<Eigen::Index>(i) * observation_size_,
                 last_actions_[static_cast<std::size_t>(i)], env.rewards()[i], next,
                 env.terminated(i), env.truncated(i), [&](const NStepTransition& t) {
                   replay_.add(t.observation, t.action, t.reward, t.next_observation, t.terminated,
                               t.truncated, t.discount);
                 });
  }
}

torch::Tensor Dqn::compute_loss(const ReplayBatch& batch) {
  torch::Tensor target;
  {
    torch::NoGradGuard no_grad;
    const auto next_target_q = target_->forward(batch.next_observations);
    torch::Tensor next_value;
    if (config_.double_dqn) {
      const auto next_actions = online_->forward(batch.next_observations).argmax(1, true);
      next_value = next_target_q.gather(1, next_actions).squeeze(1);
    } else {
      next_value = std::get<0>(next_target_q.max(1));
    }
    target = batch.rewards + batch.discounts * (1.0f - batch.terminated) * next_value;
  }
  const auto q_taken =
      online_->forward(batch.observations).gather(1, batch.actions.unsqueeze(1)).squeeze(1);
  last_mean_q_ = q_taken.mean().item<double>();
  if (!config_.prioritized) {  // the fused mean: fewer operations on the hot path
    return loss_ == Loss::kHuber ? torch::smooth_l1_loss(q_taken, target)
                                 : torch::mse_loss(q_taken, target);
  }
  last_td_errors_ = (target - q_taken).detach();
  const auto none = torch::Reduction::None;
  const auto elementwise = loss_ == Loss::kHuber ? torch::smooth_l1_loss(q_taken, target, none)
                                                 : torch::mse_loss(q_taken, target, none);
  return (batch.weights * elementwise).mean();
}

double Dqn::update() {
  built();
  const double run_progress = progress();
  const double lr = config_.learning_rate.value(env_steps_, 0, run_progress);
  for (auto& group : optimizer_->param_groups()) {
    static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
  }
  const double beta = config_.prioritized_beta + (1.0 - config_.prioritized_beta) * run_progress;
  const ReplayBatch batch = replay_.sample(config_.batch_size, beta);
  const auto loss = compute_loss(batch);
  // Zeroed in place, not through the optimizer: the module's gradients are
  // views of the flat gradient, and an optimizer that unsets gradients
  // (LibTorch 2's zero_grad(set_to_none=true)) would cut them loose.
  online_flat_->zero_grad();
  loss.backward();
  if (config_.max_grad_norm > 0)
    torch::nn::utils::clip_grad_norm_(online_->parameters(), config_.max_grad_norm);
  optimizer_->step();
  if (config_.prioritized) replay_.update_priorities(batch.indices, last_td_errors_);
  ++updates_;
  last_loss_ = loss.item<double>();
  return last_loss_;
}

void Dqn::save_checkpoint(const std::filesystem::path& dir, const VectorEnv<int>& env,
                          const std::function<void(const std::filesystem::path&)>& extra) const {
  if (!n_step_) throw std::logic_error("Dqn: nothing to checkpoint before begin()");
  write_folder_atomically(dir, [&](const std::filesystem::path& temporary) {
    {
      torch::serialize::OutputArchive networks;
      networks.write("online", online_flat_->values().detach());
      networks.write("target", target_flat_->values().detach());
      networks.save_to((temporary / "networks.pt").string());
    }
    torch::save(*optimizer_, (temporary / "optimizer.pt").string());
    replay_.save(temporary / "replay.pt");
    std::ostringstream state;
    state << "dqn " << env_steps_ << ' ' << updates_ << ' ' << next_train_ << ' '
          << next_target_update_ << ' ';
    write_exact(state, last_loss_);
    write_exact(state, last_mean_q_);
    state << rng_ << '\n';
    n_step_->save(state);
    env.save(state);
    write_file_atomically(temporary / "state.txt", state.str());
    if (extra) extra(temporary);
  });
}

void Dqn::load_checkpoint(const std::filesystem::path& dir, VectorEnv<int>& env) {
  namespace fs = std::filesystem;
  if (!fs::exists(dir / "state.txt")) {
    throw std::runtime_error(dir.string() + ": no checkpoint here (state.txt is missing)");
  }
  begin(env, 0);  // shapes the n-step queues; the env state is overwritten below
  torch::serialize::InputArchive networks;
  networks.load_from((dir / "networks.pt").string());
  torch::Tensor online, target;
  networks.read("online", online);
  networks.read("target", target);
  if (online.numel() != online_flat_->size()) {
    throw std::runtime_error(dir.string() + ": the checkpoint's network has " +
                             std::to_string(online.numel()) + " parameters, this config's " +
                             std::to_string(online_flat_->size()));
  }
  {
    torch::NoGradGuard no_grad;
    online_flat_->values().copy_(online);
    target_flat_->values().copy_(target);
  }
  torch::load(*optimizer_, (dir / "optimizer.pt").string());
  replay_.load(dir / "replay.pt");
  std::istringstream state(read_text_file(dir / "state.txt"));
  std::string tag;
  state >> tag >> env_steps_ >> updates_ >> next_train_ >> next_target_update_;
  last_loss_ = read_exact(state);
  last_mean_q_ = read_exact(state);
  state >> rng_;
  if (tag != "dqn" || !state) throw std::runtime_error(dir.string() + "/state.txt is malformed");
  n_step_->load(state);
  env.load(state);
}

void Dqn::export_policy(const std::filesystem::path& path) {
  const QNetwork network = online();
  if (typeid(*network.ptr()) != typeid(QNetworkImpl)) {
    throw std::logic_error(
        "Dqn::export_policy: make_network() returned a network of another type, which the "
        "built-in export cannot write out; override export_policy() for it");
  }
  save_q_policy(network, path);
}

void Dqn::update_target() { update_target_with(config_.tau); }

void Dqn::update_target_with(double tau) {
  torch::NoGradGuard no_grad;
  auto target = target_flat_->values();
  if (tau >= 1.0) {
    target.copy_(online_flat_->values());
  } else {
    target.lerp_(online_flat_->values(), tau);
  }
}

}  // namespace rl
