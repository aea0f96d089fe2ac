#pragma once
// The trading policy a user keeps: one TorchScript file whose forward maps
// StockTrading-v0 observations [B, 7] to positions [B] in [0, 1], whichever
// agent learned it. It wraps the agent's own exported policy: a discrete
// agent's action indices become the positions {0, 0.5, 1}; a Box agent's
// actions are clipped to [0, 1].

#include <torch/script.h>

#include <Eigen/Core>
#include <filesystem>

namespace rl::app::stock_trading {

/// Writes `out` (atomically) from the agent's policy file `agent_policy`.
void export_position_policy(const std::filesystem::path& agent_policy, bool discrete_actions,
                            const std::filesystem::path& out);

/// A position policy file, checked on load with a probe batch.
class PositionPolicy {
 public:
  /// Throws std::runtime_error naming `path` if it cannot be loaded or does not
  /// map [B, 7] float32 observations to [B] positions in [0, 1].
  explicit PositionPolicy(const std::filesystem::path& path);

  /// The position for one observation.
  double operator()(const Eigen::VectorXf& observation);

 private:
  torch::Tensor positions(const torch::Tensor& observations);

  std::filesystem::path path_;
  torch::jit::Module module_;
};

}  // namespace rl::app::stock_trading
