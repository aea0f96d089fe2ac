#pragma once
// A uniform replay buffer for discrete actions, stored as contiguous tensors
// allocated once (capacity x obs_size floats, ...). Adding a transition writes
// through raw pointers and sampling gathers rows into fresh batch tensors, so the
// hot path runs no per-element torch operation. When full it overwrites its
// oldest record. `terminated` and `truncated` are stored apart: only termination
// stops bootstrapping.

#include <torch/types.h>

#include <cstdint>
#include <filesystem>

#include "rl/random.hpp"

namespace rl {

/// One sampled minibatch; row i of each tensor belongs to transition i.
struct ReplayBatch {
  torch::Tensor observations;       ///< [B, obs_size] float32
  torch::Tensor actions;            ///< [B] int64
  torch::Tensor rewards;            ///< [B] float32 (an n-step return for n > 1)
  torch::Tensor next_observations;  ///< [B, obs_size] float32
  torch::Tensor terminated;         ///< [B] float32, 1 where the episode terminated
  torch::Tensor discounts;          ///< [B] float32, gamma^n for the bootstrap term
};

class ReplayBuffer {
 public:
  ReplayBuffer(std::int64_t capacity, int observation_size, std::uint64_t seed);

  /// Stores one transition. `discount` multiplies the bootstrap value (gamma for
  /// a one-step transition, gamma^n for an n-step one); `truncated` is kept for
  /// inspection but, unlike `terminated`, does not stop bootstrapping.
  void add(const float* observation, std::int64_t action, float reward,
           const float* next_observation, bool terminated, bool truncated, float discount);

  /// `batch_size` transitions drawn uniformly with replacement; throws if empty.
  ReplayBatch sample(int batch_size);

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
};

}  // namespace rl
