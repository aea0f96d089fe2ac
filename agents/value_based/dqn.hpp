#pragma once
// DQN (Mnih et al., "Human-level control through deep reinforcement learning",
// Nature 2015) with the usual improvements as options: Double DQN (van Hasselt
// et al., AAAI 2016), a dueling head, n-step returns, Huber or MSE loss,
// gradient-norm clipping, hard or Polyak target updates.
//
// The training loop belongs to the caller (an app's main reads top to bottom):
//
//   Dqn agent(obs_size, num_actions, config, seed);
//   agent.begin(env, seed);
//   while (agent.env_steps() < total) agent.step(env);   // act, store, learn
//
// Hooks for subclasses, each documented below: make_network(), explore(),
// compute_loss(), update(), export_policy(). The networks are built on first
// use (begin(), load_checkpoint() or any accessor), not in the constructor, so
// that an override of make_network() is the one that runs (C++ calls a base
// class's own version of a virtual function from its constructor).
// tests/agents/value_based/dqn_test.cpp overrides each hook.

#include <torch/torch.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "agents/value_based/q_network.hpp"
#include "rl/flat_parameters.hpp"
#include "rl/n_step.hpp"
#include "rl/random.hpp"
#include "rl/replay_buffer.hpp"
#include "rl/schedule.hpp"
#include "rl/vector_env.hpp"

namespace rl {

class Config;

/// Every DQN hyperparameter; steps count env steps summed over all envs.
struct DqnConfig {
  std::vector<int> hidden = {64, 64};  ///< widths of the Q-network's ReLU layers
  bool dueling = false;                ///< V + A - mean(A) head
  /// Adam's step size; unit progress runs from 0 to 1 over total_steps.
  Schedule learning_rate = Schedule::constant(1e-3);
  std::int64_t total_steps = 50000;           ///< the run's length (for annealing)
  double gamma = 0.99;                        ///< discount
  std::int64_t buffer_size = 50000;           ///< replay capacity, transitions
  int batch_size = 64;                        ///< transitions per gradient step
  std::int64_t learning_starts = 1000;        ///< env steps before the first update
  int train_freq = 4;                         ///< env steps between rounds of updates
  int gradient_steps = 1;                     ///< updates per round
  std::int64_t target_update_interval = 500;  ///< env steps between target updates
  double tau = 1.0;  ///< target <- tau * online + (1 - tau) * target; 1 = copy
  Schedule epsilon = Schedule::linear(1.0, 0.05, 10000, "step");  ///< exploration (unit step)
  std::string loss = "huber";                                     ///< huber | mse
  double max_grad_norm = 10.0;     ///< clip the gradient's global norm; 0 = off
  bool double_dqn = true;          ///< select the next action online, evaluate with the target
  int n_step = 1;                  ///< returns over n steps
  bool prioritized = false;        ///< prioritized replay (proportional)
  double prioritized_alpha = 0.6;  ///< priority exponent
  double prioritized_beta = 0.4;   ///< importance-weight exponent at the start, annealed to 1

  void validate() const;
  void bind(Config& config, const std::string& prefix = "");
};

class Dqn {
 public:
  Dqn(int observation_size, int num_actions, DqnConfig config, std::uint64_t seed);
  virtual ~Dqn() = default;
  Dqn(const Dqn&) = delete;
  Dqn& operator=(const Dqn&) = delete;

  /// Resets `env` with `seed` and starts collecting from it.
  void begin(VectorEnv<int>& env, std::uint64_t seed);
  /// One vector step: choose actions, step `env`, store the transitions, then run
  /// the updates and target updates that are due.
  void step(VectorEnv<int>& env);

  /// Q-values of the online network, [B, obs] -> [B, actions], without gradients.
  torch::Tensor q_values(const torch::Tensor& observations);
  /// Greedy actions for a batch of observations.
  std::vector<int> greedy(const torch::Tensor& observations);

