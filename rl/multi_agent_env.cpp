#include "rl/multi_agent_env.hpp"

#include <fmt/format.h>

#include <istream>
#include <ostream>
#include <stdexcept>

namespace rl {

MultiAgentEnv::MultiAgentEnv(std::string name, int num_agents, Box observation_space,
                             int num_actions, Box state_space)
    : name_(std::move(name)),
      num_agents_(num_agents),
      observation_space_(std::move(observation_space)),
      action_space_(num_actions),
      state_space_(std::move(state_space)) {
  if (num_agents < 1) {
    throw std::invalid_argument(
        fmt::format("{}: needs at least one agent, got {}", name_, num_agents));
  }
  observations_ = Observations::Zero(num_agents, observation_space_.size());
  rewards_ = Eigen::VectorXd::Zero(num_agents);
}

std::string MultiAgentEnv::agent_name(int agent) const {
  if (agent < 0 || agent >= num_agents_) {
    throw std::out_of_range(fmt::format("{} has no agent {}", name_, agent));
  }
  return "agent_" + std::to_string(agent);
}

const MultiAgentEnv::Observations& MultiAgentEnv::reset(std::optional<std::uint64_t> seed) {
  do_reset(seed, observations_);
  rewards_.setZero();
  elapsed_ = 0;
  needs_reset_ = false;
  return observations_;
}

MultiAgentStepStatus MultiAgentEnv::step(const std::vector<int>& actions) {
  if (needs_reset_) {
    throw ResetNeeded(name_ + ": step() before reset() or after the episode ended");
  }
  if (static_cast<int>(actions.size()) != num_agents_) {
    throw std::invalid_argument(
        fmt::format("{}: {} actions for {} agents", name_, actions.size(), num_agents_));
  }
  for (int i = 0; i < num_agents_; ++i) {
    if (actions[static_cast<std::size_t>(i)] < 0 ||
        actions[static_cast<std::size_t>(i)] >= action_space_.n) {
      throw std::invalid_argument(fmt::format("{}: agent_{}'s action {} is not in Discrete({})",
                                              name_, i, actions[static_cast<std::size_t>(i)],
                                              action_space_.n));
    }
  }
  rewards_.setZero();
  MultiAgentStepStatus status;
  status.terminated = do_step(actions, observations_, rewards_);
  ++elapsed_;
  status.truncated = !status.terminated && limit_ && elapsed_ >= *limit_;
  needs_reset_ = status.done();
  return status;
}

MultiAgentEnv::ActionMasks MultiAgentEnv::action_masks() const {
  return ActionMasks::Ones(num_agents_, action_space_.n);
}

void MultiAgentEnv::set_episode_limit(int steps) {
  if (steps < 0) throw std::invalid_argument(name_ + ": an episode limit cannot be negative");
  limit_ = steps > 0 ? std::optional<int>(steps) : std::nullopt;
}

RgbFrame MultiAgentEnv::render() const { throw unsupported("render()"); }

std::vector<double> MultiAgentEnv::state() const { throw unsupported("state()"); }

void MultiAgentEnv::set_state(const std::vector<double>&) { throw unsupported("set_state()"); }

void MultiAgentEnv::save_state(std::ostream&) const { throw unsupported("save()"); }

void MultiAgentEnv::load_state(std::istream&) { throw unsupported("load()"); }

NotSupported MultiAgentEnv::unsupported(const std::string& what) const {
  return NotSupported(name_ + " does not support " + what);
}

void MultiAgentEnv::save(std::ostream& out) const {
  out << "multi_agent_env " << elapsed_ << ' ' << needs_reset_ << ' ' << limit_.value_or(0) << '\n';
  out.precision(17);
  for (Eigen::Index i = 0; i < observations_.size(); ++i) out << observations_.data()[i] << ' ';
  for (Eigen::Index i = 0; i < rewards_.size(); ++i) out << rewards_[i] << ' ';
  out << '\n';
  save_state(out);
}

void MultiAgentEnv::load(std::istream& in) {
  std::string tag;
  int limit = 0;
  in >> tag >> elapsed_ >> needs_reset_ >> limit;
  if (!in || tag != "multi_agent_env") {
    throw std::runtime_error(name_ + ": the saved env state is malformed");
  }
  limit_ = limit > 0 ? std::optional<int>(limit) : std::nullopt;
  for (Eigen::Index i = 0; i < observations_.size(); ++i) in >> observations_.data()[i];
  for (Eigen::Index i = 0; i < rewards_.size(); ++i) in >> rewards_[i];
  load_state(in);
  if (!in) throw std::runtime_error(name_ + ": the saved env state is malformed");
}

}  // namespace rl
