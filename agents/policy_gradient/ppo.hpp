#pragma once
// Proximal Policy Optimization (Schulman et al., "Proximal Policy Optimization
// Algorithms", 2017) with the details that make it work ("The 37 Implementation
// Details of PPO", Huang et al. 2022): GAE(lambda), advantage normalisation per
// minibatch, clipped surrogate, optional value clipping, entropy bonus, global
// gradient-norm clipping, linear learning-rate annealing, Adam with eps 1e-5,
// and an early stop of the epochs when the approximate KL passes 1.5 * target_kl
// (Stable-Baselines3's rule).
//
// The loop belongs to the caller:
//
//   Ppo agent(obs_size, env.single_action_space(), config, seed);
//   agent.begin(env, seed);
//   while (agent.env_steps() < total) { agent.collect(env); agent.learn(); }
//
// Works on VectorEnv<int> (Discrete actions, categorical policy) and
// VectorEnv<Eigen::VectorXf> (Box actions, Gaussian policy; samples are clipped
// to the Box when sent to the env and stored unclipped). The vector env must use
// AutoReset::kSameStep so that a truncated episode's final observation can be
// valued for bootstrapping.
//
// Hooks for subclasses: make_network(), compute_loss() (A2C overrides it; with
// closed_form_gradient, also closed_form_loss()), learn().

#include <torch/torch.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "agents/policy_gradient/actor_critic.hpp"
#include "agents/policy_gradient/fast_actor_critic.hpp"
#include "rl/flat_parameters.hpp"
#include "rl/normalize.hpp"
#include "rl/rollout_buffer.hpp"
#include "rl/spaces.hpp"
#include "rl/vector_env.hpp"

namespace rl {

class Config;

struct PpoConfig {
  std::vector<int> hidden = {64, 64};  ///< widths of the actor's and the critic's layers
  std::string activation = "tanh";     ///< tanh | relu
  double log_std_init = 0.0;           ///< Gaussian policies: initial log std
  int n_steps = 128;                   ///< env steps per env in one rollout
  std::int64_t total_steps = 100000;   ///< the run's length (for annealing)
  double gamma = 0.99;
  double gae_lambda = 0.95;
  double learning_rate = 3e-4;      ///< at the start
  double learning_rate_end = 0.0;   ///< ...annealed linearly to this by total_steps
  std::string optimizer = "adam";   ///< adam | rmsprop
  int n_epochs = 4;                 ///< passes over each rollout
  int batch_size = 64;              ///< minibatch size (transitions)
  double clip_range = 0.2;          ///< surrogate clipping; 0 = none (plain policy gradient)
  double clip_range_vf = 0.0;       ///< value clipping around the old values; 0 = off
  double ent_coef = 0.0;            ///< entropy bonus
  double vf_coef = 0.5;             ///< value-loss weight
  double max_grad_norm = 0.5;       ///< global gradient-norm clip; 0 = off
  bool normalize_advantage = true;  ///< per minibatch
  /// Scale rewards by the running std of the discounted return as they are
  /// stored (rl/normalize.hpp's RewardScaler); the env's rewards stay raw.
  bool normalize_reward = false;
  double target_kl = 0.0;  ///< stop the epochs past 1.5 * this; 0 = off
  /// Take each minibatch's gradient in closed form (agents/fast_actor_critic)
  /// instead of through autograd: same arithmetic, several times faster for
  /// small networks. The first minibatch is computed both ways; if they differ
  /// (a subclass's compute_loss() is not the built-in loss), the run notes it on
  /// stderr and stays on autograd.
  bool closed_form_gradient = true;

  void validate() const;
  void bind(Config& config, const std::string& prefix = "");
};

class Ppo {
 public:
  Ppo(int observation_size, const Space& action_space, PpoConfig config, std::uint64_t seed);
  virtual ~Ppo() = default;
  Ppo(const Ppo&) = delete;
  Ppo& operator=(const Ppo&) = delete;

