#pragma once
// The on-policy rollout of PPO and A2C: n_steps steps of num_envs envs, stored
// step-major (row t * num_envs + i is env i at step t) in preallocated tensors,
// with GAE(lambda) advantages and value targets computed over it (rl/gae.hpp).
//
// Per step the collector writes what the policy saw and did (observations,
// actions, their log-probabilities), then what the envs gave back (rewards,
// done flags). After the last step it values every recorded observation in one
// batch, which also gives the value of the state each step reached (the next
// step's observation), and then sets the values of the final observations of
// episodes cut by the time limit (GAE bootstraps from them; a terminal state
// is never bootstrapped).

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

  /// Step t's observations [N, obs], actions and their log-probabilities.
  void record_policy(int t, const torch::Tensor& observations, const torch::Tensor& actions,
                     const torch::Tensor& log_probs);
  /// Step t's rewards (N floats).
  void record_rewards(int t, const float* rewards);
  /// Env i at step t: its done flags.
  void record_done(int t, int i, bool terminated, bool truncated);
  /// Every recorded observation, [rows, obs], to be valued after the last step.
  const torch::Tensor& observations() const { return observations_; }
  /// V of every recorded observation [rows] and of the envs' observations after
  /// the last step [N]; the states step t reached are step t + 1's.
  void record_values(const torch::Tensor& values, const torch::Tensor& last_values);
  /// The values of the states step t reached, [N], as a view to write into
  /// (after record_values: for the episodes the time limit cut).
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
