#pragma once
// Multi-agent envs with PettingZoo's Parallel semantics, in C++: every agent
// acts at every step, and a joint step gives an observation, a reward, and the
// end of the episode for each.
//
//   env.reset(seed);                     // observations(): one row per agent
//   const auto end = env.step({2, 5});  // agent 0 plays 2, agent 1 plays 5
//   env.observations(); env.rewards();   // what each agent sees and earns
//
// The agents are "agent_0" .. "agent_{n-1}"; they share one observation space
// and one Discrete action space (agents that see less see placeholders, as
// EPyMARL pads them), so a step's observations are one row-major matrix and
// a batch of agents is one tensor. The agents live through the whole episode
// and it ends for all of them at once (as in Level-Based Foraging, SMAC and
// the MPE tasks); `terminated` and `truncated` are therefore one flag each.
// global_state() is the state a centralised critic or a mixing network sees;
// action_masks() says which actions do something now (LBF's valid actions).
//
// Like Env: reset(seed) reseeds the env's generator, reset() continues its
// stream; step() before a reset or after the end throws ResetNeeded; an action
// outside the space is std::invalid_argument. An episode limit (registered, or
// set_episode_limit) truncates, as Gymnasium's TimeLimit does.

#include <Eigen/Core>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "rl/env.hpp"
#include "rl/render/rgb_frame.hpp"
#include "rl/spaces.hpp"

namespace rl {

/// How a joint step ended the episode (for every agent at once).
struct MultiAgentStepStatus {
  bool terminated = false;  ///< the task reached a terminal state
  bool truncated = false;   ///< the episode limit cut it short
  bool done() const { return terminated || truncated; }
};

class MultiAgentEnv {
 public:
  using Observations = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  using ActionMasks = Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  virtual ~MultiAgentEnv() = default;

  const std::string& name() const { return name_; }
  void set_name(std::string name) { name_ = std::move(name); }
  int num_agents() const { return num_agents_; }
  /// PettingZoo's agent names: "agent_0", "agent_1", ...
  std::string agent_name(int agent) const;
  /// Every agent's observation space.
  const Box& observation_space() const { return observation_space_; }
  /// Every agent's action space.
  const Discrete& action_space() const { return action_space_; }
  /// The global state's space.
  const Box& state_space() const { return state_space_; }

  /// Starts an episode; observations() then holds the first observations.
  const Observations& reset(std::optional<std::uint64_t> seed = std::nullopt);
  /// Plays `actions` (one per agent); observations() and rewards() then hold
  /// the step's results.
  MultiAgentStepStatus step(const std::vector<int>& actions);

  const Observations& observations() const { return observations_; }
  /// The last step's reward of each agent (zeros after a reset).
  const Eigen::VectorXd& rewards() const { return rewards_; }
  /// The state a centralised critic or mixer sees, now.
  virtual Eigen::VectorXf global_state() const = 0;
  /// masks(i, a) = 1 where action a does something for agent i now; all ones
  /// unless the env says otherwise.
  virtual ActionMasks action_masks() const;

  /// The episode limit, if any.
  std::optional<int> episode_limit() const { return limit_; }
  /// Truncates episodes after `steps` joint steps (0: no limit).
  void set_episode_limit(int steps);
  /// Joint steps since the reset.
  int elapsed_steps() const { return elapsed_; }
  bool needs_reset() const { return needs_reset_; }

  /// The env now as a picture (Gymnasium's render_mode="rgb_array"); drawn
  /// only when asked. Throws NotSupported for an env that does not draw.
  virtual RgbFrame render() const;
  /// Frames a second a video of the env plays at: 4, a grid's moves readable.
  virtual int render_fps() const { return 4; }

  /// The physical state, for tests and replays (positions, levels, ...).
  virtual std::vector<double> state() const;
  /// Overwrites the physical state after a reset; throws if it is invalid.
  virtual void set_state(const std::vector<double>& state);

  /// Everything that decides what the env does next, for checkpoints.
  void save(std::ostream& out) const;
  void load(std::istream& in);

 protected:
  MultiAgentEnv(std::string name, int num_agents, Box observation_space, int num_actions,
                Box state_space);

  /// Starts an episode, writing each agent's observation into `out`.
  virtual void do_reset(std::optional<std::uint64_t> seed, Observations& out) = 0;
  /// Plays valid actions, writing the observations into `out` and each
  /// agent's reward into `rewards` (zeroed before the call); returns whether
  /// the task reached a terminal state.
  virtual bool do_step(const std::vector<int>& actions, Observations& out,
                       Eigen::VectorXd& rewards) = 0;
  /// The env's own part of save() / load().
  virtual void save_state(std::ostream& out) const;
  virtual void load_state(std::istream& in);

  NotSupported unsupported(const std::string& what) const;
  /// The observations, for an env whose set_state() must rewrite them.
  Observations& observation_buffer() { return observations_; }

 private:
  std::string name_;
  int num_agents_;
  Box observation_space_;
  Discrete action_space_;
  Box state_space_;
  Observations observations_;
  Eigen::VectorXd rewards_;
  std::optional<int> limit_;
  int elapsed_ = 0;
  bool needs_reset_ = true;
};

}  // namespace rl
