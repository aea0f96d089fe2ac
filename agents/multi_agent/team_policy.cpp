#include "agents/multi_agent/team_policy.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "agents/multi_agent/team_q_parts.hpp"
#include "agents/value_based/q_policy_export.hpp"
#include "rl/files.hpp"
#include "rl/torch_files.hpp"

namespace rl {

torch::Tensor with_agent_ids(const torch::Tensor& observations, int num_agents) {
  if (observations.size(0) % num_agents != 0) {
    throw std::invalid_argument(fmt::format("{} observation rows are not whole teams of {} agents",
                                            observations.size(0), num_agents));
  }
  const auto teams = observations.size(0) / num_agents;
  return torch::cat({observations, torch::eye(num_agents).repeat({teams, 1})}, 1);
}

std::vector<int> best_valid_actions(const torch::Tensor& scores,
                                    const MultiAgentEnv::ActionMasks& masks) {
  const auto values = scores.contiguous();
  const auto rows = values.size(0), actions = values.size(1);
  if (rows != masks.rows() || actions != masks.cols()) {
    throw std::invalid_argument("best_valid_actions: scores and masks differ in shape");
  }
  std::vector<int> best(static_cast<std::size_t>(rows));
  for (std::int64_t r = 0; r < rows; ++r) {
    const float* row = values.data_ptr<float>() + r * actions;
    int choice = -1;
    for (int a = 0; a < actions; ++a) {
      if (masks(r, a) && (choice < 0 || row[a] > row[choice])) choice = a;
    }
    // No valid action at all: action 0, which the env's rule for invalid
    // actions then handles.
    best[static_cast<std::size_t>(r)] = choice < 0 ? 0 : choice;
  }
  return best;
}

std::string TeamEvaluation::describe() const {
  switch (kind) {
    case Kind::kSampled:
      return "sampled";
    case Kind::kEpsilonGreedy:
      return fmt::format("epsilon-greedy ({})", epsilon);
    case Kind::kDeterministic:
      break;
  }
  return "greedy";
}

std::vector<int> team_actions(const torch::Tensor& scores, const MultiAgentEnv::ActionMasks& masks,
                              TeamEvaluation evaluation, Rng& rng) {
  std::vector<int> actions = best_valid_actions(scores, masks);
  if (evaluation.kind == TeamEvaluation::Kind::kDeterministic) return actions;
  if (evaluation.kind == TeamEvaluation::Kind::kEpsilonGreedy) {
    explore_among_valid(actions, masks, evaluation.epsilon, rng);
    return actions;
  }
  const auto logits = scores.contiguous();
  const auto count = static_cast<int>(logits.size(1));
  std::vector<double> weights(static_cast<std::size_t>(count));
  for (std::size_t r = 0; r < actions.size(); ++r) {
    const auto row_index = static_cast<Eigen::Index>(r);
    const float* row = logits.data_ptr<float>() + row_index * count;
    // Relative to the best valid logit, which best_valid_actions found, so
    // that exp() cannot overflow.
    const double top = row[actions[r]];
    double total = 0;
    for (int a = 0; a < count; ++a) {
      weights[static_cast<std::size_t>(a)] = masks(row_index, a) ? std::exp(row[a] - top) : 0.0;
      total += weights[static_cast<std::size_t>(a)];
    }
    if (total <= 0) continue;  // no valid action: best_valid_actions' action 0
    double draw = uniform01(rng) * total;
    for (int a = 0; a < count; ++a) {
      if (weights[static_cast<std::size_t>(a)] <= 0) continue;
      actions[r] = a;  // the last valid action takes what rounding leaves over
      draw -= weights[static_cast<std::size_t>(a)];
      if (draw < 0) break;
    }
  }
  return actions;
}

namespace {

/// _inputs(obs): the observations as float rows with each row's agent ID.
std::string inputs_method(int num_agents) {
  return fmt::format(
      "def _inputs(self, obs: Tensor) -> Tensor:\n"
      "    obs = obs.float()\n"
      "    if obs.dim() == 1:\n"
      "        obs = obs.unsqueeze(0)\n"
      "    assert obs.size(0) % {0} == 0, 'expected a whole number of teams of {0} agents'\n"
      "    return torch.cat([obs, self.ids.repeat(obs.size(0) // {0}, 1)], 1)\n",
      num_agents);
}

}  // namespace

void save_team_policy(const QNetwork& network, int num_agents, const std::filesystem::path& path) {
  torch::jit::Module module("rl.TeamPolicy");
  module.register_module("agent", export_q_policy(network));
  module.register_buffer("ids", torch::eye(num_agents));
  module.define(inputs_method(num_agents) +
                "def scores(self, obs: Tensor) -> Tensor:\n"
                "    return self.agent.q_values(self._inputs(obs))\n"
                "def forward(self, obs: Tensor, masks: Optional[Tensor] = None) -> Tensor:\n"
                "    q = self.scores(obs)\n"
                "    if masks is not None:\n"
                "        q = q.masked_fill(masks.reshape(q.shape) == 0, -3.0e38)\n"
                "    return q.argmax(1)\n");
  save_module(module, path);
}

void save_team_policy(const RecurrentAgentNetwork& network, int num_agents,
                      const std::filesystem::path& path) {
  torch::jit::Module module("rl.RecurrentTeamPolicy");
  const auto keep = [&](const std::string& name, const torch::Tensor& value) {
    module.register_buffer(name, value.detach().clone());
  };
  keep("input_weight", network->input_layer()->weight);
  keep("input_bias", network->input_layer()->bias);
  keep("weight_ih", network->weight_ih());
  keep("weight_hh", network->weight_hh());
  keep("bias_ih", network->bias_ih());
  keep("bias_hh", network->bias_hh());
  keep("head_weight", network->head()->weight);
  keep("head_bias", network->head()->bias);
  module.register_buffer("ids", torch::eye(num_agents));
  // The live agent steps with the same gru_cell, so the file acts as it does.
  module.define(
      inputs_method(num_agents) +
      fmt::format("def initial_memory(self, rows: int) -> Tensor:\n"
                  "    return torch.zeros(rows, {0})\n"
                  "def scores(self, obs: Tensor, memory: Tensor) -> Tuple[Tensor, Tensor]:\n"
                  "    x = torch.relu(torch.matmul(self._inputs(obs), self.input_weight.t()) + "
                  "self.input_bias)\n"
                  "    h = torch.gru_cell(x, memory, self.weight_ih, self.weight_hh, "
                  "self.bias_ih, self.bias_hh)\n"
                  "    return torch.matmul(h, self.head_weight.t()) + self.head_bias, h\n"
                  "def forward(self, obs: Tensor, memory: Tensor, masks: Optional[Tensor] = "
                  "None) -> Tuple[Tensor, Tensor]:\n"
                  "    q, h = self.scores(obs, memory)\n"
                  "    if masks is not None:\n"
                  "        q = q.masked_fill(masks.reshape(q.shape) == 0, -3.0e38)\n"
                  "    return q.argmax(1), h\n",
                  network->options().hidden));
  save_module(module, path);
}

torch::Tensor observation_tensor(const MultiAgentEnv::Observations& observations) {
  return torch::from_blob(const_cast<float*>(observations.data()),
                          {observations.rows(), observations.cols()});
}

torch::Tensor mask_tensor(const MultiAgentEnv::ActionMasks& masks) {
  return torch::from_blob(const_cast<std::uint8_t*>(masks.data()), {masks.rows(), masks.cols()},
                          torch::kUInt8)
      .to(torch::kBool);
}

}  // namespace rl
