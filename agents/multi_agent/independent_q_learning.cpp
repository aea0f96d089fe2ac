#include "agents/multi_agent/independent_q_learning.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <istream>
#include <ostream>
#include <stdexcept>

#include "rl/config.hpp"

namespace rl {

IqlConfig::IqlConfig() {
  tabular.gamma = 0.95;
  tabular.epsilon = Schedule::linear(1.0, 0.05, 0.8, "progress");
}

void IqlConfig::bind(Config& config, const std::string& prefix) {
  tabular.bind(config, prefix);
  config.bind(prefix + "episodes", &episodes, "training episodes");
  config.bind(prefix + "share_table", &share_table, "one Q-table for every agent");
}

void IqlConfig::validate() const {
  tabular.validate();
  if (episodes < 1) throw std::invalid_argument("episodes must be at least 1");
}

IndependentQLearning::IndependentQLearning(int num_agents, int num_actions, int observation_size,
                                           IqlConfig config, std::uint64_t seed)
    : config_(std::move(config)),
      num_agents_(num_agents),
      num_actions_(num_actions),
      observation_size_(observation_size),
      tables_(static_cast<std::size_t>(config_.share_table ? 1 : num_agents)),
      rng_(derive_seed(seed, "independent q-learning")) {
  config_.validate();
  if (num_agents < 1 || num_actions < 1 || observation_size < 1) {
    throw std::invalid_argument(
        "IndependentQLearning: agents, actions and observations must be >= 1");
  }
}

std::string IndependentQLearning::key(const float* observation) const {
  return std::string(reinterpret_cast<const char*>(observation),
                     sizeof(float) * static_cast<std::size_t>(observation_size_));
}

std::vector<double>& IndependentQLearning::values(int agent, const float* observation) {
  auto [row, made] = table(agent).try_emplace(key(observation));
  if (made) row->second.assign(static_cast<std::size_t>(num_actions_), config_.tabular.initial_q);
  return row->second;
}

double IndependentQLearning::epsilon() const {
  const double progress = static_cast<double>(episodes_) / config_.episodes;
  return config_.tabular.epsilon.value(env_steps_, episodes_, progress);
}

double IndependentQLearning::take_max_td_error() {
  const double largest = max_td_error_;
  max_td_error_ = 0.0;
  return largest;
}

int IndependentQLearning::greedy(int agent, const float* observation, Rng& rng) {
  const auto& row = values(agent, observation);
  return argmax(row.data(), num_actions_, 1, config_.tabular.tie_break, rng);
}

int IndependentQLearning::explore(int agent, const float* observation) {
  if (uniform01(rng_) < epsilon()) return uniform_int(rng_, num_actions_);
  return greedy(agent, observation, rng_);
}

double IndependentQLearning::learn(int agent, const AgentTransition& t) {
  double target = t.reward;
  if (!t.terminated) {
    const auto& next = values(agent, t.next_observation);
    target += config_.tabular.gamma * *std::max_element(next.begin(), next.end());
  }
  auto& row = values(agent, t.observation);
  const double error = target - row[static_cast<std::size_t>(t.action)];
  row[static_cast<std::size_t>(t.action)] +=
      config_.tabular.alpha.value(env_steps_, episodes_,
                                  static_cast<double>(episodes_) / config_.episodes) *
      error;
  return error;
}

EpisodeRecord IndependentQLearning::train_episode(MultiAgentEnv& env,
                                                  std::optional<std::uint64_t> seed) {
  MultiAgentEnv::Observations observations = env.reset(seed);
  std::vector<int> actions(static_cast<std::size_t>(num_agents_));
  EpisodeRecord record;
  for (;;) {
    for (int i = 0; i < num_agents_; ++i) {
      actions[static_cast<std::size_t>(i)] = explore(i, observations.row(i).data());
    }
    const auto status = env.step(actions);
    ++env_steps_;
    for (int i = 0; i < num_agents_; ++i) {
      const double td_error =
          learn(i, {observations.row(i).data(), actions[static_cast<std::size_t>(i)],
                    env.rewards()[i], env.observations().row(i).data(), status.terminated});
      max_td_error_ = max_keeping_nan(max_td_error_, std::abs(td_error));
    }
    record.episode_return += env.rewards().sum();
    ++record.length;
    observations = env.observations();
    if (status.done()) {
      record.terminated = status.terminated;
      break;
    }
  }
  ++episodes_;
  return record;
}

EpisodeRecord IndependentQLearning::play_greedy(MultiAgentEnv& env,
                                                std::optional<std::uint64_t> seed, Rng& rng) {
  env.reset(seed);
  std::vector<int> actions(static_cast<std::size_t>(num_agents_));
  EpisodeRecord record;
  for (;;) {
    for (int i = 0; i < num_agents_; ++i) {
      actions[static_cast<std::size_t>(i)] = greedy(i, env.observations().row(i).data(), rng);
    }
    const auto status = env.step(actions);
    record.episode_return += env.rewards().sum();
    ++record.length;
    if (status.done()) {
      record.terminated = status.terminated;
      break;
    }
  }
  return record;
}

void IndependentQLearning::save_tables(std::ostream& out) const {
  out << "iql_tables " << tables_.size() << ' ' << observation_size_ << ' ' << num_actions_ << ' '
      << env_steps_ << ' ' << episodes_ << '\n';
  out.precision(17);
  for (const auto& t : tables_) {
    // Sorted, so that the same tables are the same text.
    std::vector<const Table::value_type*> rows;
    for (const auto& row : t) rows.push_back(&row);
    std::sort(rows.begin(), rows.end(), [](auto* a, auto* b) { return a->first < b->first; });
    out << rows.size() << '\n';
    for (const auto* row : rows) {
      std::vector<float> obs(static_cast<std::size_t>(observation_size_));
      std::memcpy(obs.data(), row->first.data(), row->first.size());
      for (float v : obs) out << v << ' ';
      for (double q : row->second) out << q << ' ';
      out << '\n';
    }
  }
}

void IndependentQLearning::load_tables(std::istream& in, bool with_counters) {
  std::string tag;
  std::size_t count = 0;
  int observation_size = 0, num_actions = 0;
  std::int64_t steps = 0, episodes = 0;
  in >> tag >> count >> observation_size >> num_actions >> steps >> episodes;
  if (!in || tag != "iql_tables") throw std::runtime_error("not an IQL tables file");
  if (count != tables_.size() || observation_size != observation_size_ ||
      num_actions != num_actions_) {
    throw std::runtime_error(fmt::format(
        "the tables are {} of observations of {} and {} actions; this agent has {} of {} and {}",
        count, observation_size, num_actions, tables_.size(), observation_size_, num_actions_));
  }
  // Into new tables first: a malformed file leaves the agent as it was.
  std::vector<Table> tables(tables_.size());
  for (auto& t : tables) {
    std::size_t rows = 0;
    in >> rows;
    for (std::size_t r = 0; r < rows && in; ++r) {
      std::vector<float> obs(static_cast<std::size_t>(observation_size_));
      for (float& v : obs) in >> v;
      std::vector<double> q(static_cast<std::size_t>(num_actions_));
      for (double& v : q) in >> v;
      t[key(obs.data())] = q;
    }
  }
  if (!in) throw std::runtime_error("the IQL tables file is cut short or malformed");
  tables_ = std::move(tables);
  if (with_counters) env_steps_ = steps, episodes_ = episodes;
}

}  // namespace rl
