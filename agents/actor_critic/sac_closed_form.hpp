#pragma once
// SAC's three gradients written out by hand for the built-in networks (a
// SquashedGaussianActorImpl and a twin TwinQImpl, ReLU MLPs): the same
// numbers as autograd through Sac's compute_*_loss() up to float rounding,
// without autograd's per-operation bookkeeping: with 64-unit layers an update
// takes about half the time; with 256-unit layers the matrix products are the
// cost and it gains nothing (tests/agents/actor_critic/sac_closed_form_test.cpp
// checks the agreement; rl_bench's BM_SacUpdate times both). Sac uses it where it is exactly right
// (see SacConfig::closed_form_gradient).
//
// Over a minibatch of B, with u = mean + std eps (eps standard normal),
// a = tanh u, log std clamped to [-20, 2] and log pi as
// squashed_gaussian_log_prob() writes it:
//   temperature  d/d log alpha of -mean(log alpha (log pi + target))
//                  = -mean(log pi + target)
//   critics      d/d Q_k of 0.5 sum_k mean((Q_k - y)^2) = (Q_k - y) / B, with
//                y = r + discount (1 - terminated) (min_k Q'_k(s', a') - alpha log pi(a'|s'))
//   actor        L = mean(alpha log pi(a|s) - min_k Q_k(s, a)):
//                d L / d u        = (2 alpha tanh u) / B + d L / d a (1 - a^2)
//                                   (2 tanh u is the change of variables' derivative)
//                d L / d mean     = d L / d u (the Gaussian term's paths through u
//                                   and through mean cancel: z = eps)
//                d L / d log std  = d L / d u std eps - alpha / B, and 0 where the
//                                   clamp holds the log std at a bound
// Ties follow torch: min sends half the gradient to each of two equal
// estimates; the clamp passes it at its bounds. Near the lower bound (std
// about e^-20) autograd's derivative through z = (u - mean) / std is rounding
// noise, u - mean being a multiple of the mean's last bit; z = eps here is
// exact.

#include <torch/torch.h>

#include "agents/actor_critic/squashed_gaussian_actor.hpp"
#include "agents/actor_critic/twin_q.hpp"
#include "agents/closed_form_mlp.hpp"
#include "rl/replay_buffer.hpp"

namespace rl {

class SacClosedForm {
 public:
  /// The networks must be the built-in types with gradient tensors on the
  /// actor and critic (FlatParameters gives them); throws std::invalid_argument
  /// otherwise. Their tensors are shared: optimizer steps are seen.
  SacClosedForm(SquashedGaussianActor actor, TwinQ critic, TwinQ critic_target);
  /// Whether the networks are ones it can take (the built-in types, the critics twin).
  static bool supports(const SquashedGaussianActor& actor, const TwinQ& critic,
                       const TwinQ& critic_target);

  /// Samples the actor on observations [B, obs] with `noise` [B, dims] and
  /// keeps what actor_gradient() needs. The sample's tensors are overwritten by
  /// the next call.
  const SquashedSample& sample(const torch::Tensor& observations, const torch::Tensor& noise);
  /// -mean(log pi) and the share of action components beyond +-0.99 of the last sample().
  double sample_entropy() const { return current_.entropy; }
  double sample_saturation() const { return current_.saturation; }

  struct CriticStep {
    double loss = 0;
    double mean_q = 0;  ///< of both critics on the batch's actions
  };
  /// Overwrites the critic's gradients with those of the soft TD loss on
  /// `batch` (its actions given in [-1, 1] as `unit_actions`), the next
  /// actions drawn with `next_noise` [B, dims].
  CriticStep critic_gradient(const ReplayBatch& batch, const torch::Tensor& unit_actions,
                             const torch::Tensor& next_noise, double alpha);
  /// Overwrites the actor's gradients with those of the actor loss on the last
  /// sample(), through the critic as it is now; returns the loss.
  double actor_gradient(double alpha);

 private:
  /// One sample's numbers, per row and action dimension.
  struct Draw {
    ClosedFormMlp::Pass pass;
    SquashedSample sample;
    torch::Tensor observations;  ///< the rows it was drawn for
    torch::Tensor spread;        ///< std eps = u - mean, [B, dims]
    torch::Tensor clamped;       ///< 1 where the log std sat at a bound, [B, dims]
    double entropy = 0, saturation = 0;
  };
  void draw(const torch::Tensor& observations, const torch::Tensor& noise, Draw& d);

  int dims_;
  ClosedFormMlp actor_, q1_, q2_, target_q1_, target_q2_;
  Draw current_, next_;
  ClosedFormMlp::Pass q1_pass_, q2_pass_, target_q1_pass_, target_q2_pass_;
  torch::Tensor critic_input_, target_input_, actor_input_;
  torch::Tensor d_q1_, d_q2_, d_actor_output_;  ///< [B, 1], [B, 1], [B, 2 dims]
};

}  // namespace rl
