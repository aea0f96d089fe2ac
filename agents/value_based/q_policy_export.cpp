#include "agents/value_based/q_policy_export.hpp"

#include <fmt/format.h>

#include "rl/files.hpp"
#include "rl/torch_files.hpp"

namespace rl {

torch::jit::Module export_q_policy(const QNetwork& network) {
  torch::jit::Module module("rl.QPolicy");
  auto add_layer = [&](const std::string& name, const torch::nn::Linear& layer) {
    module.register_buffer(name + "_weight", layer->weight.detach().clone());
    module.register_buffer(name + "_bias", layer->bias.detach().clone());
  };
  std::string body =
      "    x = obs.float()\n"
      "    if x.dim() == 1:\n"
      "        x = x.unsqueeze(0)\n";
  const auto hidden = network->hidden_layers();
  for (std::size_t i = 0; i < hidden.size(); ++i) {
    const std::string name = "hidden" + std::to_string(i);
    add_layer(name, hidden[i]);
    body += fmt::format(
        "    x = torch.relu(torch.matmul(x, self.{0}_weight.t()) + self.{0}_bias)\n", name);
  }
  const auto& options = network->options();
  add_layer("head", network->head());
  body += "    q = torch.matmul(x, self.head_weight.t()) + self.head_bias\n";
  const bool distributional = options.distribution != ValueDistribution::kExpected;
  if (distributional) {
    body += fmt::format("    q = q.view(-1, {}, {})\n", options.num_actions, options.atoms);
  }
  if (options.dueling) {
    add_layer("value", network->value());
    body += "    v = torch.matmul(x, self.value_weight.t()) + self.value_bias\n";
    if (distributional) body += "    v = v.unsqueeze(1)\n";
    body += "    q = v + q - q.mean(dim=1, keepdim=True)\n";
  }
  if (options.distribution == ValueDistribution::kCategorical) {
    module.register_buffer("support", network->support().clone());
    body += "    q = (torch.softmax(q, dim=2) * self.support).sum(dim=2)\n";
  } else if (options.distribution == ValueDistribution::kQuantile) {
    body += "    q = q.mean(dim=2)\n";
  }
  module.define("def q_values(self, obs: Tensor) -> Tensor:\n" + body +
                "    return q\n"
                "\n"
                "def forward(self, obs: Tensor) -> Tensor:\n"
                "    return torch.argmax(self.q_values(obs), dim=1)\n");
  return module;
}

void save_q_policy(const QNetwork& network, const std::filesystem::path& path) {
  const auto module = export_q_policy(network);
  save_module(module, path);
}

}  // namespace rl
