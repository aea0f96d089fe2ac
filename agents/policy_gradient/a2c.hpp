#pragma once
// Advantage Actor-Critic, the synchronous A2C of Mnih et al., "Asynchronous
// Methods for Deep Reinforcement Learning" (2016), as Stable-Baselines3 runs it:
// short rollouts from several envs, one gradient step per rollout on the whole
// of it, loss = -mean(A log pi(a|s)) + vf_coef * MSE(V, returns) - ent_coef * H.
// The rollout loop is RolloutAgent's, shared with PPO; A2cConfig's defaults are
// SB3's (5 steps per env, RMSprop at 7e-4, GAE lambda 1, no advantage
// normalisation).
//
// Hooks for subclasses: make_network(), compute_loss(), learn(), export_policy().

#include "agents/policy_gradient/rollout_agent.hpp"

namespace rl {

struct A2cConfig : RolloutConfig {
  A2cConfig();  ///< Stable-Baselines3's A2C defaults

  void validate() const { RolloutConfig::validate("a2c"); }
  void bind(Config& config, const std::string& prefix = "") { RolloutConfig::bind(config, prefix); }
};

class A2c : public RolloutAgent {
 public:
  A2c(int observation_size, const Space& action_space, A2cConfig config, std::uint64_t seed);

  ActorCritic make_network() const override;
  torch::Tensor compute_loss(const RolloutBatch& batch, UpdateStats& stats) override;
  /// GAE, then one gradient step on the whole rollout.
  void learn() override;

  const A2cConfig& config() const { return config_; }

 protected:
  PolicyGradientLoss closed_form_loss() const override;
  bool loss_is_builtin() const override;

  A2cConfig config_;
};

}  // namespace rl