  // --- hooks -------------------------------------------------------------------
  /// Builds the online and the target network (called twice, on first use).
  virtual QNetwork make_network() const;
  /// The behaviour policy for a batch of observations: epsilon-greedy, computing
  /// Q-values only when some env acts greedily.
  virtual std::vector<int> explore(const torch::Tensor& observations);
  /// The loss on one minibatch: the importance-weighted mean of Huber or MSE on
  /// the TD errors, which it leaves in last_td_errors() for the priorities.
  virtual torch::Tensor compute_loss(const ReplayBatch& batch);
  /// One gradient step on a sampled minibatch; returns the loss.
  virtual double update();
  /// Saves the greedy policy as TorchScript (agents/value_based/q_policy_export.hpp)
  /// atomically to `path`. The built-in export writes out the built-in QNetwork;
  /// a subclass whose network computes something else must override this (the
  /// built-in one refuses such a network rather than export the wrong function).
  virtual void export_policy(const std::filesystem::path& path);

  /// A copy of the online network's parameters (one flat tensor), and putting
  /// such a copy back: for keeping the best policy seen during training.
  torch::Tensor parameters_snapshot() { return built().online_flat_->snapshot(); }
  void restore_parameters(const torch::Tensor& snapshot) {
    built().online_flat_->restore(snapshot);
  }

  QNetwork online() { return built().online_; }
  QNetwork target() { return built().target_; }
  const DqnConfig& config() const { return config_; }
  double epsilon() const { return config_.epsilon.value(env_steps_, 0, progress()); }
  /// How far through total_steps the run is, 0 to 1.
  double progress() const;
  std::int64_t env_steps() const { return env_steps_; }
  std::int64_t updates() const { return updates_; }
  double last_loss() const { return last_loss_; }
  /// Mean Q of the last minibatch's taken actions: rising without bound means divergence.
  double last_mean_q() const { return last_mean_q_; }
  ReplayBuffer& replay() { return replay_; }
  const torch::Tensor& last_td_errors() const { return last_td_errors_; }
  int observation_size() const { return observation_size_; }
  int num_actions() const { return num_actions_; }

  /// Everything a killed run needs to continue exactly as if it had not been
  /// stopped: both networks, the optimizer, the replay buffer, every generator
  /// (torch's included), the counters, the held n-step transitions and the state
  /// of every env in `env`. Written into a temporary folder that then replaces
  /// `dir`, so `dir` is always one whole checkpoint.
  /// `extra` may write more files (a caller's own state) into the new folder
  /// before it replaces the old one.
  void save_checkpoint(const std::filesystem::path& dir, const VectorEnv<int>& env,
                       const std::function<void(const std::filesystem::path&)>& extra = {}) const;
  /// Restores save_checkpoint's folder into this agent (built with the same
  /// config) and `env` (the same kind and number of envs); call it instead of begin().
  void load_checkpoint(const std::filesystem::path& dir, VectorEnv<int>& env);

 protected:
  /// This agent with its networks and optimizer built (on the first call).
  Dqn& built();
  void update_target();
  void update_target_with(double tau);
  void store(VectorEnv<int>& env);

  DqnConfig config_;
  int observation_size_;
  int num_actions_;
  Rng rng_;
  at::Generator init_generator_;  ///< the networks' initial weights
  enum class Loss { kHuber, kMse };
  Loss loss_ = Loss::kHuber;
  QNetwork online_{nullptr};
  QNetwork target_{nullptr};
  std::optional<FlatParameters> online_flat_;  // the optimizer steps this one tensor
  std::optional<FlatParameters> target_flat_;
  std::unique_ptr<torch::optim::Adam> optimizer_;
  ReplayBuffer replay_;
  std::optional<NStepAccumulator> n_step_;
  VectorEnv<int>::Observations previous_observations_;
  std::vector<int> last_actions_;
  std::int64_t env_steps_ = 0;
  std::int64_t updates_ = 0;
  std::int64_t next_train_ = 0;
  std::int64_t next_target_update_ = 0;
  double last_loss_ = 0.0;
  double last_mean_q_ = 0.0;
  torch::Tensor last_td_errors_;
};

}  // namespace rl
