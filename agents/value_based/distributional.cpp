#include "agents/value_based/distributional.hpp"

#include <stdexcept>

namespace rl {

torch::Tensor categorical_support(int atoms, double v_min, double v_max) {
  if (atoms < 2 || !(v_min < v_max)) {
    throw std::invalid_argument("categorical_support: needs atoms >= 2 and v_min < v_max");
  }
  return torch::linspace(v_min, v_max, atoms, torch::kFloat32);
}

torch::Tensor categorical_projection(const torch::Tensor& probabilities,
                                     const torch::Tensor& rewards,
                                     const torch::Tensor& continuations, double v_min,
                                     double v_max) {
  const auto atoms = probabilities.size(1);
  const auto support = categorical_support(static_cast<int>(atoms), v_min, v_max);
  const double delta = (v_max - v_min) / static_cast<double>(atoms - 1);
  const auto shifted = (rewards.unsqueeze(1) + continuations.unsqueeze(1) * support.unsqueeze(0))
                           .clamp(v_min, v_max);
  // Clamped again: rounding can put v_max's position a hair past the last atom.
  const auto position = ((shifted - v_min) / delta).clamp(0, static_cast<double>(atoms - 1));
  const auto lower = position.floor();
  const auto upper = position.ceil();
  // On an atom exactly (lower == upper) the whole probability goes to it.
  const auto lower_share =
      probabilities * (upper - position + (lower == upper).to(torch::kFloat32));
  const auto upper_share = probabilities * (position - lower);
  auto projected = torch::zeros_like(probabilities);
  projected.scatter_add_(1, lower.to(torch::kLong), lower_share);
  projected.scatter_add_(1, upper.to(torch::kLong), upper_share);
  return projected;
}

torch::Tensor categorical_mean(const torch::Tensor& logits, const torch::Tensor& support) {
  return (torch::softmax(logits, -1) * support).sum(-1);
}

torch::Tensor quantile_midpoints(int quantiles) {
  if (quantiles < 1) throw std::invalid_argument("quantile_midpoints: needs quantiles >= 1");
  return (torch::arange(quantiles, torch::kFloat32) * 2 + 1) / (2.0 * quantiles);
}

torch::Tensor quantile_huber_loss(const torch::Tensor& quantiles, const torch::Tensor& targets,
                                  double kappa) {
  if (quantiles.dim() != 2 || targets.dim() != 2 || quantiles.size(0) != targets.size(0)) {
    throw std::invalid_argument("quantile_huber_loss: needs quantiles [B, N] and targets [B, M]");
  }
  const auto tau = quantile_midpoints(static_cast<int>(quantiles.size(1))).view({1, -1, 1});
  const auto u = targets.unsqueeze(1) - quantiles.unsqueeze(2);  // [B, N, M]
  const auto below = (u < 0).to(torch::kFloat32);
  torch::Tensor scaled;
  if (kappa > 0) {
    const auto size = u.abs();
    const auto huber = torch::where(size <= kappa, 0.5 * u * u, kappa * (size - 0.5 * kappa));
    scaled = huber / kappa;
  } else {
    scaled = u.abs();
  }
  return ((tau - below).abs() * scaled).mean(2).sum(1);
}

}  // namespace rl
