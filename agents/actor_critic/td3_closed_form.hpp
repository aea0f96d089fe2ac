#pragma once
// TD3's (and DDPG's) two gradients written out by hand for the built-in
// networks (a DeterministicActorImpl and TwinQImpl critics, ReLU MLPs): the
// same numbers as autograd through Td3's compute_*_loss() up to float
// rounding, without autograd's per-operation bookkeeping. Td3 uses it where
// it is exactly right (see Td3Config::closed_form_gradient);
// tests/agents/actor_critic/td3_closed_form_test.cpp checks the agreement and
// rl_bench's BM_Td3Update times both.
//
// Over a minibatch of B, with mu(s) = tanh h(s) the actor and Q_1, Q_2 the
// critics (one critic standing for both in DDPG, as TwinQImpl has it):
//   critics  L = sum_k mean((Q_k(s, a) - y)^2), so d L / d Q_k = 2 (Q_k - y) / B
//            (4 (Q_1 - y) / B for a single critic, which the sum counts twice), with
//            y = r + discount (1 - terminated) min_k Q'_k(s', a'),
//            a' = clip(mu'(s') + clip(sigma eps, -c, c), -1, 1) (target smoothing)
//   actor    L = -mean(Q_1(s, mu(s))):
//            d L / d h = -(d Q_1 / d a) (1 - mu^2) / B

#include <torch/torch.h>

#include <optional>

#include "agents/actor_critic/deterministic_actor.hpp"
#include "agents/actor_critic/twin_q.hpp"
#include "agents/closed_form_mlp.hpp"
#include "rl/replay_buffer.hpp"

namespace rl {

class Td3ClosedForm {
 public:
  /// The networks must be the built-in types, the online ones with gradient
  /// tensors (FlatParameters gives them); throws std::invalid_argument
  /// otherwise. Their tensors are shared: optimizer and target steps are seen.
  Td3ClosedForm(DeterministicActor actor, DeterministicActor actor_target, TwinQ critic,
                TwinQ critic_target);
  /// Whether the networks are ones it can take (the built-in types, both
  /// critics twin or both single).
  static bool supports(const DeterministicActor& actor, const DeterministicActor& actor_target,
                       const TwinQ& critic, const TwinQ& critic_target);

  struct CriticStep {
    double loss = 0;
    double mean_q = 0;  ///< of the first critic on the batch's actions
  };
  /// Overwrites the critics' gradients with those of the TD loss on `batch`
  /// (its actions given in [-1, 1] as `unit_actions`); the target action is
  /// smoothed with `target_noise` [B, dims] (standard normal draws) times
  /// `sigma`, clipped to +-`clip`, or not at all if `target_noise` is undefined.
  CriticStep critic_gradient(const ReplayBatch& batch, const torch::Tensor& unit_actions,
                             const torch::Tensor& target_noise, double sigma, double clip);
  /// Overwrites the actor's gradients with those of -mean(Q_1(s, mu(s))) on
  /// `observations`, through the first critic as it is now; returns the loss.
  double actor_gradient(const torch::Tensor& observations);
  /// The share of the actor's action components beyond +-0.99 on `observations`.
  double saturation(const torch::Tensor& observations);

 private:
  /// mu(s) [B, dims] from the network's pass on `observations` (tanh of its output).
  const torch::Tensor& act(ClosedFormMlp& network, const torch::Tensor& observations,
                           ClosedFormMlp::Pass& pass, torch::Tensor& actions) const;

  ClosedFormMlp actor_, actor_target_, q1_, target_q1_;
  std::optional<ClosedFormMlp> q2_, target_q2_;  ///< none for a single critic (DDPG)
  ClosedFormMlp::Pass actor_pass_, target_actor_pass_;
  ClosedFormMlp::Pass q1_pass_, q2_pass_, target_q1_pass_, target_q2_pass_;
  torch::Tensor actions_, next_actions_;
  torch::Tensor critic_input_, target_input_, actor_input_;
  torch::Tensor d_q1_, d_q2_, d_actor_output_;
};

}  // namespace rl
