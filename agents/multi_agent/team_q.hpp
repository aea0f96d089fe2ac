#pragma once
// Value-based learners for a cooperative team, trained on one team reward (the
// sum of the agents' rewards, as EPyMARL scalarises Level-Based Foraging's).
// The agents share one Q-network (parameter sharing) whose input is the
// agent's observation and its one-hot ID, and they differ only in how the
// agents' values are mixed for the TD target (agents/multi_agent/mixers.hpp):
//   iql   independent learners: each agent's Q_i against r + gamma max Q_i'
//   vdn   Q_tot = sum_i Q_i, trained against r + gamma Q_tot'
//   qmix  Q_tot = f_s(Q_1, ..., Q_n), monotonic, from the global state
// Each agent acts epsilon-greedily among its valid actions (the env's action
// masks). The next actions of the target are chosen by the online network
// among the next state's valid actions (Double Q, van Hasselt et al. 2016) and
// valued by the target networks, which follow the online ones by Polyak
// averaging (tau) every target_update_interval env steps; an episode cut by
// its limit bootstraps, one that terminated does not.
//
// Joint transitions live in one rl::ReplayBuffer: a row holds every agent's
// observation, then the global state, then every agent's action mask (0/1),
// and the action is the joint action (multi-discrete, one per agent).
//
//   TeamQ agent(agents, obs_size, actions, state_size, config, seed);
//   agent.begin(envs, seed);                                  // kSameStep envs
//   while (agent.env_steps() < config.total_steps) agent.advance(envs);
//
// Env steps count joint steps summed over the envs. Hooks a subclass may
// replace: make_agent_network(), make_mixer(), explore(), compute_loss().
// Checkpoints restore a killed run exactly: parameters, targets, optimizer,
// replay, generators, counters and the envs.

#include <torch/torch.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "agents/multi_agent/mixers.hpp"
#include "agents/multi_agent/team_policy.hpp"
#include "agents/multi_agent/team_q_parts.hpp"
#include "agents/multi_agent/team_value_learner.hpp"
#include "agents/value_based/q_network.hpp"
#include "rl/flat_parameters.hpp"
#include "rl/multi_agent_vector_env.hpp"
#include "rl/random.hpp"
#include "rl/replay_buffer.hpp"
#include "rl/schedule.hpp"
#include "rl/trainee.hpp"

namespace rl {

class Config;

/// The learned parts in one module, so that one FlatParameters and one
/// optimizer cover the agent network and the mixer.
class TeamQNetworksImpl : public torch::nn::Module {
 public:
  TeamQNetworksImpl(QNetwork agent, std::shared_ptr<MixerImpl> mixer);
  QNetwork agent{nullptr};
  std::shared_ptr<MixerImpl> mixer;
};
TORCH_MODULE(TeamQNetworks);

class TeamQ : public TeamValueLearner {
 public:
  TeamQ(int num_agents, int observation_size, int num_actions, int state_size, TeamQConfig config,
        std::uint64_t seed);

  /// Resets `envs` (kSameStep autoreset) with `seed` and starts collecting.
  void begin(MultiAgentVectorEnv& envs, std::uint64_t seed);
  /// One vector step: act, store a joint transition per env, update when due.
  void advance(MultiAgentVectorEnv& envs);

  /// The online agent network's values, [rows, obs] -> [rows, actions], rows
  /// a whole number of teams in agent order; no gradients.
  torch::Tensor q_values(const torch::Tensor& observations);
  /// Every row's best valid action.
  std::vector<int> greedy(const MultiAgentEnv::Observations& observations,
                          const MultiAgentEnv::ActionMasks& masks);
  /// q_values() of a vector env's observations.
  torch::Tensor scores(const MultiAgentEnv::Observations& observations) {
    return q_values(observation_tensor(observations));
  }
  /// No memory: its policy is one of the current observations alone, and
  /// scores(observations, memory) leaves `memory` (undefined) as it is.
  torch::Tensor initial_memory(int /*rows*/) const { return {}; }
  torch::Tensor scores(const MultiAgentEnv::Observations& observations, torch::Tensor& /*memory*/) {
    return scores(observations);
  }

  // --- hooks ---------------------------------------------------------------
  /// The shared agent network: [rows, obs + agents] -> [rows, actions]. The
  /// built-in export needs the built-in QNetwork.
  virtual QNetwork make_agent_network() const;
  /// The behaviour policy: epsilon-greedy among the valid actions.
  virtual std::vector<int> explore(const MultiAgentEnv::Observations& observations,
                                   const MultiAgentEnv::ActionMasks& masks);
  /// The loss on one minibatch: mean squared TD error of the mixed values.
  virtual torch::Tensor compute_loss(const ReplayBatch& batch);

  /// Saves the team's greedy policy as TorchScript, atomically
  /// (agents/multi_agent/team_policy.hpp; its scores are the Q-values).
  void export_policy(const std::filesystem::path& path);

  /// A whole checkpoint into `dir`, swapped in atomically; `extra` may add files.
  void save_checkpoint(const std::filesystem::path& dir, const MultiAgentVectorEnv& envs,
                       const std::function<void(const std::filesystem::path&)>& extra = {});
  /// Restores save_checkpoint's folder (same config, same envs) in place of begin().
  void load_checkpoint(const std::filesystem::path& dir, MultiAgentVectorEnv& envs);

 protected:
  void build() override;
  double update();
  /// The agent network's input for observation rows: the observation and the
  /// one-hot ID of the agent of each row.
  torch::Tensor with_ids(const torch::Tensor& observations) const;

  TeamQNetworks online_{nullptr}, target_{nullptr};
  ReplayBuffer replay_;

 private:
  void store(const MultiAgentEnv::Observations& observations,
             const MultiAgentVectorEnv::States& states, const MultiAgentEnv::ActionMasks& masks,
             const std::vector<int>& actions, const MultiAgentVectorEnv& envs);

  std::vector<float> row_, next_row_;
  MultiAgentEnv::Observations observations_;  ///< what the agents saw before the step
  MultiAgentVectorEnv::States states_;
};

}  // namespace rl
