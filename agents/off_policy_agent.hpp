#pragma once
// What every off-policy agent shares (DQN now; SAC, TD3 and Rainbow build on
// it): a replay buffer filled from vector envs, optionally through n-step
// returns, and the cadence of its updates, counted in env steps summed over
// all envs:
//
//   agent.begin(envs, seed);
//   while (agent.env_steps() < total) agent.step(envs);   // act, store, learn
//
// step() asks explore() for one action per env, steps the envs, stores the
// transitions, then runs update() gradient_steps times every train_freq env
// steps from learning_starts on, and calls after_updates() (target networks).
// A derived agent writes those three hooks, builds its networks in prepare(),
// and saves what it owns with save_learner() / load_learner(); the base saves
// the replay buffer, the counters, the exploration generator, the n-step
// queues and the envs. tests/agents/off_policy_agent_test.cpp drives a
// minimal subclass.

#include <torch/torch.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "rl/n_step.hpp"
#include "rl/random.hpp"
#include "rl/replay_buffer.hpp"
#include "rl/vector_env.hpp"

namespace rl {

class Config;

/// The replay and update cadence of an off-policy agent; steps count env
/// steps summed over all envs.
struct OffPolicyConfig {
  std::int64_t total_steps = 50000;     ///< the run's length (for annealing)
  double gamma = 0.99;                  ///< discount
  std::int64_t buffer_size = 50000;     ///< replay capacity, transitions
  int batch_size = 64;                  ///< transitions per gradient step
  std::int64_t learning_starts = 1000;  ///< env steps before the first update
  int train_freq = 4;                   ///< env steps between rounds of updates
  int gradient_steps = 1;               ///< updates per round
  int n_step = 1;                       ///< returns over n steps (discrete actions only)
  bool prioritized = false;             ///< prioritized replay (proportional)
  double prioritized_alpha = 0.6;       ///< priority exponent
  double prioritized_beta = 0.4;        ///< importance-weight exponent at the start, annealed to 1

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
  void bind(Config& config, const std::string& prefix = "");
};

template <class Act>
class OffPolicyAgent {
 public:
  virtual ~OffPolicyAgent() = default;
  OffPolicyAgent(const OffPolicyAgent&) = delete;
  OffPolicyAgent& operator=(const OffPolicyAgent&) = delete;

  /// Resets `env` with `seed` and starts collecting from it.
  void begin(VectorEnv<Act>& env, std::uint64_t seed);
  /// One vector step: choose actions, step `env`, store the transitions, then
  /// run the updates that are due and after_updates().
  void step(VectorEnv<Act>& env);

  // --- hooks -------------------------------------------------------------------
  /// The behaviour policy for a batch of observations [B, obs...].
  virtual std::vector<Act> explore(const torch::Tensor& observations) = 0;
  /// One gradient step on a minibatch sampled from replay(); returns the loss.
  virtual double update() = 0;
  /// After each vector step's updates, with env_steps() already counted
  /// (target-network updates); nothing by default.
  virtual void after_updates() {}
  /// After the step in which env `env_index`'s episode ended (terminated or
  /// truncated), before that step's updates (exploration state kept per
  /// episode); nothing by default.
  virtual void on_episode_end(int env_index) { static_cast<void>(env_index); }

  /// How far through total_steps the run is, 0 to 1.
  double progress() const;
  std::int64_t env_steps() const { return env_steps_; }
  std::int64_t updates() const { return updates_; }
  ReplayBuffer& replay() { return replay_; }
  const ReplayBuffer& replay() const { return replay_; }
  const OffPolicyConfig& off_policy_config() const { return config_; }

  /// Everything a killed run needs to continue exactly as if it had not been
  /// stopped: the learner's own state (save_learner()), the replay buffer, the
  /// counters, the exploration generator, the held n-step transitions and the
  /// state of every env in `env`. Written into a temporary folder that then
  /// replaces `dir`, so `dir` is always one whole checkpoint; `extra` may write
  /// more files (a caller's own state) into the new folder first.
  void save_checkpoint(const std::filesystem::path& dir, const VectorEnv<Act>& env,
                       const std::function<void(const std::filesystem::path&)>& extra = {}) const;
  /// Restores save_checkpoint's folder into this agent (built with the same
  /// config) and `env` (the same kind and number of envs); call it instead of begin().
  void load_checkpoint(const std::filesystem::path& dir, VectorEnv<Act>& env);

 protected:
  /// `observation_shape` and `actions` shape the replay buffer; `name` tags the
  /// checkpoint and names the generators derived from `seed` ("dqn").
  OffPolicyAgent(std::vector<int> observation_shape, ActionSpec actions, OffPolicyConfig config,
                 std::uint64_t seed, std::string name);

  /// Builds what the learner needs before its first step (networks,
  /// optimizers); called by begin() and load_checkpoint(). Throws if `env`'s
  /// spaces are not the agent's.
  virtual void prepare(const VectorEnv<Act>& env) = 0;
  /// Writes the learner's files into `folder` and its numbers into `state`
  /// (one line of state.txt, read back by load_learner in the same order).
  virtual void save_learner(const std::filesystem::path& folder, std::ostream& state) const = 0;
  virtual void load_learner(const std::filesystem::path& folder, std::istream& state) = 0;

  /// Counts an update; derived agents call it from update().
  void count_update() { ++updates_; }

  Rng rng_;  ///< exploration (the derived agent's draws)

 private:
  void store(VectorEnv<Act>& env);

  OffPolicyConfig config_;
  std::string name_;
  int observation_size_;  ///< floats per observation
  ReplayBuffer replay_;
  std::optional<NStepAccumulator> n_step_;
  typename VectorEnv<Act>::Observations previous_observations_;
  std::vector<Act> last_actions_;
  std::int64_t env_steps_ = 0;
  std::int64_t updates_ = 0;
  std::int64_t next_train_ = 0;
};

extern template class OffPolicyAgent<int>;
extern template class OffPolicyAgent<Eigen::VectorXf>;

}  // namespace rl
