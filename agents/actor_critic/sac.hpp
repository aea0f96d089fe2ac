#pragma once
// Soft Actor-Critic (Haarnoja et al., "Soft Actor-Critic Algorithms and
// Applications", 2018): a tanh-squashed Gaussian actor, twin Q-networks with
// Polyak-averaged targets, and an entropy temperature alpha tuned toward a
// target entropy (-|A| by default), for Box actions. The update follows
// Stable-Baselines3's order: temperature, critics, actor, then the targets.
//
//   Sac agent(obs_size, action_box, config, seed);
//   agent.begin(env, seed);
//   while (agent.env_steps() < total) agent.step(env);   // act, store, learn
//
// Before learning_starts the agent acts uniformly at random in the Box. The
// replay holds actions in the env's units; the networks see them rescaled to
// [-1, 1]. Hooks for subclasses, each documented below: make_actor(),
// make_critic(), explore(), compute_temperature_loss(), compute_critic_loss(),
// compute_actor_loss(), update(), export_policy(). Networks are built on first
// use, so an override of make_actor() or make_critic() is the one that runs.
// tests/agents/actor_critic/sac_test.cpp overrides them.
//
// The gradients are taken in closed form (agents/actor_critic/
// sac_closed_form.hpp) where that is exactly right: the built-in actor and
// twin critic with the built-in losses. Any class derived from Sac trains
// through autograd and its compute_*_loss() hooks, unless it says its losses
// are the built-in ones by overriding loss_is_builtin(). The first update
// takes both ways and compares them; a disagreement is reported and autograd
// kept.

#include <torch/torch.h>

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "agents/actor_critic/box_actions.hpp"
#include "agents/actor_critic/sac_closed_form.hpp"
#include "agents/actor_critic/squashed_gaussian_actor.hpp"
#include "agents/actor_critic/twin_q.hpp"
#include "agents/closed_form_check.hpp"
#include "agents/off_policy_agent.hpp"
#include "rl/flat_parameters.hpp"
#include "rl/schedule.hpp"
#include "rl/spaces.hpp"

namespace rl {

class Config;

/// Every SAC hyperparameter: the off-policy base's replay and cadence (with
/// Stable-Baselines3's SAC defaults) and SAC's own.
struct SacConfig : OffPolicyConfig {
  SacConfig();
  std::vector<int> hidden = {256, 256};  ///< the actor's and each critic's ReLU layers
  /// Adam's step size for the actor, the critics and the temperature.
  Schedule learning_rate = Schedule::constant(3e-4);
  double tau = 0.005;                    ///< target <- tau * online + (1 - tau) * target
  int target_update_interval = 1;        ///< gradient steps between target updates
  double ent_coef = 1.0;                 ///< the temperature alpha (its start, when learned)
  bool learn_ent_coef = true;            ///< tune alpha toward the target entropy
  double target_entropy_per_dim = -1.0;  ///< target entropy = this x action dims
  /// Take the built-in networks' gradients in closed form (autograd when false).
  bool closed_form_gradient = true;

  void validate() const;
  void bind(Config& config, const std::string& prefix = "");
};

/// What one update saw, for logs.
struct SacStats {
  double critic_loss = 0, actor_loss = 0, temperature_loss = 0;
  double ent_coef = 0;    ///< alpha used in the update
  double entropy = 0;     ///< minus the mean log-probability of the sampled actions
  double mean_q = 0;      ///< mean of both critics on the batch's actions
  double saturation = 0;  ///< share of sampled action components beyond +-0.99 (of 1)
};

class Sac : public OffPolicyAgent<Eigen::VectorXf> {
 public:
  Sac(int observation_size, const Box& action_space, SacConfig config, std::uint64_t seed);

  /// The deterministic policy's actions in the env's units, for [B, obs].
  std::vector<Eigen::VectorXf> act_deterministic(const torch::Tensor& observations);

