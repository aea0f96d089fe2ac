#pragma once
// What A2C and PPO share: fixed-length rollouts from a vector of envs, GAE(lambda)
// advantages (Schulman et al., "High-Dimensional Continuous Control Using
// Generalized Advantage Estimation", 2016), a learning-rate schedule, global
// gradient-norm clipping, rewards optionally scaled by the running std of the
// discounted return, and minibatch gradients in closed form where that is
// exactly the gradient being asked for.
//
// The loop belongs to the caller (or to rl::TrainingRun):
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
// The closed form (agents/policy_gradient/fast_actor_critic.hpp) is used only
// where it is exactly right: the built-in network (an ActorCriticImpl, not a
// class derived from it) with the algorithm's built-in loss. A subclass that
// overrides compute_loss() or returns a derived network from make_network()
// trains through autograd from its first minibatch on, and a derived network
// is also the one that samples the actions while collecting. A subclass that
// keeps the built-in loss (say it overrides learn() only) may say so by
// overriding loss_is_builtin().

#include <torch/torch.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "agents/policy_gradient/fast_actor_critic.hpp"
#include "agents/policy_gradient/policy_gradient_agent.hpp"
#include "rl/normalize.hpp"
#include "rl/rollout_buffer.hpp"
#include "rl/schedule.hpp"
#include "rl/vector_env.hpp"

namespace rl {

class Config;

/// The settings A2C and PPO share; each algorithm's config adds its own.
struct RolloutConfig {
  std::vector<int> hidden = {64, 64};  ///< widths of the actor's and the critic's layers
  std::string activation = "tanh";     ///< tanh | relu
  double log_std_init = 0.0;           ///< Gaussian policies: initial log std
  int n_steps = 128;                   ///< env steps per env in one rollout
  std::int64_t total_steps = 100000;   ///< the run's length (for annealing)
  double gamma = 0.99;
  double gae_lambda = 0.95;
  /// The optimizer's step size; unit progress runs from 0 to 1 over total_steps
  /// (e.g. linear, progress, start 3e-4, end 0: annealed to 0 by the end).
  Schedule learning_rate = Schedule::linear(3e-4, 0.0, 1.0, "progress");
  std::string optimizer = "adam";   ///< adam | rmsprop
  double ent_coef = 0.0;            ///< entropy bonus
  double vf_coef = 0.5;             ///< value-loss weight
  double max_grad_norm = 0.5;       ///< global gradient-norm clip; 0 = off
  bool normalize_advantage = true;  ///< per minibatch
  /// Scale rewards by the running std of the discounted return as they are
  /// stored (rl/normalize.hpp's RewardScaler); the env's rewards stay raw.
  bool normalize_reward = false;
  /// Multiply rewards by this factor as they are stored (before
  /// normalize_reward, if on); the env's rewards and the reported returns stay
  /// raw. A way to bring returns of a large scale to order one by hand.
  double reward_scale = 1.0;
  /// Take minibatch gradients in closed form where that is exactly right (see
  /// above): same arithmetic as autograd up to float rounding, several times
  /// faster for small networks. The first minibatch is also computed through
  /// autograd as a check.
  bool closed_form_gradient = true;

  /// Throws std::invalid_argument naming `algorithm` and the bad field.
  void validate(const std::string& algorithm) const;
  void bind(Config& config, const std::string& prefix = "");
};

class RolloutAgent : public PolicyGradientAgent {
 public:
  /// Resets `env` with `seed`; sizes the rollout for its envs.
  template <class Act>
  void begin(VectorEnv<Act>& env, std::uint64_t seed);
  /// Steps `env` n_steps times with the current policy, filling the rollout;
  /// the episodes that ended are in finished_episodes() until the next call.
  template <class Act>
  void collect(VectorEnv<Act>& env);

  // --- hooks -------------------------------------------------------------------
  /// The loss on one minibatch; fills `stats`.
  virtual torch::Tensor compute_loss(const RolloutBatch& batch, UpdateStats& stats) = 0;
  /// GAE over the rollout, then the algorithm's gradient steps.
  virtual void learn() = 0;

  /// Writes a checkpoint into `dir` atomically: the learner, the counters and
  /// `env`'s state; `extra` adds the caller's files. Between collect() calls.
  template <class Act>
  void save_checkpoint(const std::filesystem::path& dir, const VectorEnv<Act>& env,
                       const std::function<void(const std::filesystem::path&)>& extra = {});
  /// Restores save_checkpoint's folder into this agent (built with the same
  /// config) and `env`, in place of begin().
  template <class Act>
  void load_checkpoint(const std::filesystem::path& dir, VectorEnv<Act>& env);

  const RolloutConfig& rollout_config() const { return rollout_config_; }
  /// Whether minibatch gradients are taken in closed form (before the first
  /// minibatch: whether they will be, after its check).
  bool uses_closed_form_gradient();
  /// Whether collection samples through the closed-form copy of the built-in network.
  bool samples_in_closed_form();

 protected:
  RolloutAgent(int observation_size, const Space& action_space, const RolloutConfig& config,
               std::uint64_t seed, const std::string& name);

  /// The built-in loss as the closed form describes it.
  virtual PolicyGradientLoss closed_form_loss() const = 0;
  /// Whether compute_loss() is the algorithm's own (each algorithm answers for
  /// its own class only, so a subclass is trained through autograd unless it
  /// says otherwise).
  virtual bool loss_is_builtin() const = 0;

  void on_built() override;
  /// d loss / d parameters on `batch` into the flat gradients, and `stats`.
  void compute_gradient(const RolloutBatch& batch, UpdateStats& stats);
  /// Clips the gradient and takes one optimizer step; the gradient's norm before clipping.
  double apply_gradient();
  /// GAE over the collected rollout and the scheduled learning rate, set and returned.
  double prepare_rollout();

  RolloutConfig rollout_config_;
  /// The built-in network's forward pass, sampling and gradient without
  /// autograd; only for the built-in network.
  std::optional<FastActorCritic> fast_;
  int num_envs_ = 0;
  std::optional<RolloutBuffer> rollout_;         ///< sized by begin()
  std::optional<RewardScaler> reward_scaler_;    ///< with normalize_reward
  torch::Tensor step_actions_, step_log_probs_;  ///< collect()'s per-step buffers
  torch::Tensor rollout_values_, last_values_;   ///< ...and its values

 private:
  void sample(const torch::Tensor& observations);
  void value(const torch::Tensor& observations, torch::Tensor& values);
  void verify_closed_form(const RolloutBatch& batch, UpdateStats& stats);

  enum class ClosedForm { kUntried, kOn, kOff };
  ClosedForm closed_form_ = ClosedForm::kOff;
};

}  // namespace rl
