#pragma once
// TD3 (Fujimoto et al., "Addressing Function Approximation Error in
// Actor-Critic Methods", ICML 2018): a deterministic tanh actor with Gaussian
// exploration noise (or Ornstein-Uhlenbeck noise, as DDPG's paper had it), twin critics trained on
// the smaller target estimate, target policy smoothing (clipped noise on the target action), and
// actor and target updates delayed to every policy_delay-th critic update. DDPG (Lillicrap et al.,
// 2016) is the same agent with those three switched off: twin_critics false, policy_delay 1,
// target_policy_noise 0 (ddpg_config()).
//
//   Td3 agent(obs_size, action_box, config, seed);
//   agent.begin(env, seed);
//   while (agent.env_steps() < total) agent.step(env);   // act, store, learn
//
// Before learning_starts the agent acts uniformly at random in the Box. The
// replay holds actions in the env's units; the networks see them in [-1, 1],
// where the noises are added and clipped. Hooks for subclasses: make_actor(),
// make_critic(), explore(), compute_critic_loss(), compute_actor_loss(),
// update(), export_policy(); networks are built on first use, so overrides
// run. tests/agents/actor_critic/td3_test.cpp overrides them.
//
// The gradients are taken in closed form (agents/actor_critic/
// td3_closed_form.hpp) where that is exactly right: the built-in actor and
// critics with the built-in losses. A class derived from Td3 trains through
// autograd and its compute_*_loss() hooks, unless it says its losses are the
// built-in ones by overriding loss_is_builtin(). The first updates take both
// ways and compare them (the critics' on the first, the actor's on the first
// with an actor step); a disagreement is reported and autograd kept.

#include <torch/torch.h>

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "agents/actor_critic/box_actions.hpp"
#include "agents/actor_critic/deterministic_actor.hpp"
#include "agents/actor_critic/td3_closed_form.hpp"
#include "agents/actor_critic/twin_q.hpp"
#include "agents/closed_form_check.hpp"
#include "agents/off_policy_agent.hpp"
#include "rl/flat_parameters.hpp"
#include "rl/schedule.hpp"

namespace rl {

class Config;

/// Every TD3 hyperparameter: the off-policy base's replay and cadence (with
/// Stable-Baselines3's TD3 defaults) and TD3's own.
struct Td3Config : OffPolicyConfig {
  Td3Config();
  std::vector<int> hidden = {400, 300};               ///< the actor's and each critic's ReLU layers
  Schedule learning_rate = Schedule::constant(1e-3);  ///< Adam, actor and critics
  double tau = 0.005;                ///< targets <- tau * online + (1 - tau) * targets
  int policy_delay = 2;              ///< critic updates per actor and target update
  double target_policy_noise = 0.2;  ///< std of the target action's noise (in [-1, 1] units)
  double target_noise_clip = 0.5;    ///< that noise clipped to +-this
  double action_noise = 0.1;         ///< std of the exploration noise (in [-1, 1] units)
  /// "normal": independent draws each step; "ornstein_uhlenbeck": a
  /// mean-reverting random walk per env, reset at each episode's end
  /// (Stable-Baselines3's OrnsteinUhlenbeckActionNoise: sigma action_noise,
  /// theta ou_theta, dt ou_dt), for tasks that need pushes held over many
  /// steps; "parameter": the actor's weights perturbed by Gaussian noise,
  /// drawn afresh whenever an episode ends, its scale adapted every
  /// parameter_noise_interval steps so that the perturbed actions differ from
  /// the actor's by action_noise (root mean square over a replay batch;
  /// Plappert et al., "Parameter Space Noise for Exploration", ICLR 2018): an
  /// exploration that depends on the state and holds for a whole episode.
  std::string action_noise_type = "normal";
  int parameter_noise_interval = 50;
  double ou_theta = 0.15;
  double ou_dt = 0.01;
  bool twin_critics = true;  ///< false: one critic (DDPG)
  /// The built-in networks' gradients in closed form (false: always autograd).
  bool closed_form_gradient = true;

  void validate() const;
  void bind(Config& config, const std::string& prefix = "");
};

/// TD3's config with twin critics, delay and smoothing off: DDPG.
Td3Config ddpg_config();

/// Target policy smoothing: the target actor's actions [B, dims] plus
/// `noise` [B, dims] (standard normal draws) times `sigma`, clipped to +-`clip`,
/// the sum clipped to [-1, 1].
torch::Tensor smoothed_target_actions(const torch::Tensor& actions, const torch::Tensor& noise,
                                      double sigma, double clip);

/// One step of Ornstein-Uhlenbeck noise: state + theta (0 - state) dt +
/// sigma sqrt(dt) draws, for `draws` standard normal [B, dims].
torch::Tensor ornstein_uhlenbeck_step(const torch::Tensor& state, const torch::Tensor& draws,
                                      double sigma, double theta, double dt);

/// What one update saw, for logs.
struct Td3Stats {
  double critic_loss = 0;
  double actor_loss = 0;  ///< from the last actor update
  double mean_q = 0;      ///< the first critic's mean on the batch's actions
  double saturation = 0;  ///< share of the actor's action components beyond +-0.99 (of 1)
};

class Td3 : public OffPolicyAgent<Eigen::VectorXf> {
 public:
  Td3(int observation_size, const Box& action_space, Td3Config config, std::uint64_t seed);

