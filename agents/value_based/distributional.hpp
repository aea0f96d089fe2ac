#pragma once
// The two distributional targets of the DQN family.
//
// C51 (Bellemare, Dabney and Munos, "A Distributional Perspective on
// Reinforcement Learning", ICML 2017, Algorithm 1): the return's distribution
// is a categorical over `atoms` equally spaced values z_0 = v_min ... z_{N-1} =
// v_max. The target r + c z_j (c = gamma^n, or 0 at a terminal) falls between
// atoms, and its probability is split between the two neighbours in
// proportion to closeness; values outside [v_min, v_max] are clipped to them.
//
// QR-DQN (Dabney, Rowland, Bellemare and Munos, "Distributional Reinforcement
// Learning with Quantile Regression", AAAI 2018): N quantiles at the midpoints
// tau_i = (2i + 1) / 2N, trained with the quantile Huber loss
//   rho(u) = |tau_i - 1{u < 0}| L_kappa(u) / kappa,  u = target_j - theta_i,
// summed over i and averaged over j (the paper's equation 10).

#include <torch/torch.h>

namespace rl {

/// N values from v_min to v_max, [N] float32.
torch::Tensor categorical_support(int atoms, double v_min, double v_max);

/// Projects the distribution `probabilities` [B, N] on the support of N atoms
/// from v_min to v_max, shifted to rewards [B] + continuations [B] * z, back
/// onto that support; [B, N], each row summing to its input row's sum.
torch::Tensor categorical_projection(const torch::Tensor& probabilities,
                                     const torch::Tensor& rewards,
                                     const torch::Tensor& continuations, double v_min,
                                     double v_max);

/// The expected value of each distribution in `logits` [..., N] on `support`.
torch::Tensor categorical_mean(const torch::Tensor& logits, const torch::Tensor& support);

/// The midpoints tau_i = (2i + 1) / 2N, [N] float32.
torch::Tensor quantile_midpoints(int quantiles);

/// The quantile Huber loss of `quantiles` [B, N] (at the midpoints) against
/// `targets` [B, M], one value per row, [B]. kappa = 0 gives the plain
/// quantile (pinball) loss.
torch::Tensor quantile_huber_loss(const torch::Tensor& quantiles, const torch::Tensor& targets,
                                  double kappa);

}  // namespace rl
