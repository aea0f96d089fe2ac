#pragma once
// Independent Q-learning (Tan 1993), tabular: each agent is a Q-learner of
// its own, on its own observation and reward, and the other agents are part
// of its environment. The workshop's bonus exercise asks for it first.
//
// The table of an agent maps each observation it has seen (its exact values)
// to a row of action values, made on first sight with initial_q, so any
// multi-agent env with few distinct observations works (CoopGoal-v0, small
// Level-Based Foraging fields). With share_table every agent reads and
// writes one table: parameter sharing, which fits envs whose observations
// start with the observer itself.
//
// Hooks, as the single-agent tabular agents have them:
//   explore(agent, obs)          the behaviour policy (epsilon-greedy)
//   learn(agent, transition)     the update; Q-learning's by default:
//                                Q(o, a) += alpha (r + gamma max Q(o', .) - Q(o, a)),
//                                r alone when the episode terminated (a time
//                                limit is not terminal).

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "agents/tabular/tabular_agent.hpp"
#include "rl/multi_agent_env.hpp"

namespace rl {

class Config;

struct IqlConfig {
  /// alpha, gamma, epsilon (per episode, by default), tie_break, initial_q.
  TabularConfig tabular;
  int episodes = 20000;      ///< training episodes
  bool share_table = false;  ///< one table for every agent

  IqlConfig();
  void bind(Config& config, const std::string& prefix = "");
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// What one agent saw and did in one step.
struct AgentTransition {
  const float* observation;
  int action;
  double reward;
  const float* next_observation;
  bool terminated;
};

class IndependentQLearning {
 public:
  IndependentQLearning(int num_agents, int num_actions, int observation_size, IqlConfig config,
                       std::uint64_t seed);
  virtual ~IndependentQLearning() = default;
  IndependentQLearning(const IndependentQLearning&) = delete;
  IndependentQLearning& operator=(const IndependentQLearning&) = delete;

  /// One training episode on `env` (reset with `seed`, or continuing its
  /// stream): every agent acts with explore() and learns from each step.
  /// Returns the team's return (the sum of the agents' returns, as every
  /// multi-agent learner here counts it), the length, and whether the task
  /// terminated.
  EpisodeRecord train_episode(MultiAgentEnv& env, std::optional<std::uint64_t> seed);
  /// One greedy episode (ties broken by `rng`), as train_episode reports it.
  EpisodeRecord play_greedy(MultiAgentEnv& env, std::optional<std::uint64_t> seed, Rng& rng);

  // --- hooks ---------------------------------------------------------------
  /// The behaviour policy: epsilon-greedy on the agent's table.
  virtual int explore(int agent, const float* observation);
  /// The update from one transition; returns the TD error.
  virtual double learn(int agent, const AgentTransition& transition);

  /// The greedy action of `agent` for `observation`.
  int greedy(int agent, const float* observation, Rng& rng);
  /// The action values of `agent` for `observation` (made on first sight).
  std::vector<double>& values(int agent, const float* observation);

  double epsilon() const;
  /// The largest |TD error| that learn() returned since the last call (NaN if
  /// one was NaN), and starts the next such maximum.
  double take_max_td_error();
  std::int64_t env_steps() const { return env_steps_; }
  std::int64_t episodes_done() const { return episodes_; }
  /// Observations in the agent's table.
  std::size_t states_seen(int agent) const { return table(agent).size(); }
  const IqlConfig& config() const { return config_; }
  int num_agents() const { return num_agents_; }

  /// The tables, as text: what policy files and checkpoints hold.
  void save_tables(std::ostream& out) const;
  /// Throws std::runtime_error naming what is malformed (the agent is then as
  /// it was). `with_counters`: also take the saved step and episode counts (a
  /// policy file's; not when putting the best tables back mid-run).
  void load_tables(std::istream& in, bool with_counters = true);

 protected:
  using Table = std::unordered_map<std::string, std::vector<double>>;
  Table& table(int agent) { return tables_[config_.share_table ? 0 : agent]; }
  const Table& table(int agent) const { return tables_[config_.share_table ? 0 : agent]; }
  std::string key(const float* observation) const;

  IqlConfig config_;
  int num_agents_, num_actions_, observation_size_;
  std::vector<Table> tables_;
  Rng rng_;
  std::int64_t env_steps_ = 0, episodes_ = 0;
  double max_td_error_ = 0.0;
};

}  // namespace rl
