#pragma once
// The cooperative value learners (IQL, VDN, QMIX: TeamQConfig::mixer) with
// memory, as PyMARL and EPyMARL train them: one recurrent agent network shared
// by the agents (a ReLU layer, a GRU, a head; agents/multi_agent/
// recurrent_agent_network.hpp), trained on replayed sequences unrolled from an
// empty memory (rl/sequence_replay.hpp: whole episodes when sequence_length
// is at least the episode limit). Each step of a sampled sequence is trained
// as TeamQ trains a transition (mixed values against r + gamma mix'(Q'), the
// next actions chosen online among the valid ones: Double Q), and padding
// after a sequence's end is masked out of the loss.
//
// Acting, every env's agents carry their memory from step to step and start
// with an empty one at each episode; so do the checks and the exported policy
// (agents/multi_agent/team_policy.hpp: forward(obs, memory, masks)).
//
//   TeamQConfig config;  config.agent = "gru";
//   RecurrentTeamQ agent(agents, obs_size, actions, state_size, config, seed);
//   agent.begin(envs, seed);                                  // kSameStep envs
//   while (agent.env_steps() < config.total_steps) agent.advance(envs);
//
// The keys of TeamQConfig it reads: mixer, rnn_hidden, sequence_length,
// batch_sequences, buffer_size (in joint transitions: buffer_size /
// sequence_length sequences) and the shared ones (learning rate, gamma,
// schedule, targets, epsilon, clipping, double_q, scale_state); hidden and
// batch_size are the feed-forward TeamQ's. Hooks a subclass may replace:
// make_agent_network(), make_mixer(), explore(), compute_loss(). Checkpoints
// restore a killed run exactly, the sequences being filled and every env's
// memory too.

#include <torch/torch.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "agents/multi_agent/mixers.hpp"
#include "agents/multi_agent/recurrent_agent_network.hpp"
#include "agents/multi_agent/team_policy.hpp"
#include "agents/multi_agent/team_value_learner.hpp"
#include "rl/flat_parameters.hpp"
#include "rl/multi_agent_vector_env.hpp"
#include "rl/random.hpp"
#include "rl/sequence_replay.hpp"
#include "rl/trainee.hpp"

namespace rl {

/// The learned parts in one module: the recurrent agent network and the mixer.
class RecurrentTeamQNetworksImpl : public torch::nn::Module {
 public:
  RecurrentTeamQNetworksImpl(RecurrentAgentNetwork agent, std::shared_ptr<MixerImpl> mixer);
  RecurrentAgentNetwork agent{nullptr};
  std::shared_ptr<MixerImpl> mixer;
};
TORCH_MODULE(RecurrentTeamQNetworks);

class RecurrentTeamQ : public TeamValueLearner {
 public:
  RecurrentTeamQ(int num_agents, int observation_size, int num_actions, int state_size,
                 TeamQConfig config, std::uint64_t seed);

  /// Resets `envs` (kSameStep autoreset) with `seed` and starts collecting.
  void begin(MultiAgentVectorEnv& envs, std::uint64_t seed);
  /// One vector step: act, record each env's step in its sequence, update when due.
  void advance(MultiAgentVectorEnv& envs);

  /// The memory of `rows` agents at an episode's start: zeros [rows, the
  /// agent network's hidden width].
  torch::Tensor initial_memory(int rows);
  /// One step's values of every row, [rows, actions] (rows whole teams in
  /// agent order), carrying `memory` to after the step; no gradients.
  torch::Tensor scores(const MultiAgentEnv::Observations& observations, torch::Tensor& memory);

  // --- hooks ---------------------------------------------------------------
  /// The shared agent network: inputs [T, rows, obs + agents] -> values. The
  /// built-in export needs the built-in RecurrentAgentNetwork.
  virtual RecurrentAgentNetwork make_agent_network() const;
  /// The behaviour policy, given this step's values [rows, actions] (the
  /// memory has already moved on): epsilon-greedy among the valid actions.
  virtual std::vector<int> explore(const torch::Tensor& values,
                                   const MultiAgentEnv::ActionMasks& masks);
  /// The loss on sampled sequences: the mean squared TD error of the mixed
  /// values over their recorded steps.
  virtual torch::Tensor compute_loss(const SequenceBatch& batch);

  /// The team's greedy policy with memory, as TorchScript, atomically.
  void export_policy(const std::filesystem::path& path);
  void save_checkpoint(const std::filesystem::path& dir, const MultiAgentVectorEnv& envs,
                       const std::function<void(const std::filesystem::path&)>& extra = {});
  void load_checkpoint(const std::filesystem::path& dir, MultiAgentVectorEnv& envs);

 protected:
  void build() override;
  double update();

  RecurrentTeamQNetworks online_{nullptr}, target_{nullptr};

 private:
  /// Each env's step into its sequence; the memory of envs that ended is emptied.
  void record(const std::vector<int>& actions, const MultiAgentVectorEnv& envs);
  /// Env e's current observations, state and masks as one replay row.
  void write_row(std::vector<float>& row, int e, const MultiAgentEnv::Observations& observations,
                 const MultiAgentVectorEnv::States& states,
                 const MultiAgentEnv::ActionMasks& masks) const;

  std::optional<SequenceReplay> replay_;  ///< made in begin(): one stream per env
  std::uint64_t replay_seed_;
  torch::Tensor memory_;  ///< [envs * agents, hidden]: what the acting agents remember
  std::vector<float> next_row_, continuation_;
};

}  // namespace rl
