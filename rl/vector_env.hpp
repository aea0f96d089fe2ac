#pragma once
// A synchronous vector env: N copies of an env stepped in one call, their
// observations in one contiguous row-major buffer (N x obs_size floats) that a
// deep agent wraps as a tensor without copying (torch::from_blob on data()). A
// shaped Box observation (an image of shape (C, H, W), say) is one row of
// C * H * W floats in row-major order, so the buffer is also the [N, C, H, W]
// batch: torch::from_blob(data(), {N, C, H, W}) with the sizes of
// observation_shape().
//
// `Act` is the single env's action type: int (Discrete), Eigen::VectorXi
// (MultiDiscrete) or Eigen::VectorXf (Box).
//
// Autoreset (Gymnasium 1.x vector envs), chosen at construction:
// - kNextStep (Gymnasium's default): the step that ends an episode returns its
//   last observation; the *next* step ignores that env's action, resets it and
//   returns the first observation with reward 0 and both flags false.
// - kSameStep: the step that ends an episode resets the env at once and returns
//   the new episode's first observation; the last observation of the old one is
//   kept in final_observations(). This is what replay-based agents want: the
//   transition (obs, action, reward, final obs) is complete in one step.
// Either way a truncated episode is not a terminal state: bootstrap from its
// final observation.
//
// Every observation and reward is checked to be finite as it arrives: a NaN or
// an infinity throws NonFiniteStep (rl/non_finite.hpp) naming it, the env and
// the step.

#include <Eigen/Core>
#include <cmath>
#include <istream>
#include <memory>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "rl/env.hpp"
#include "rl/non_finite.hpp"
#include "rl/serialize.hpp"
#include "rl/wrappers.hpp"

namespace rl {

enum class AutoReset { kNextStep, kSameStep };

template <class Act>
class VectorEnv {
 public:
  using Single = Env<Eigen::VectorXf, Act>;
  /// N x obs_size, row-major: row i is env i's observation, rows contiguous.
  using Observations = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  VectorEnv(std::vector<std::unique_ptr<Single>> envs, AutoReset mode);

  int num_envs() const { return static_cast<int>(envs_.size()); }
  /// Floats per observation: the product of observation_shape().
  int observation_size() const { return static_cast<int>(observations_.cols()); }
  /// The single env's observation shape, e.g. {4} or {4, 10, 10}.
  const std::vector<int>& observation_shape() const {
    return std::get<Box>(single_observation_space()).shape;
  }
  AutoReset mode() const { return mode_; }
  const Space& single_action_space() const { return envs_.front()->action_space(); }
  const Space& single_observation_space() const { return envs_.front()->observation_space(); }
  Single& env(int i) { return *envs_[static_cast<std::size_t>(i)]; }

  /// Resets every env; env i with `seed + i` when a seed is given.
  const Observations& reset(std::optional<std::uint64_t> seed = std::nullopt);
  /// Steps env i with actions[i] (autoresetting as the mode says).
  void step(const std::vector<Act>& actions);

  const Observations& observations() const { return observations_; }
  /// kSameStep: row i holds env i's last observation where done(i) this step.
  const Observations& final_observations() const { return final_observations_; }
  const Eigen::VectorXf& rewards() const { return rewards_; }
  bool terminated(int i) const { return terminated_[static_cast<std::size_t>(i)] != 0; }
  bool truncated(int i) const { return truncated_[static_cast<std::size_t>(i)] != 0; }
  bool done(int i) const { return terminated(i) || truncated(i); }
  /// 1 where env i terminated this step: contiguous, for tensors.
  const std::vector<std::uint8_t>& terminated_flags() const { return terminated_; }
  const std::vector<std::uint8_t>& truncated_flags() const { return truncated_; }

  /// Episodes that ended during the last step() call.
  const std::vector<EpisodeRecord>& finished_episodes() const { return finished_; }
  /// Env steps taken so far (N per step, autoreset steps excluded).
  std::int64_t total_steps() const { return total_steps_; }

  /// Every env's state and the buffers, exactly (see AnyEnv::save).
  void save(std::ostream& out) const;
  /// Restores what save() wrote into envs of the same kind and number.
  void load(std::istream& in);

 private:
  Eigen::Map<Eigen::VectorXf> row(Observations& buffer, int i) {
    return {buffer.data() + static_cast<Eigen::Index>(i) * buffer.cols(), buffer.cols()};
  }
  /// Throws NonFiniteStep unless env i's observation and `reward` are finite.
  void require_finite(int i, double reward) const {
    const float* observation =
        observations_.data() + static_cast<Eigen::Index>(i) * observations_.cols();
    for (Eigen::Index j = 0; j < observations_.cols(); ++j) {
      if (!std::isfinite(observation[j])) {
        throw NonFiniteStep("observation[" + std::to_string(j) + "] of env " + std::to_string(i),
                            observation[j], total_steps_);
      }
    }
    if (!std::isfinite(reward)) {
      throw NonFiniteStep("the reward of env " + std::to_string(i), reward, total_steps_);
    }
  }

