#pragma once
// Advantage Actor-Critic, the synchronous A2C of Mnih et al., "Asynchronous
// Methods for Deep Reinforcement Learning" (2016), as Stable-Baselines3 runs it:
// short rollouts from several envs, one gradient step per rollout on the whole
// of it, loss = -mean(A log pi(a|s)) + vf_coef * MSE(V, returns) - ent_coef * H.
//
// It is PPO's loop (collection, GAE, annealing, gradient clipping) with another
// update, so it shares Ppo's config and hooks. The PPO-only settings (n_epochs,
// batch_size, clip_range, clip_range_vf, target_kl) must stay at their "off"
// values: 1, any, 0, 0, 0; the constructor says which one is not. a2c_config()
// gives SB3's A2C defaults (5 steps per env, RMSprop at 7e-4, GAE lambda 1, no
// advantage normalisation).

#include "agents/policy_gradient/ppo.hpp"

namespace rl {

/// Stable-Baselines3's A2C defaults, expressed as a PpoConfig.
PpoConfig a2c_config();

class A2c : public Ppo {
 public:
  A2c(int observation_size, const Space& action_space, PpoConfig config, std::uint64_t seed);

  torch::Tensor compute_loss(const RolloutBatch& batch, UpdateStats& stats) override;
  PolicyGradientLoss closed_form_loss() const override;
  /// GAE, then one gradient step on the whole rollout.
  void learn() override;
};

}  // namespace rl
