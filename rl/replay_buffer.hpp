#pragma once
// A uniform replay buffer for discrete actions, stored as contiguous tensors
// allocated once (capacity x obs_size floats, ...). Adding a transition writes
// through raw pointers and sampling gathers rows into fresh batch tensors, so the
// hot path runs no per-element torch operation. When full it overwrites its
// oldest record. `terminated` and `truncated` are stored apart: only termination
// stops bootstrapping.
//
// Prioritized replay (Schaul et al., "Prioritized Experience Replay", ICLR 2016)
// is an option: transitions are drawn with probability p_i^alpha / sum p^alpha
// (proportional variant, a sum tree, stratified sampling), new ones at the
// highest priority so far, and each batch carries importance weights
// (N P(i))^-beta / max_j (N P(j))^-beta.

#include <torch/types.h>

#include <cstdint>
#include <filesystem>
#include <vector>

#include "rl/random.hpp"

namespace rl {

/// One sampled minibatch; row i of each tensor belongs to transition i.
struct ReplayBatch {
  torch::Tensor observations;         ///< [B, obs_size] float32
  torch::Tensor actions;              ///< [B] int64
  torch::Tensor rewards;              ///< [B] float32 (an n-step return for n > 1)
  torch::Tensor next_observations;    ///< [B, obs_size] float32
  torch::Tensor terminated;           ///< [B] float32, 1 where the episode terminated
  torch::Tensor discounts;            ///< [B] float32, gamma^n for the bootstrap term
  torch::Tensor weights;              ///< [B] float32 importance weights (all 1 when uniform)
  std::vector<std::int64_t> indices;  ///< where each row came from, for update_priorities()
};

struct PrioritizedReplay {
  bool enabled = false;   ///< uniform sampling when false
  double alpha = 0.6;     ///< how much priorities count (0 = uniform)
  double epsilon = 1e-6;  ///< added to |TD error| so that no transition starves
};

class ReplayBuffer {
 public:
  ReplayBuffer(std::int64_t capacity, int observation_size, std::uint64_t seed,
               PrioritizedReplay prioritized = {});

  /// Stores one transition. `discount` multiplies the bootstrap value (gamma for
  /// a one-step transition, gamma^n for an n-step one); `truncated` is kept for
  /// inspection but, unlike `terminated`, does not stop bootstrapping.
  void add(const float* observation, std::int64_t action, float reward,
           const float* next_observation, bool terminated, bool truncated, float discount);

  /// `batch_size` transitions drawn with replacement (uniformly, or by priority with
  /// importance-weight exponent `beta`); throws if empty.
  ReplayBatch sample(int batch_size, double beta = 1.0);
  /// Sets the priorities of sampled transitions from their new |TD errors|.
  void update_priorities(const std::vector<std::int64_t>& indices, const torch::Tensor& td_errors);
  bool prioritized() const { return prioritized_.enabled; }
  /// The sampling probability of record `index` (1 / size when uniform).
  double probability(std::int64_t index) const;

  std::int64_t size() const { return size_; }
  std::int64_t capacity() const { return capacity_; }
  int observation_size() const { return observation_size_; }
  /// Where the next transition goes (the oldest record once full).
  std::int64_t position() const { return position_; }
  bool truncated_at(std::int64_t index) const { return truncated_.data_ptr<float>()[index] != 0; }
  float reward_at(std::int64_t index) const { return rewards_.data_ptr<float>()[index]; }

  /// Saves and restores contents, position and the sampling generator.
  void save(const std::filesystem::path& path) const;
  void load(const std::filesystem::path& path);

 private:
  std::int64_t capacity_;
  int observation_size_;
  std::int64_t size_ = 0;
  std::int64_t position_ = 0;
  torch::Tensor observations_, next_observations_, actions_, rewards_, terminated_, truncated_,
      discounts_;
  Rng rng_;
  PrioritizedReplay prioritized_;
  // Sum tree over priority^alpha: leaves at [leaves_, 2 * leaves_), node i holds the
  // sum of its children 2i and 2i + 1; the root is node 1.
  std::int64_t leaves_ = 1;
  std::vector<double> tree_;
  double max_priority_ = 1.0;
  void set_priority(std::int64_t index, double priority_alpha);
  template <class Self>
  static auto columns(Self& self);
  std::int64_t find_prefix(double mass) const;
};

}  // namespace rl