  /// Resets `env` with `seed` and values its first observations.
  template <class Act>
  void begin(VectorEnv<Act>& env, std::uint64_t seed);
  /// Steps `env` n_steps times with the current policy, filling the rollout;
  /// the episodes that ended are in finished_episodes() until the next call.
  template <class Act>
  void collect(VectorEnv<Act>& env);

  // --- hooks -------------------------------------------------------------------
  virtual ActorCritic make_network() const;
  /// The loss on one minibatch (PPO's clipped objective); fills `stats`.
  virtual torch::Tensor compute_loss(const RolloutBatch& batch, UpdateStats& stats);
  /// GAE over the rollout, then the epochs of minibatch updates.
  virtual void learn();
  /// The loss compute_loss() implements, for the closed-form gradient.
  virtual PolicyGradientLoss closed_form_loss() const;

  /// Writes a checkpoint into `dir` atomically: the learner, the counters and
  /// `env`'s state; `extra` adds the caller's files. Between collect() calls.
  template <class Act>
  void save_checkpoint(const std::filesystem::path& dir, const VectorEnv<Act>& env,
                       const std::function<void(const std::filesystem::path&)>& extra = {});
  /// Restores save_checkpoint's folder into this agent (built with the same
  /// config) and `env`, in place of begin().
  template <class Act>
  void load_checkpoint(const std::filesystem::path& dir, VectorEnv<Act>& env);

  /// Deterministic actions (argmax, or the Gaussian mean) for [B, obs].
  torch::Tensor act_deterministic(const torch::Tensor& observations);
  /// A copy of all parameters and putting one back (best-policy keeping).
  torch::Tensor parameters_snapshot() const { return flat_->snapshot(); }
  void restore_parameters(const torch::Tensor& snapshot) { flat_->restore(snapshot); }

  ActorCritic network() const { return network_; }
  const PpoConfig& config() const { return config_; }
  const UpdateStats& last_stats() const { return stats_; }
  const std::vector<EpisodeRecord>& finished_episodes() const { return finished_; }
  std::int64_t env_steps() const { return env_steps_; }
  std::int64_t updates() const { return updates_; }
  bool continuous() const { return actions_.continuous; }
  /// Whether minibatch gradients are being taken in closed form (after the
  /// first minibatch's check; before it, whether they will be tried).
  bool uses_closed_form_gradient() const { return closed_form_state_ != ClosedForm::kOff; }

 protected:
  /// Adam or RMSprop over the flat parameters, at `lr`.
  void set_learning_rate(double lr);
  /// d loss / d parameters on `batch` into the flat gradients, and `stats`.
  void compute_gradient(const RolloutBatch& batch, UpdateStats& stats);
  /// Clips the gradient and takes one optimizer step.
  void apply_gradient();
  /// GAE over the collected rollout and the annealed learning rate, set and returned.
  double prepare_rollout();

  PpoConfig config_;
  int observation_size_;
  PolicyActions actions_;
  at::Generator generator_;
  ActorCritic network_{nullptr};
  std::optional<FlatParameters> flat_;
  std::unique_ptr<torch::optim::Optimizer> optimizer_;
  /// The network's forward pass, sampling and gradient without autograd.
  std::optional<FastActorCritic> fast_;
  int num_envs_ = 0;

  std::optional<RolloutBuffer> rollout_;         ///< sized by begin()
  std::optional<RewardScaler> reward_scaler_;    ///< with normalize_reward
  torch::Tensor step_actions_, step_log_probs_;  ///< collect()'s per-step buffers
  torch::Tensor rollout_values_, last_values_;   ///< ...and its values
  std::vector<EpisodeRecord> finished_;
  std::int64_t env_steps_ = 0;
  std::int64_t updates_ = 0;
  UpdateStats stats_;

 private:
  void verify_closed_form(const RolloutBatch& batch, UpdateStats& stats);

  enum class ClosedForm { kUntried, kOn, kOff };
  ClosedForm closed_form_state_ = ClosedForm::kOff;
};

}  // namespace rl
