#include "agents/actor_critic/tanh_policy_export.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "rl/files.hpp"
#include "rl/torch_files.hpp"

namespace rl {
namespace {

torch::Tensor tensor_of(const Eigen::VectorXf& values) {
  return torch::from_blob(const_cast<float*>(values.data()), {values.size()}).clone();
}

}  // namespace

torch::jit::Module export_tanh_policy(const Mlp& network, const Box& actions) {
  const auto& layers = network->layers();
  const int dims = actions.size();
  if (layers.back()->options.out_features() < dims) {
    throw std::invalid_argument("export_tanh_policy: the actor has fewer outputs than the Box");
  }
  torch::jit::Module module("rl.TanhPolicy");
  module.register_buffer("action_center", tensor_of((actions.high + actions.low) / 2));
  module.register_buffer("action_half_range", tensor_of((actions.high - actions.low) / 2));
  std::string body =
      "    x = obs.float()\n"
      "    if x.dim() == 1:\n"
      "        x = x.unsqueeze(0)\n";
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
      "    return self.action_center + self.action_half_range * torch.tanh(x[:, :{}])\n", dims);
  module.define("def forward(self, obs: Tensor) -> Tensor:\n" + body);
  return module;
}

void save_tanh_policy(const Mlp& network, const Box& actions, const std::filesystem::path& path) {
  const auto module = export_tanh_policy(network, actions);
  save_module(module, path);
}

}  // namespace rl
