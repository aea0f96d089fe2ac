#include "agents/policy_gradient/policy_export.hpp"

#include <fmt/format.h>

#include "rl/files.hpp"
#include "rl/torch_files.hpp"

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

torch::Tensor tensor_of(const Eigen::VectorXf& values) {
  return torch::from_blob(const_cast<float*>(values.data()), {values.size()}).clone();
}

torch::jit::Module export_actor_critic_policy(const ActorCritic& network,
                                              const PolicyExportOptions& export_options) {
  const auto& options = network->options();
  const Eigen::VectorXf& low = export_options.action_low;
  const Eigen::VectorXf& high = export_options.action_high;
  torch::jit::Module module(options.continuous ? "rl.GaussianPolicy" : "rl.CategoricalPolicy");
  std::string prologue =
      "    x = obs.float()\n"
      "    if x.dim() == 1:\n"
      "        x = x.unsqueeze(0)\n";
  const auto& mean = export_options.observation_mean;
  const auto& variance = export_options.observation_variance;
  if (mean.size() > 0 || variance.size() > 0) {
    if (mean.size() != options.observation_size || variance.size() != options.observation_size) {
      throw std::invalid_argument(
          "export_actor_critic_policy: observation statistics of the wrong size");
    }
    module.register_buffer("observation_mean", tensor_of(mean));
    module.register_buffer("observation_scale",
                           tensor_of((variance.array() + 1e-8f).sqrt().matrix()));
    prologue += "    x = (x - self.observation_mean) / self.observation_scale\n";
  }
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
    module.register_buffer("action_low", tensor_of(low));
    module.register_buffer("action_high", tensor_of(high));
    script +=
        "\ndef forward(self, obs: Tensor) -> Tensor:\n"
        "    return torch.max(torch.min(self.policy_output(obs), self.action_high), "
        "self.action_low)\n";
  }
  module.define(script);
  return module;
}

void save_actor_critic_policy(const ActorCritic& network, const std::filesystem::path& path,
                              const PolicyExportOptions& options) {
  const auto module = export_actor_critic_policy(network, options);
  save_module(module, path);
}

}  // namespace rl
