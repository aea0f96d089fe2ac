#include "apps/stock_trading/position_policy.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "envs/finance/stock_trading.hpp"
#include "rl/files.hpp"
#include "rl/torch_files.hpp"

namespace rl::app::stock_trading {

void export_position_policy(const std::filesystem::path& agent_policy, bool discrete_actions,
                            const std::filesystem::path& out) {
  torch::jit::Module module("rl.StockTradingPositions");
  module.register_module("agent", rl::load_module(agent_policy));
  if (discrete_actions) {
    module.register_buffer("positions", torch::tensor({static_cast<float>(kDiscretePositions[0]),
                                                       static_cast<float>(kDiscretePositions[1]),
                                                       static_cast<float>(kDiscretePositions[2])}));
    module.define(
        "def forward(self, obs: Tensor) -> Tensor:\n"
        "    actions = self.agent.forward(obs).reshape(-1).long()\n"
        "    return self.positions.index_select(0, actions)\n");
  } else {
    module.define(
        "def forward(self, obs: Tensor) -> Tensor:\n"
        "    return torch.clamp(self.agent.forward(obs).float().reshape(-1), 0.0, 1.0)\n");
  }
  rl::save_module(module, out);
}

PositionPolicy::PositionPolicy(const std::filesystem::path& path) : path_(path) {
  module_ = rl::load_module(path);
  module_.eval();
  positions(torch::zeros({2, StockTrading<int>::kFeatures}));  // the probe
}

torch::Tensor PositionPolicy::positions(const torch::Tensor& observations) {
  torch::NoGradGuard no_grad;
  torch::Tensor output;
  try {
    output = module_.forward({observations}).toTensor().to(torch::kFloat64).reshape(-1);
  } catch (const std::exception& error) {
    throw std::runtime_error(fmt::format("{}: forward(obs[B, {}]) failed: {}", path_.string(),
                                         StockTrading<int>::kFeatures, error.what()));
  }
  if (output.size(0) != observations.size(0)) {
    throw std::runtime_error(fmt::format("{}: forward gave {} positions for {} observations",
                                         path_.string(), output.size(0), observations.size(0)));
  }
  const auto low = output.min().item<double>(), high = output.max().item<double>();
  if (!(low >= 0 && high <= 1)) {
    throw std::runtime_error(
        fmt::format("{}: forward gave a position outside [0, 1] ({} .. {}): a position policy "
                    "maps observations to the share held in the index",
                    path_.string(), low, high));
  }
  return output;
}

double PositionPolicy::operator()(const Eigen::VectorXf& observation) {
  const auto input = torch::from_blob(const_cast<float*>(observation.data()),
                                      {1, static_cast<std::int64_t>(observation.size())});
  return positions(input)[0].item<double>();
}

}  // namespace rl::app::stock_trading
