#pragma once
// Proximal Policy Optimization (Schulman et al., "Proximal Policy Optimization
// Algorithms", 2017) with the details that make it work ("The 37 Implementation
// Details of PPO", Huang et al. 2022): GAE(lambda), advantage normalisation per
// minibatch, clipped surrogate, optional value clipping, entropy bonus, global
// gradient-norm clipping, a learning-rate schedule, Adam with eps 1e-5, and an
// early stop of the epochs when the approximate KL passes 1.5 * target_kl
// (Stable-Baselines3's rule). The rollout loop is RolloutAgent's.
//
// Hooks for subclasses: make_network(), compute_loss(), learn(),
// export_policy(); tests/agents/policy_gradient/ppo_test.cpp overrides each.

#include "agents/policy_gradient/rollout_agent.hpp"

namespace rl {

struct PpoConfig : RolloutConfig {
  int n_epochs = 4;            ///< passes over each rollout
  int batch_size = 64;         ///< minibatch size (transitions)
  double clip_range = 0.2;     ///< surrogate clipping; 0 = none (plain policy gradient)
  double clip_range_vf = 0.0;  ///< value clipping around the old values; 0 = off
  double target_kl = 0.0;      ///< stop the epochs past 1.5 * this; 0 = off

  void validate() const;
  void bind(Config& config, const std::string& prefix = "");
};

class Ppo : public RolloutAgent {
 public:
  Ppo(int observation_size, const Space& action_space, PpoConfig config, std::uint64_t seed);

  ActorCritic make_network() const override;
  /// The clipped objective on one minibatch; fills `stats`.
  torch::Tensor compute_loss(const RolloutBatch& batch, UpdateStats& stats) override;
  /// GAE over the rollout, then the epochs of minibatch updates.
  void learn() override;

  const PpoConfig& config() const { return config_; }

 protected:
  PolicyGradientLoss closed_form_loss() const override;
  bool loss_is_builtin() const override;

  PpoConfig config_;
};

}  // namespace rl
