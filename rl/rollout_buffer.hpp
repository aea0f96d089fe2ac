#pragma once
// The on-policy rollout of PPO and A2C: n_steps steps of num_envs envs, stored
// step-major (row t * num_envs + i is env i at step t) in preallocated tensors,
// with GAE(lambda) advantages and value targets computed over it (rl/gae.hpp).
//
// Per step the collector writes what the policy saw and did (observations,
// actions, their log-probabilities, V(s)), then what the envs gave back
// (rewards, done flags) and the value of the state each env reached: V of
// the next observation, or of the final observation of an episode cut by the
// time limit (GAE bootstraps from it; a terminal state is never bootstrapped).

#include <torch/torch.h>

#include <cstdint>
#include <vector>

namespace rl {

/// Rows of a rollout: the whole of it, or a minibatch.
struct RolloutBatch {
  torch::Tensor observations;  ///< [B, obs]
  torch::Tensor actions;       ///< [B] int64 or [B, dims]
  torch::Tensor log_probs;     ///< [B] under the policy that collected them
  torch::Tensor values;        ///< [B] V(s) when collected
  torch::Tensor advantages;    ///< [B]
  torch::Tensor returns;       ///< [B] value targets
};

class RolloutBuffer {
 public:
  /// `action_dims` 0: discrete actions (int64 [rows]); else float [rows, dims].
  RolloutBuffer(int n_steps, int num_envs, int observation_size, int action_dims);

  int steps() const { return n_steps_; }
  int envs() const { return num_envs_; }
  std::int64_t rows() const { return observations_.size(0); }

  /// Step t's observations [N, obs], actions, log-probabilities and values.
  void record_policy(int t, const torch::Tensor& observations, const torch::Tensor& actions,
                     const torch::Tensor& log_probs, const torch::Tensor& values);
  /// Step t's rewards (N floats).
  void record_rewards(int t, const float* rewards);
  /// Env i at step t: its done flags.
  void record_done(int t, int i, bool terminated, bool truncated);
  /// The values of the states step t reached, [N], as a view to write into.
  torch::Tensor next_values(int t);

  /// GAE(lambda) advantages and returns over the recorded rollout.
  void compute_advantages(double gamma, double lambda);
  /// 1 - Var(returns - values) / Var(returns): how much of the returns the
  /// critic explains (after compute_advantages).
  double explained_variance() const;

  RolloutBatch all() const;
  RolloutBatch select(const torch::Tensor& indices) const;

 private:
  int n_steps_, num_envs_;
  torch::Tensor observations_, actions_, log_probs_, values_, rewards_, next_values_;
  torch::Tensor advantages_, returns_;
  std::vector<std::uint8_t> terminated_, truncated_;
};

}  // namespace rl
