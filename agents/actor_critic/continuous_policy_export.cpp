#include "agents/actor_critic/continuous_policy_export.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "rl/files.hpp"

namespace rl {
namespace {

torch::Tensor tensor_of(const Eigen::VectorXf& values) {
  return torch::from_blob(const_cast<float*>(values.data()), {values.size()}).clone();
}

}  // namespace

torch::jit::Module export_squashed_policy(const SquashedGaussianActor& actor,
                                          const Eigen::VectorXf& low, const Eigen::VectorXf& high) {
  const int dims = actor->action_dims();
  if (low.size() != dims || high.size() != dims) {
    throw std::invalid_argument("export_squashed_policy: action bounds of the wrong size");
  }
  torch::jit::Module module("rl.SquashedGaussianPolicy");
  module.register_buffer("action_center", tensor_of((high + low) / 2));
  module.register_buffer("action_half_range", tensor_of((high - low) / 2));
  std::string body =
      "    x = obs.float()\n"
      "    if x.dim() == 1:\n"
      "        x = x.unsqueeze(0)\n";
  const auto& layers = actor->network()->layers();
  for (std::size_t i = 0; i < layers.size(); ++i) {
    const std::string name = "layer" + std::to_string(i);
    module.register_buffer(name + "_weight", layers[i]->weight.detach().clone());
    module.register_buffer(name + "_bias", layers[i]->bias.detach().clone());
    const std::string affine =
        fmt::format("torch.matmul(x, self.{0}_weight.t()) + self.{0}_bias", name);
    body += i + 1 < layers.size() ? fmt::format("    x = torch.relu({})\n", affine)
                                  : fmt::format("    x = {}\n", affine);
  }
  body += fmt::format(
      "    mean = x[:, :{}]\n"
      "    return self.action_center + self.action_half_range * torch.tanh(mean)\n",
      dims);
  module.define("def forward(self, obs: Tensor) -> Tensor:\n" + body);
  return module;
}

void save_squashed_policy(const SquashedGaussianActor& actor, const Eigen::VectorXf& low,
                          const Eigen::VectorXf& high, const std::filesystem::path& path) {
  const auto module = export_squashed_policy(actor, low, high);
  write_via_temporary(
      path, [&](const std::filesystem::path& temporary) { module.save(temporary.string()); });
}

}  // namespace rl