  std::vector<std::unique_ptr<Single>> envs_;
  AutoReset mode_;
  Observations observations_;
  Observations final_observations_;
  Eigen::VectorXf rewards_;
  std::vector<std::uint8_t> terminated_, truncated_;
  std::vector<std::uint8_t> pending_reset_;  // kNextStep: reset on the next step
  std::vector<EpisodeRecord> running_;
  std::vector<EpisodeRecord> finished_;
  std::int64_t total_steps_ = 0;
};

template <class Act>
VectorEnv<Act>::VectorEnv(std::vector<std::unique_ptr<Single>> envs, AutoReset mode)
    : envs_(std::move(envs)), mode_(mode) {
  if (envs_.empty()) throw std::invalid_argument("VectorEnv: needs at least one env");
  for (std::size_t i = 0; i < envs_.size(); ++i) {
    if (!envs_[i]) throw std::invalid_argument("VectorEnv: env " + std::to_string(i) + " is null");
    const Space& space = envs_[i]->observation_space();
    const Box* box = std::get_if<Box>(&space);
    if (box == nullptr) {
      throw std::invalid_argument("VectorEnv: observations must be a Box, env " +
                                  std::to_string(i) + " has " + describe(space));
    }
    const Box& first = std::get<Box>(envs_.front()->observation_space());
    if (box->shape != first.shape) {
      throw std::invalid_argument(
          "VectorEnv: every env must have the same observation shape; env " + std::to_string(i) +
          " has " + describe(space) + ", env 0 has " + describe(first));
    }
  }
  const int size = std::get<Box>(envs_.front()->observation_space()).size();
  const auto n = envs_.size();
  observations_ = Observations::Zero(static_cast<Eigen::Index>(n), size);
  final_observations_ = observations_;
  rewards_ = Eigen::VectorXf::Zero(static_cast<Eigen::Index>(n));
  terminated_.assign(n, 0);
  truncated_.assign(n, 0);
  pending_reset_.assign(n, 0);
  running_.assign(n, {});
}

template <class Act>
const typename VectorEnv<Act>::Observations& VectorEnv<Act>::reset(
    std::optional<std::uint64_t> seed) {
  for (int i = 0; i < num_envs(); ++i) {
    env(i).reset(
        seed ? std::optional<std::uint64_t>(*seed + static_cast<std::uint64_t>(i)) : std::nullopt,
        row(observations_, i));
    require_finite(i, 0.0);
    running_[static_cast<std::size_t>(i)] = {};
    pending_reset_[static_cast<std::size_t>(i)] = 0;
  }
  return observations_;
}

template <class Act>
void VectorEnv<Act>::step(const std::vector<Act>& actions) {
  if (static_cast<int>(actions.size()) != num_envs()) {
    throw std::invalid_argument("VectorEnv: " + std::to_string(actions.size()) + " actions for " +
                                std::to_string(num_envs()) + " envs");
  }
  finished_.clear();
  for (int i = 0; i < num_envs(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (pending_reset_[k]) {
      env(i).reset(std::nullopt, row(observations_, i));
      require_finite(i, 0.0);
      pending_reset_[k] = 0;
      rewards_[i] = 0.0f;
      terminated_[k] = truncated_[k] = 0;
      continue;
    }
    const StepStatus status = env(i).step(actions[k], row(observations_, i));
    rewards_[i] = static_cast<float>(status.reward);
    require_finite(i, rewards_[i]);  // as stored: a double past a float's range is not finite
    ++total_steps_;
    terminated_[k] = status.terminated;
    truncated_[k] = status.truncated;
    EpisodeRecord& episode = running_[k];
    episode.episode_return += status.reward;
    episode.length += 1;
    if (!status.done()) continue;
    episode.terminated = status.terminated;
    finished_.push_back(episode);
    episode = {};
    if (mode_ == AutoReset::kNextStep) {
      pending_reset_[k] = 1;
    } else {
      row(final_observations_, i) = row(observations_, i);
      env(i).reset(std::nullopt, row(observations_, i));
      require_finite(i, 0.0);
    }
  }
}

template <class Act>
void VectorEnv<Act>::save(std::ostream& out) const {
  out << "vector_env " << num_envs() << ' ' << observation_size() << ' ' << total_steps_ << '\n';
  for (const auto& e : envs_) e->save(out);
  for (const Observations* buffer : {&observations_, &final_observations_}) {
    for (Eigen::Index k = 0; k < buffer->size(); ++k) write_exact(out, buffer->data()[k]);
  }
  for (int i = 0; i < num_envs(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    write_exact(out, rewards_[i]);
    out << int(terminated_[k]) << ' ' << int(truncated_[k]) << ' ' << int(pending_reset_[k]) << ' ';
    write_exact(out, running_[k].episode_return);
    out << running_[k].length << ' ' << running_[k].terminated << '\n';
  }
}

template <class Act>
void VectorEnv<Act>::load(std::istream& in) {
  std::string tag;
  int n = 0, size = 0;
  in >> tag >> n >> size >> total_steps_;
  if (tag != "vector_env" || n != num_envs() || size != observation_size()) {
    throw std::runtime_error("VectorEnv: the saved state is for " + std::to_string(n) +
                             " envs of observation size " + std::to_string(size));
  }
  for (auto& e : envs_) e->load(in);
  for (Observations* buffer : {&observations_, &final_observations_}) {
    for (Eigen::Index k = 0; k < buffer->size(); ++k)
      buffer->data()[k] = static_cast<float>(read_exact(in));
  }
  for (int i = 0; i < num_envs(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    rewards_[i] = static_cast<float>(read_exact(in));
    int terminated = 0, truncated = 0, pending = 0;
    in >> terminated >> truncated >> pending;
    terminated_[k] = static_cast<std::uint8_t>(terminated);
    truncated_[k] = static_cast<std::uint8_t>(truncated);
    pending_reset_[k] = static_cast<std::uint8_t>(pending);
    running_[k].episode_return = read_exact(in);
    in >> running_[k].length >> running_[k].terminated;
  }
  if (!in) throw std::runtime_error("VectorEnv: the saved state is malformed");
}

}  // namespace rl
