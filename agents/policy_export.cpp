#include "agents/policy_export.hpp"

#include <fmt/format.h>

#include "rl/files.hpp"

namespace rl {
namespace {

// TorchScript for one MLP whose layers are buffers `<prefix><i>_weight/_bias`.
std::string mlp_script(torch::jit::Module& module, const std::string& prefix,
                       const std::vector<torch::nn::Linear>& layers,
                       const std::string& activation) {
  std::string body;
  for (std::size_t i = 0; i < layers.size(); ++i) {
    const std::string name = prefix + std::to_string(i);
    module.register_buffer(name + "_weight", layers[i]->weight.detach().clone());
    module.register_buffer(name + "_bias", layers[i]->bias.detach().clone());
    const bool last = i + 1 == layers.size();
    const std::string affine =
        fmt::format("torch.matmul(x, self.{0}_weight.t()) + self.{0}_bias", name);
    body += last ? fmt::format("    return {}\n", affine)
                 : fmt::format("    x = torch.{}({})\n", activation, affine);
  }
  return body;
}

}  // namespace

torch::jit::Module export_actor_critic_policy(const ActorCritic& network,
                                              const Eigen::VectorXf& low,
                                              const Eigen::VectorXf& high) {
  const auto& options = network->options();
  torch::jit::Module module(options.continuous ? "rl.GaussianPolicy" : "rl.CategoricalPolicy");
  const std::string prologue =
      "    x = obs.float()\n"
      "    if x.dim() == 1:\n"
      "        x = x.unsqueeze(0)\n";
  std::string script = "def policy_output(self, obs: Tensor) -> Tensor:\n" + prologue +
                       mlp_script(module, "actor", network->actor_layers(), options.activation) +
                       "\ndef value(self, obs: Tensor) -> Tensor:\n" + prologue +
                       "    return self.critic_value(x).squeeze(1)\n" +
                       "\ndef critic_value(self, x: Tensor) -> Tensor:\n" +
                       mlp_script(module, "critic", network->critic_layers(), options.activation);
  if (!options.continuous) {
    script +=
        "\ndef forward(self, obs: Tensor) -> Tensor:\n"
        "    return torch.argmax(self.policy_output(obs), dim=1)\n";
  } else {
    if (low.size() != options.num_actions || high.size() != options.num_actions) {
      throw std::invalid_argument("export_actor_critic_policy: action bounds of the wrong size");
    }
    module.register_buffer("action_low",
                           torch::from_blob(const_cast<float*>(low.data()), {low.size()}).clone());
    module.register_buffer(
        "action_high", torch::from_blob(const_cast<float*>(high.data()), {high.size()}).clone());
    script +=
        "\ndef forward(self, obs: Tensor) -> Tensor:\n"
        "    return torch.max(torch.min(self.policy_output(obs), self.action_high), "
        "self.action_low)\n";
  }
  module.define(script);
  return module;
}

void save_actor_critic_policy(const ActorCritic& network, const std::filesystem::path& path,
                              const Eigen::VectorXf& low, const Eigen::VectorXf& high) {
  const auto module = export_actor_critic_policy(network, low, high);
  write_via_temporary(
      path, [&](const std::filesystem::path& temporary) { module.save(temporary.string()); });
}

}  // namespace rl
