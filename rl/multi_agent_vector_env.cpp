#include "rl/multi_agent_vector_env.hpp"

#include <fmt/format.h>

#include <cmath>
#include <istream>
#include <ostream>
#include <stdexcept>

#include "rl/non_finite.hpp"
#include "rl/serialize.hpp"

namespace rl {
namespace {

/// Throws NonFiniteStep for the first NaN or infinity in `values` (row r is
/// agent r's, or the one row of a global state), named `what` of env `e`.
template <class Values>
void require_finite(const Values& values, const char* what, int e, std::int64_t step) {
  for (Eigen::Index r = 0; r < values.rows(); ++r) {
    for (Eigen::Index c = 0; c < values.cols(); ++c) {
      if (std::isfinite(values(r, c))) continue;
      throw NonFiniteStep(values.rows() == 1 && values.cols() == 1
                              ? fmt::format("the {} of env {}", what, e)
                              : fmt::format("the {} of env {}, row {} column {}", what, e, r, c),
                          values(r, c), step);
    }
  }
}

}  // namespace

MultiAgentVectorEnv::MultiAgentVectorEnv(std::vector<std::unique_ptr<MultiAgentEnv>> envs,
                                         AutoReset mode)
    : envs_(std::move(envs)), mode_(mode) {
  if (envs_.empty()) throw std::invalid_argument("MultiAgentVectorEnv: no envs");
  for (const auto& env : envs_) {
    if (!env) throw std::invalid_argument("MultiAgentVectorEnv: a null env");
    if (env->num_agents() != envs_.front()->num_agents() ||
        env->observation_space().size() != envs_.front()->observation_space().size() ||
        env->action_space().n != envs_.front()->action_space().n ||
        env->state_space().size() != envs_.front()->state_space().size()) {
      throw std::invalid_argument("MultiAgentVectorEnv: the envs differ in agents or spaces");
    }
  }
  const Eigen::Index rows = static_cast<Eigen::Index>(envs_.size()) * num_agents();
  const Eigen::Index size = envs_.front()->observation_space().size();
  const Eigen::Index state_size = envs_.front()->state_space().size();
  observations_ = Observations::Zero(rows, size);
  final_observations_ = Observations::Zero(rows, size);
  states_ = States::Zero(num_envs(), state_size);
  final_states_ = States::Zero(num_envs(), state_size);
  final_masks_ = MultiAgentEnv::ActionMasks::Ones(rows, envs_.front()->action_space().n);
  rewards_ = Eigen::MatrixXd::Zero(num_envs(), num_agents());
  terminated_.assign(envs_.size(), 0);
  truncated_.assign(envs_.size(), 0);
  pending_reset_.assign(envs_.size(), 0);
  returns_.assign(envs_.size(), 0.0);
  lengths_.assign(envs_.size(), 0);
  joint_.assign(static_cast<std::size_t>(num_agents()), 0);
}

void MultiAgentVectorEnv::copy_in(int e, const MultiAgentEnv& env) {
  require_finite(env.observations(), "observations", e, steps_);
  require_finite(env.global_state().transpose(), "global state", e, steps_);
  observations_.middleRows(static_cast<Eigen::Index>(e) * num_agents(), num_agents()) =
      env.observations();
  states_.row(e) = env.global_state().transpose();
}

const MultiAgentVectorEnv::Observations& MultiAgentVectorEnv::reset(
    std::optional<std::uint64_t> seed) {
  for (int e = 0; e < num_envs(); ++e) {
    env(e).reset(seed ? std::optional<std::uint64_t>(*seed + static_cast<std::uint64_t>(e))
                      : std::nullopt);
    copy_in(e, env(e));
    returns_[static_cast<std::size_t>(e)] = 0;
    lengths_[static_cast<std::size_t>(e)] = 0;
    pending_reset_[static_cast<std::size_t>(e)] = 0;
  }
  rewards_.setZero();
  std::fill(terminated_.begin(), terminated_.end(), 0);
  std::fill(truncated_.begin(), truncated_.end(), 0);
  return observations_;
}

void MultiAgentVectorEnv::step(const std::vector<int>& actions) {
  const int agents = num_agents();
  if (static_cast<int>(actions.size()) != num_envs() * agents) {
    throw std::invalid_argument(
        fmt::format("MultiAgentVectorEnv: {} actions for {} envs of {} agents", actions.size(),
                    num_envs(), agents));
  }
  const int n_actions = envs_.front()->action_space().n;
  for (std::size_t r = 0; r < actions.size(); ++r) {  // before any env steps
    if (actions[r] < 0 || actions[r] >= n_actions) {
      throw std::invalid_argument(
          fmt::format("MultiAgentVectorEnv: env {}'s agent_{} action {} is not in Discrete({})",
                      r / static_cast<std::size_t>(agents), r % static_cast<std::size_t>(agents),
                      actions[r], n_actions));
    }
  }
  finished_.clear();
  for (int e = 0; e < num_envs(); ++e) {
    const auto k = static_cast<std::size_t>(e);
    MultiAgentEnv& single = env(e);
    if (pending_reset_[k]) {  // kNextStep: this step only resets
      single.reset();
      copy_in(e, single);
      rewards_.row(e).setZero();
      terminated_[k] = truncated_[k] = pending_reset_[k] = 0;
      continue;
    }
    std::copy(actions.begin() + e * agents, actions.begin() + (e + 1) * agents, joint_.begin());
    const auto status = single.step(joint_);
    require_finite(single.rewards().transpose(), "rewards", e, steps_);
    require_finite(single.observations(), "observations", e, steps_);
    ++steps_;
    rewards_.row(e) = single.rewards().transpose();
    terminated_[k] = status.terminated;
    truncated_[k] = status.truncated;
    returns_[k] += single.rewards().sum();
    ++lengths_[k];
    if (status.done()) {
      finished_.push_back({returns_[k], lengths_[k], status.terminated});
      returns_[k] = 0;
      lengths_[k] = 0;
    }
    if (status.done() && mode_ == AutoReset::kSameStep) {
      final_observations_.middleRows(static_cast<Eigen::Index>(e) * agents, agents) =
          single.observations();
      final_states_.row(e) = single.global_state().transpose();
      final_masks_.middleRows(static_cast<Eigen::Index>(e) * agents, agents) =
          single.action_masks();
      single.reset();
    } else if (status.done()) {
      pending_reset_[k] = 1;
    }
    copy_in(e, single);
  }
}

MultiAgentEnv::ActionMasks MultiAgentVectorEnv::action_masks() const {
  const int agents = num_agents();
  MultiAgentEnv::ActionMasks masks(static_cast<Eigen::Index>(num_envs()) * agents,
                                   envs_.front()->action_space().n);
  for (int e = 0; e < num_envs(); ++e) {
    masks.middleRows(static_cast<Eigen::Index>(e) * agents, agents) =
        envs_[static_cast<std::size_t>(e)]->action_masks();
  }
  return masks;
}

void MultiAgentVectorEnv::save(std::ostream& out) const {
  out << "multi_agent_vector_env " << num_envs() << ' ' << num_agents() << ' ' << steps_ << '\n';
  for (const auto& e : envs_) e->save(out);
  for (const auto* buffer : {&observations_, &final_observations_}) {
    for (Eigen::Index k = 0; k < buffer->size(); ++k) write_exact(out, buffer->data()[k]);
  }
  for (const auto* buffer : {&states_, &final_states_}) {
    for (Eigen::Index k = 0; k < buffer->size(); ++k) write_exact(out, buffer->data()[k]);
  }
  for (Eigen::Index k = 0; k < final_masks_.size(); ++k) out << int(final_masks_.data()[k]) << ' ';
  for (Eigen::Index k = 0; k < rewards_.size(); ++k) write_exact(out, rewards_.data()[k]);
  for (int e = 0; e < num_envs(); ++e) {
    const auto k = static_cast<std::size_t>(e);
    out << int(terminated_[k]) << ' ' << int(truncated_[k]) << ' ' << int(pending_reset_[k]) << ' ';
    write_exact(out, returns_[k]);
    out << lengths_[k] << '\n';
  }
}

void MultiAgentVectorEnv::load(std::istream& in) {
  std::string tag;
  int n = 0, agents = 0;
  in >> tag >> n >> agents >> steps_;
  if (tag != "multi_agent_vector_env" || n != num_envs() || agents != num_agents()) {
    throw std::runtime_error(fmt::format(
        "MultiAgentVectorEnv: the saved state is for {} envs of {} agents, these are {} of {}", n,
        agents, num_envs(), num_agents()));
  }
  for (auto& e : envs_) e->load(in);
  for (auto* buffer : {&observations_, &final_observations_}) {
    for (Eigen::Index k = 0; k < buffer->size(); ++k) {
      buffer->data()[k] = static_cast<float>(read_exact(in));
    }
  }
  for (auto* buffer : {&states_, &final_states_}) {
    for (Eigen::Index k = 0; k < buffer->size(); ++k) {
      buffer->data()[k] = static_cast<float>(read_exact(in));
    }
  }
  for (Eigen::Index k = 0; k < final_masks_.size(); ++k) {
    int mask = 0;
    in >> mask;
    final_masks_.data()[k] = static_cast<std::uint8_t>(mask);
  }
  for (Eigen::Index k = 0; k < rewards_.size(); ++k) rewards_.data()[k] = read_exact(in);
  for (int e = 0; e < num_envs(); ++e) {
    const auto k = static_cast<std::size_t>(e);
    int terminated = 0, truncated = 0, pending = 0;
    in >> terminated >> truncated >> pending;
    terminated_[k] = static_cast<std::uint8_t>(terminated);
    truncated_[k] = static_cast<std::uint8_t>(truncated);
    pending_reset_[k] = static_cast<std::uint8_t>(pending);
    returns_[k] = read_exact(in);
    in >> lengths_[k];
  }
  if (!in) throw std::runtime_error("MultiAgentVectorEnv: the saved state is malformed");
}

}  // namespace rl
