#pragma once
// DQN (Mnih et al., "Human-level control through deep reinforcement learning",
// Nature 2015) with the usual improvements as options: Double DQN (van Hasselt
// et al., AAAI 2016), a dueling head, n-step returns, prioritized replay, Huber
// or MSE loss, gradient-norm clipping, hard or Polyak target updates; and the
// rest of Rainbow (Hessel et al., "Rainbow: Combining Improvements in Deep
// Reinforcement Learning", AAAI 2018): a distributional head (C51, or QR-DQN's
// quantiles) and noisy layers. Each is one switch in DqnConfig, so that any of
// them can be turned off on its own; the shipped `rainbow` configs turn all on.
//
// The training loop belongs to the caller (an app's main reads top to bottom):
//
//   Dqn agent(obs_size, num_actions, config, seed);
//   agent.begin(env, seed);
//   while (agent.env_steps() < total) agent.step(env);   // act, store, learn
//
// The replay, the update cadence and the checkpoints are the off-policy base's
// (agents/off_policy_agent.hpp). Hooks for subclasses, each documented below:
// make_network(), explore(),
// compute_loss(), update(), export_policy(). The networks are built on first
// use (begin(), load_checkpoint() or any accessor), not in the constructor, so
// that an override of make_network() is the one that runs (C++ calls a base
// class's own version of a virtual function from its constructor).
// tests/agents/value_based/dqn_test.cpp overrides each hook.
//
// The gradient is taken in closed form (agents/value_based/dqn_closed_form.hpp)
// where that is exactly right: the built-in network with one value per action
// (no dueling head, distribution or noisy layers) and the built-in loss. A
// class derived from Dqn trains through autograd and its compute_loss() hook,
// unless it says its loss is the built-in one by overriding loss_is_builtin().
// The first update takes both ways and compares them; a disagreement is
// reported and autograd kept.

#include <torch/torch.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "agents/closed_form_check.hpp"
#include "agents/off_policy_agent.hpp"
#include "agents/value_based/dqn_closed_form.hpp"
#include "agents/value_based/q_network.hpp"
#include "rl/flat_parameters.hpp"
#include "rl/schedule.hpp"

namespace rl {

class Config;

/// Every DQN hyperparameter: the replay and update cadence of every
/// off-policy agent (agents/off_policy_agent.hpp), and DQN's own.
struct DqnConfig : OffPolicyConfig {
  std::vector<int> hidden = {64, 64};  ///< widths of the Q-network's ReLU layers
  bool dueling = false;                ///< V + A - mean(A) head
  /// Adam's step size; unit progress runs from 0 to 1 over total_steps.
  Schedule learning_rate = Schedule::constant(1e-3);
  std::int64_t target_update_interval = 500;  ///< env steps between target updates
  double tau = 1.0;  ///< target <- tau * online + (1 - tau) * target; 1 = copy
  Schedule epsilon = Schedule::linear(1.0, 0.05, 10000, "step");  ///< exploration (unit step)
  std::string loss = "huber";                                     ///< huber | mse
  double max_grad_norm = 10.0;  ///< clip the gradient's global norm; 0 = off
  bool double_dqn = true;       ///< select the next action online, evaluate with the target
  /// none: one Q-value per action; c51: a categorical distribution over
  /// `atoms` values from v_min to v_max, trained on the projected target's
  /// cross-entropy; qr: `atoms` quantiles (QR-DQN), trained with the quantile
  /// Huber loss (kappa 1). Prioritized replay then uses each sample's loss.
  std::string distributional = "none";
  int atoms = 51;
  double v_min = -10.0, v_max = 10.0;  ///< c51's support: cover the discounted returns
  /// Noisy layers (factorised Gaussian) in place of the linear ones after the
  /// first (agents/value_based/q_network.hpp). They
  /// explore by themselves: give epsilon a constant 0 to explore by them alone.
  bool noisy = false;
  double noisy_sigma = 0.5;  ///< sigma0 of the noisy layers
  /// The built-in network's gradient in closed form where it is exact (false: autograd).
  bool closed_form_gradient = true;

  void validate() const;
  void bind(Config& config, const std::string& prefix = "");
  /// `distributional` as the network's option.
  ValueDistribution value_distribution() const;
};

class Dqn : public OffPolicyAgent<int> {
 public:
  Dqn(int observation_size, int num_actions, DqnConfig config, std::uint64_t seed);

