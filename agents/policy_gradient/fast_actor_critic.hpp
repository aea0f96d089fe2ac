#pragma once
// The built-in MLP actor-critic without autograd: sampling actions and valuing
// states while collecting, and the gradient of the policy-gradient family's
// loss written out by hand (the forward pass keeps each layer's activations,
// the loss's derivative is taken per sample in closed form, the backward pass
// is two matrix products per layer).
//
// Why: with 64-unit layers and minibatches of a few hundred, autograd's cost is
// bookkeeping, not arithmetic. One PPO minibatch step through autograd runs
// ~150 small tensor operations; this runs ~25 (the matrix products) plus plain
// loops over the batch, for the same arithmetic up to float rounding: 0.24 ms
// instead of 0.67 ms for a minibatch of 256 on one core (tests/bench/
// ppo_bench.cpp). Ppo checks that the two agree on its first minibatch before
// relying on this (see PpoConfig::closed_form_gradient).
//
// The loss, over a minibatch of B transitions (A: advantages, normalised per
// minibatch if asked; r = exp(log pi(a|s) - log pi_old(a|s))):
//   policy   kClippedRatio: -mean(min(A r, A clip(r, 1 - eps, 1 + eps)))  (eps 0: -mean(A r))
//            kLogProb:      -mean(A log pi(a|s))                           (A2C)
//   value    vf_coef * mean((V - R)^2), V optionally clipped to V_old +- clip_range_vf
//   entropy  -ent_coef * mean(H(pi(.|s)))
// Ties follow torch's rules (min splits the gradient, clamp passes it at its
// bounds), so the result is autograd's.

#include <torch/torch.h>

#include <vector>

#include "agents/closed_form_mlp.hpp"
#include "agents/policy_gradient/actor_critic.hpp"
#include "rl/rollout_buffer.hpp"

namespace rl {

struct PolicyGradientLoss {
  enum class Surrogate { kClippedRatio, kLogProb };
  Surrogate surrogate = Surrogate::kClippedRatio;
  double clip_range = 0.2;  ///< kClippedRatio; 0 = the unclipped ratio
  double clip_range_vf = 0.0;
  double ent_coef = 0.0;
  double vf_coef = 0.5;
  bool normalize_advantage = true;
};

class FastActorCritic {
 public:
  /// `network`'s parameters must have gradient tensors (FlatParameters gives
  /// them views of its flat gradient); gradient() overwrites them.
  explicit FastActorCritic(ActorCritic network);

  /// Writes d loss / d parameters for `batch` into the parameters' gradients
  /// and the loss terms, entropy, approximate KL and clip fraction into
  /// `stats` (as Ppo::compute_loss reports them).
  void gradient(const RolloutBatch& batch, const PolicyGradientLoss& loss, UpdateStats& stats);

  /// Samples one action per row of `observations` [B, obs] with `generator`
  /// into `actions` (discrete: int64 [B]; continuous: float [B, dims], not
  /// clipped) and their log-probabilities into `log_probs` [B], float32; both
  /// are resized as needed. The same distribution as ActorCritic::sample, drawn
  /// from the generator differently.
  void sample(const torch::Tensor& observations, at::Generator& generator, torch::Tensor& actions,
              torch::Tensor& log_probs);
  /// V(s) for [B, obs] into `values` [B] (resized as needed).
  void value(const torch::Tensor& observations, torch::Tensor& values);

 private:
  ActorCritic network_;
  ClosedFormMlp actor_, critic_;
  ClosedFormMlp::Pass actor_learning_, critic_learning_, actor_acting_, critic_acting_;
  torch::Tensor d_policy_output_, d_value_;  ///< [B, out], [B, 1]
};

}  // namespace rl