  // --- hooks -------------------------------------------------------------------
  /// The actor (built once, on first use).
  virtual SquashedGaussianActor make_actor() const;
  /// The twin critic (built twice: online and target).
  virtual TwinQ make_critic() const;
  /// Uniform in the Box before learning_starts, then a sample of the actor.
  std::vector<Eigen::VectorXf> explore(const torch::Tensor& observations) override;
  /// -(log alpha * (log pi + target entropy)).mean(), on detached log-probabilities.
  virtual torch::Tensor compute_temperature_loss(const torch::Tensor& log_prob);
  /// Half the sum of both critics' squared errors to the soft target
  /// r + discount (1 - terminated) (min Q'(s', a') - alpha log pi(a'|s')).
  virtual torch::Tensor compute_critic_loss(const ReplayBatch& batch, double alpha);
  /// (alpha log pi(a|s) - min Q(s, a)).mean() over the actor's own sample.
  virtual torch::Tensor compute_actor_loss(const ReplayBatch& batch, const SquashedSample& sample,
                                           double alpha);
  /// One update of temperature, critics and actor on a minibatch; the critic loss.
  double update() override;
  /// Whether compute_*_loss() are Sac's own (true for Sac itself, false for
  /// any derived class unless it overrides this): only then may the update
  /// take its gradients in closed form.
  /// A class derived from one that answers true inherits that answer: one
  /// that changes a loss must override this again.
  virtual bool loss_is_builtin() const;
  /// Whether updates now take their gradients in closed form (after the first
  /// update has compared it with autograd).
  bool uses_closed_form_gradient() const { return closed_form_state_ == ClosedFormState::kOn; }
  /// Saves the deterministic policy as TorchScript (obs -> action in the env's
  /// units; agents/actor_critic/tanh_policy_export.hpp) atomically.
  /// Override it for an actor of another type (the built-in one refuses it).
  virtual void export_policy(const std::filesystem::path& path);

  /// The actor's parameters (one flat tensor) and putting them back: keeping
  /// the best policy seen during training.
  torch::Tensor parameters_snapshot() { return built().actor_flat_->snapshot(); }
  void restore_parameters(const torch::Tensor& snapshot) { built().actor_flat_->restore(snapshot); }

  SquashedGaussianActor actor() { return built().actor_; }
  TwinQ critic() { return built().critic_; }
  TwinQ critic_target() { return built().critic_target_; }
  const SacConfig& config() const { return config_; }
  /// The temperature alpha now.
  double ent_coef() const;
  double target_entropy() const { return target_entropy_; }
  const SacStats& last_stats() const { return stats_; }
  int observation_size() const { return observation_size_; }
  const Box& action_space() const { return actions_.box(); }

 protected:
  void prepare(const VectorEnv<Eigen::VectorXf>& env) override;
  void save_learner(const std::filesystem::path& folder, std::ostream& state) const override;
  void load_learner(const std::filesystem::path& folder, std::istream& state) override;

  /// This agent with its networks and optimizers built (on the first call).
  Sac& built();
  void update_by_autograd(const ReplayBatch& batch, double alpha);
  void update_in_closed_form(const ReplayBatch& batch, double alpha);
  /// The temperature's Adam step on d loss / d log alpha = -(mean log pi + target entropy).
  void step_temperature_in_closed_form(double mean_log_prob);
  SacConfig config_;
  int observation_size_;
  BoxActions actions_;
  double target_entropy_;
  at::Generator init_generator_;  ///< the networks' initial weights
  at::Generator generator_;       ///< the actor's samples, in acting and in updates
  SquashedGaussianActor actor_{nullptr};
  TwinQ critic_{nullptr}, critic_target_{nullptr};
  std::optional<FlatParameters> actor_flat_, critic_flat_, critic_target_flat_;
  torch::Tensor log_ent_coef_;
  std::unique_ptr<torch::optim::Adam> actor_optimizer_, critic_optimizer_, ent_coef_optimizer_;
  std::int64_t gradient_steps_done_ = 0;
  SacStats stats_;
  std::optional<SacClosedForm> closed_form_;
  ClosedFormState closed_form_state_ = ClosedFormState::kOff;
};

}  // namespace rl