  /// Q-values of the online network, [B, obs] -> [B, actions], without gradients
  /// (and without noise: a noisy network's means, as the exported policy).
  torch::Tensor q_values(const torch::Tensor& observations);
  /// Greedy actions for a batch of observations.
  std::vector<int> greedy(const torch::Tensor& observations);

  // --- hooks -------------------------------------------------------------------
  /// Builds the online and the target network (called twice, on first use).
  virtual QNetwork make_network() const;
  /// The behaviour policy for a batch of observations: epsilon-greedy, computing
  /// Q-values only when some env acts greedily (a noisy network with fresh noise).
  std::vector<int> explore(const torch::Tensor& observations) override;
  /// The loss on one minibatch: the importance-weighted mean of Huber or MSE on
  /// the TD errors, or of the distributional loss; it leaves each sample's TD
  /// error (distributional: its loss) in last_td_errors() for the priorities.
  virtual torch::Tensor compute_loss(const ReplayBatch& batch);
  /// One gradient step on a sampled minibatch, with fresh noise in both
  /// networks if they are noisy; returns the loss.
  double update() override;
  /// Whether compute_loss() is Dqn's own (true for Dqn itself, false for any
  /// derived class unless it overrides this): only then may the update take
  /// its gradient in closed form.
  /// A class derived from one that answers true inherits that answer: one
  /// that changes a loss must override this again.
  virtual bool loss_is_builtin() const;
  /// Whether updates now take their gradient in closed form (after the first
  /// update has compared it with autograd).
  bool uses_closed_form_gradient() const { return closed_form_state_ == ClosedFormState::kOn; }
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
  double epsilon() const { return config_.epsilon.value(env_steps(), 0, progress()); }
  double last_loss() const { return last_loss_; }
  /// Mean Q of the last minibatch's taken actions: rising without bound means divergence.
  double last_mean_q() const { return last_mean_q_; }
  const torch::Tensor& last_td_errors() const { return last_td_errors_; }
  int observation_size() const { return observation_size_; }
  int num_actions() const { return num_actions_; }

 protected:
  /// The target network's update, every target_update_interval env steps.
  void after_updates() override;
  /// Checks `env`'s spaces and builds the networks.
  void prepare(const VectorEnv<int>& env) override;
  /// Both networks, the optimizer, the target cadence and the last statistics.
  void save_learner(const std::filesystem::path& folder, std::ostream& state) const override;
  void load_learner(const std::filesystem::path& folder, std::istream& state) override;

  /// This agent with its networks and optimizer built (on the first call).
  Dqn& built();
  void update_target();
  void update_target_with(double tau);
  /// C51's or QR-DQN's loss per sample, [B]; sets last_mean_q_.
  torch::Tensor distributional_loss(const ReplayBatch& batch);
  /// The gradient of the loss on `batch` into the online network's
  /// gradients, through autograd (comparing the closed form on the first
  /// update) or in closed form; sets last_loss_, last_mean_q_ and, with
  /// prioritized replay, last_td_errors_.
  void gradient_by_autograd(const ReplayBatch& batch);
  void gradient_in_closed_form(const ReplayBatch& batch);
  /// The closed form's gradient with this config's loss and replay.
  DqnClosedForm::Step closed_form_step(const ReplayBatch& batch);

  DqnConfig config_;
  int observation_size_;
  int num_actions_;
  at::Generator init_generator_;   ///< the networks' initial weights
  at::Generator noise_generator_;  ///< the noisy layers' draws
  ValueDistribution distribution_ = ValueDistribution::kExpected;
  enum class Loss { kHuber, kMse };
  Loss loss_ = Loss::kHuber;
  QNetwork online_{nullptr};
  QNetwork target_{nullptr};
  std::optional<FlatParameters> online_flat_;  // the optimizer steps this one tensor
  std::optional<FlatParameters> target_flat_;
  std::unique_ptr<torch::optim::Adam> optimizer_;
  std::int64_t next_target_update_ = 0;
  double last_loss_ = 0.0;
  double last_mean_q_ = 0.0;
  torch::Tensor last_td_errors_;
  std::optional<DqnClosedForm> closed_form_;
  ClosedFormState closed_form_state_ = ClosedFormState::kOff;
  torch::Tensor closed_form_td_errors_;  ///< the closed form's buffer
};

}  // namespace rl