  /// The deterministic policy's actions in the env's units, for [B, obs].
  std::vector<Eigen::VectorXf> act_deterministic(const torch::Tensor& observations);

  // --- hooks -------------------------------------------------------------------
  /// The actor (built twice: online and target).
  virtual DeterministicActor make_actor() const;
  /// The critics (built twice: online and target).
  virtual TwinQ make_critic() const;
  /// Uniform in the Box before learning_starts, then the actor's action plus
  /// the exploration noise (action_noise_type), clipped to the Box.
  std::vector<Eigen::VectorXf> explore(const torch::Tensor& observations) override;
  /// Zeroes that env's Ornstein-Uhlenbeck noise; draws a new perturbation of
  /// the actor's weights (parameter noise).
  void on_episode_end(int env_index) override;
  /// The parameter noise's scale now (its start: action_noise).
  double parameter_noise_scale() const { return parameter_sigma_; }
  /// The sum of the critics' squared errors to r + discount (1 - terminated)
  /// min Q'(s', smoothed mu'(s')).
  virtual torch::Tensor compute_critic_loss(const ReplayBatch& batch);
  /// -Q1(s, mu(s)).mean().
  virtual torch::Tensor compute_actor_loss(const ReplayBatch& batch);
  /// One critic update; every policy_delay-th, an actor update and the
  /// targets' Polyak step. Returns the critic loss.
  double update() override;
  /// Whether compute_*_loss() are Td3's own (true for Td3 itself, false for
  /// any derived class unless it overrides this): only then may the update
  /// take its gradients in closed form.
  /// A class derived from one that answers true inherits that answer: one
  /// that changes a loss must override this again.
  virtual bool loss_is_builtin() const;
  /// Whether updates now take their gradients in closed form (once the first
  /// updates have compared it with autograd).
  bool uses_closed_form_gradient() const { return closed_form_state_ == ClosedFormState::kOn; }
  /// Saves the deterministic policy as TorchScript (obs -> action in the env's
  /// units; agents/actor_critic/tanh_policy_export.hpp) atomically. Override
  /// it for an actor of another type (the built-in one refuses it).
  virtual void export_policy(const std::filesystem::path& path);

  /// The actor's parameters (one flat tensor) and putting them back.
  torch::Tensor parameters_snapshot() { return built().actor_flat_->snapshot(); }
  void restore_parameters(const torch::Tensor& snapshot) { built().actor_flat_->restore(snapshot); }

  DeterministicActor actor() { return built().actor_; }
  TwinQ critic() { return built().critic_; }
  const Td3Config& config() const { return config_; }
  const Td3Stats& last_stats() const { return stats_; }
  int observation_size() const { return observation_size_; }
  const Box& action_space() const { return actions_.box(); }

 protected:
  void prepare(const VectorEnv<Eigen::VectorXf>& env) override;
  void save_learner(const std::filesystem::path& folder, std::ostream& state) const override;
  void load_learner(const std::filesystem::path& folder, std::istream& state) override;

  /// This agent with its networks and optimizers built (on the first call).
  Td3& built();
  /// The critics' step; whether this update also steps the actor is
  /// `actor_step`. Each writes stats_.
  void update_by_autograd(const ReplayBatch& batch, bool actor_step);
  void update_in_closed_form(const ReplayBatch& batch, bool actor_step);
  /// The target smoothing's draws for `rows` (undefined without smoothing).
  torch::Tensor draw_target_noise(std::int64_t rows);

  Td3Config config_;
  int observation_size_;
  BoxActions actions_;
  at::Generator init_generator_;  ///< the networks' initial weights
  at::Generator generator_;       ///< exploration and target-smoothing noise
  DeterministicActor actor_{nullptr}, actor_target_{nullptr};
  TwinQ critic_{nullptr}, critic_target_{nullptr};
  std::optional<FlatParameters> actor_flat_, actor_target_flat_, critic_flat_, critic_target_flat_;
  std::unique_ptr<torch::optim::Adam> actor_optimizer_, critic_optimizer_;
  std::int64_t critic_updates_ = 0;
  Td3Stats stats_;
  std::optional<Td3ClosedForm> closed_form_;
  ClosedFormState closed_form_state_ = ClosedFormState::kOff;
  torch::Tensor noise_state_;  ///< the Ornstein-Uhlenbeck noise, [num_envs, dims]
  /// Parameter noise: the actor with perturbed weights, and the perturbation's std.
  DeterministicActor perturbed_actor_{nullptr};
  std::optional<FlatParameters> perturbed_flat_;
  double parameter_sigma_ = 0;
  void perturb_actor();
  void adapt_parameter_noise();
};

}  // namespace rl
