#pragma once
// What the cooperative value learners share, the feed-forward TeamQ
// (agents/multi_agent/team_q.hpp) and RecurrentTeamQ with memory
// (recurrent_team_q.hpp): their config, and a base holding what they keep
// alike — the online and target parameters (agent network and mixer as one
// flat tensor), Adam, the exploration schedule and generators, the counters,
// when updates are due, the mixer's view of the state, the evaluation mode,
// metrics, and the common part of their checkpoints.

#include <torch/torch.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "agents/multi_agent/team_policy.hpp"
#include "agents/multi_agent/team_q_parts.hpp"
#include "rl/flat_parameters.hpp"
#include "rl/multi_agent_vector_env.hpp"
#include "rl/random.hpp"
#include "rl/schedule.hpp"
#include "rl/trainee.hpp"

namespace rl {

class Config;

struct TeamQConfig {
  std::string mixer = "qmix";  ///< iql | vdn | qmix
  /// The shared agent network: mlp (TeamQ) or gru (RecurrentTeamQ, with memory).
  std::string agent = "mlp";
  std::vector<int> hidden = {64, 64};  ///< mlp: the shared agent network's ReLU layers
  int rnn_hidden = 64;                 ///< gru: the ReLU layer's and the GRU's width
  /// gru: steps per replayed sequence (a whole episode when it is at least the
  /// episode limit; a longer episode continues in a new sequence).
  int sequence_length = 50;
  int batch_sequences = 32;     ///< gru: sequences per update (batch_size is mlp's)
  int mixing_embed = 32;        ///< QMIX's mixing layer width
  int hypernet_hidden = 64;     ///< QMIX's hypernetworks' hidden width
  double learning_rate = 5e-4;  ///< Adam's step size
  double gamma = 0.99;
  int batch_size = 128;  ///< mlp: joint transitions per update
  /// Replay capacity in joint transitions (gru: buffer_size / sequence_length
  /// sequences).
  std::int64_t buffer_size = 100000;
  std::int64_t total_steps = 500000;  ///< joint env steps, summed over the envs
  std::int64_t learning_starts = 5000;
  int train_freq = 8;                       ///< env steps between rounds of updates
  int gradient_steps = 1;                   ///< updates per round
  std::int64_t target_update_interval = 8;  ///< env steps between target updates
  double tau = 0.01;  ///< target <- tau * online + (1 - tau) * target; 1 = copy
  Schedule epsilon = Schedule::linear(1.0, 0.05, 100000, "step");
  double max_grad_norm = 10.0;  ///< clip the gradient's global norm; 0 = off
  /// Checks and the shipped policy's evaluation act epsilon-greedily with
  /// this epsilon; 0 = greedy (EPyMARL's default; its benchmark paper used 0.05).
  double evaluation_epsilon = 0.0;
  bool double_q = true;
  /// The mixer sees the global state mapped to [-1, 1] by its space's finite
  /// bounds: QMIX's hypernetworks multiply by the state, and on raw grid
  /// coordinates (up to 7 on an 8x8 field) its values diverge.
  bool scale_state = true;

  void bind(Config& config, const std::string& prefix = "");
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

class TeamValueLearner {
 public:
  /// `name` (the class's) prefixes error messages; `agent` is the agent
  /// network the class trains (config.agent must name it).
  TeamValueLearner(int num_agents, int observation_size, int num_actions, int state_size,
                   TeamQConfig config, std::uint64_t seed, std::string name,
                   const std::string& agent);
  virtual ~TeamValueLearner() = default;
  TeamValueLearner(const TeamValueLearner&) = delete;
  TeamValueLearner& operator=(const TeamValueLearner&) = delete;

  /// Episodes that ended in the last advance(); returns are the team's.
  const std::vector<EpisodeRecord>& finished_episodes() const { return finished_; }
  std::int64_t budget() const { return config_.total_steps; }
  /// epsilon, the last loss and mean Q, for progress.csv and TensorBoard.
  std::vector<Metric> metrics() const;
  /// Its policy changes with every update, within a training episode.
  static constexpr bool kChecksEachEpisode = true;
  /// Greedy, or epsilon-greedy with config.evaluation_epsilon (EPyMARL's
  /// benchmark evaluated its value-based learners with 0.05).
  TeamEvaluation evaluation() const {
    return TeamEvaluation::epsilon_greedy(config_.evaluation_epsilon);
  }

  std::int64_t env_steps() const { return env_steps_; }
  std::int64_t updates() const { return updates_; }
  double progress() const;
  double epsilon() const;
  double last_loss() const { return last_loss_; }
  /// The mean of the batch's mixed values at the last update (Q_tot, or the
  /// agents' values for iql): what diagnostics compare with the returns.
  double last_mean_q() const { return last_mean_q_; }
  const TeamQConfig& config() const { return config_; }
  int num_agents() const { return agents_; }
  /// All learned parameters (the agent network and the mixer) as one tensor.
  FlatParameters& parameters();
  /// A copy of parameters(), and putting one back (the best policy seen).
  torch::Tensor parameters_snapshot() { return parameters().snapshot(); }
  void restore_parameters(const torch::Tensor& snapshot) { parameters().restore(snapshot); }

  /// Hook: the mixer (built-in: the one config.mixer names), whichever agent
  /// network it mixes.
  virtual std::shared_ptr<MixerImpl> make_mixer() const;

 protected:
  /// Builds the networks on first use (the hooks are virtual) and hands them
  /// to adopt_networks(); again after a build that failed.
  virtual void build() = 0;
  /// Flattens both networks' parameters, copies online into target and makes
  /// Adam over the online ones.
  void adopt_networks(torch::nn::Module& online, torch::nn::Module& target);
  /// begin()'s checks and set-up: the envs' sizes, the networks, the state's scaling.
  void prepare(const MultiAgentVectorEnv& envs);
  /// One gradient step down `loss` (clipped to max_grad_norm); its value.
  double descend(const torch::Tensor& loss);
  /// After a vector step: counts its env steps, runs the updates that are due
  /// (`update` returns the loss) and the target update.
  void after_step(const MultiAgentVectorEnv& envs, const std::function<double()>& update);
  /// The states [..., state] as the mixer sees them (scale_state).
  torch::Tensor mixer_states(const torch::Tensor& states) const { return state_scaling_(states); }

  /// A checkpoint: the learner's state, the envs and the target under `tag`,
  /// then what `files` writes into the folder.
  void write_checkpoint(const std::filesystem::path& dir, const std::string& tag,
                        const MultiAgentVectorEnv& envs,
                        const std::function<void(const std::filesystem::path&)>& files);
  /// Reads write_checkpoint()'s common part back (after prepare()); throws
  /// naming the folder if it is another learner's or malformed.
  void read_checkpoint(const std::filesystem::path& dir, const std::string& tag,
                       MultiAgentVectorEnv& envs);

  TeamQConfig config_;
  std::string name_;
  int agents_, observation_size_, actions_, state_size_;
  std::optional<FlatParameters> online_flat_, target_flat_;
  std::unique_ptr<torch::optim::Adam> optimizer_;
  Rng rng_;  ///< exploration
  at::Generator generator_;
  /// What metrics() reports; a compute_loss() of a subclass sets the mean Q.
  double last_loss_ = 0, last_mean_q_ = 0;
  std::vector<EpisodeRecord> finished_;
  bool begun_ = false;

 private:
  std::int64_t env_steps_ = 0, updates_ = 0;
  UpdateClock clock_;
  StateScaling state_scaling_;
};

}  // namespace rl
