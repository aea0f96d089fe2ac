#include "rl/replay_buffer.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <torch/serialize.h>

#include <cstring>
#include <sstream>
#include <stdexcept>

namespace rl {

ReplayBuffer::ReplayBuffer(std::int64_t capacity, int observation_size, std::uint64_t seed)
    : capacity_(capacity), observation_size_(observation_size), rng_(seed) {
  if (capacity <= 0 || observation_size <= 0) {
    throw std::invalid_argument(
        fmt::format("ReplayBuffer: capacity and observation size must be positive, got {} and {}",
                    capacity, observation_size));
  }
  const auto floats = torch::TensorOptions().dtype(torch::kFloat32);
  observations_ = torch::zeros({capacity, observation_size}, floats);
  next_observations_ = torch::zeros({capacity, observation_size}, floats);
  actions_ = torch::zeros({capacity}, torch::TensorOptions().dtype(torch::kInt64));
  rewards_ = torch::zeros({capacity}, floats);
  terminated_ = torch::zeros({capacity}, floats);
  truncated_ = torch::zeros({capacity}, floats);
  discounts_ = torch::zeros({capacity}, floats);
}

void ReplayBuffer::add(const float* observation, std::int64_t action, float reward,
                       const float* next_observation, bool terminated, bool truncated,
                       float discount) {
  const std::int64_t i = position_;
  const std::size_t row_bytes = sizeof(float) * static_cast<std::size_t>(observation_size_);
  std::memcpy(observations_.data_ptr<float>() + i * observation_size_, observation, row_bytes);
  std::memcpy(next_observations_.data_ptr<float>() + i * observation_size_, next_observation,
              row_bytes);
  actions_.data_ptr<std::int64_t>()[i] = action;
  rewards_.data_ptr<float>()[i] = reward;
  terminated_.data_ptr<float>()[i] = terminated ? 1.0f : 0.0f;
  truncated_.data_ptr<float>()[i] = truncated ? 1.0f : 0.0f;
  discounts_.data_ptr<float>()[i] = discount;
  position_ = (position_ + 1) % capacity_;
  size_ = std::min(size_ + 1, capacity_);
}

ReplayBatch ReplayBuffer::sample(int batch_size) {
  if (size_ == 0) throw std::logic_error("ReplayBuffer: sample() from an empty buffer");
  if (batch_size <= 0) throw std::invalid_argument("ReplayBuffer: batch_size must be positive");
  const auto floats = torch::TensorOptions().dtype(torch::kFloat32);
  ReplayBatch batch{torch::empty({batch_size, observation_size_}, floats),
                    torch::empty({batch_size}, torch::TensorOptions().dtype(torch::kInt64)),
                    torch::empty({batch_size}, floats),
                    torch::empty({batch_size, observation_size_}, floats),
                    torch::empty({batch_size}, floats),
                    torch::empty({batch_size}, floats)};
  const std::size_t row_bytes = sizeof(float) * static_cast<std::size_t>(observation_size_);
  const int range = static_cast<int>(size_);
  for (int b = 0; b < batch_size; ++b) {
    const std::int64_t i = uniform_int(rng_, range);
    std::memcpy(batch.observations.data_ptr<float>() + b * observation_size_,
                observations_.data_ptr<float>() + i * observation_size_, row_bytes);
    std::memcpy(batch.next_observations.data_ptr<float>() + b * observation_size_,
                next_observations_.data_ptr<float>() + i * observation_size_, row_bytes);
    batch.actions.data_ptr<std::int64_t>()[b] = actions_.data_ptr<std::int64_t>()[i];
    batch.rewards.data_ptr<float>()[b] = rewards_.data_ptr<float>()[i];
    batch.terminated.data_ptr<float>()[b] = terminated_.data_ptr<float>()[i];
    batch.discounts.data_ptr<float>()[b] = discounts_.data_ptr<float>()[i];
  }
  return batch;
}

void ReplayBuffer::save(const std::filesystem::path& path) const {
  torch::serialize::OutputArchive archive;
  archive.write("observations", observations_);
  archive.write("next_observations", next_observations_);
  archive.write("actions", actions_);
  archive.write("rewards", rewards_);
  archive.write("terminated", terminated_);
  archive.write("truncated", truncated_);
  archive.write("discounts", discounts_);
  archive.write("size", torch::tensor(size_));
  archive.write("position", torch::tensor(position_));
  std::ostringstream rng_state;
  rng_state << rng_;
  const std::string text = rng_state.str();
  archive.write("rng", torch::from_blob(const_cast<char*>(text.data()),
                                        {static_cast<std::int64_t>(text.size())}, torch::kInt8)
                           .clone());
  archive.save_to(path.string());
}

void ReplayBuffer::load(const std::filesystem::path& path) {
  torch::serialize::InputArchive archive;
  archive.load_from(path.string());
  torch::Tensor observations, size, position, rng_bytes;
  archive.read("observations", observations);
  if (observations.sizes() != observations_.sizes()) {
    throw std::runtime_error(fmt::format("{}: replay buffer of shape [{}], expected [{}, {}]",
                                         path.string(), fmt::join(observations.sizes(), ", "),
                                         capacity_, observation_size_));
  }
  observations_ = observations;
  archive.read("next_observations", next_observations_);
  archive.read("actions", actions_);
  archive.read("rewards", rewards_);
  archive.read("terminated", terminated_);
  archive.read("truncated", truncated_);
  archive.read("discounts", discounts_);
  archive.read("size", size);
  archive.read("position", position);
  archive.read("rng", rng_bytes);
  size_ = size.item<std::int64_t>();
  position_ = position.item<std::int64_t>();
  std::istringstream rng_state(
      std::string(static_cast<const char*>(rng_bytes.data_ptr()), rng_bytes.numel()));
  rng_state >> rng_;
}

}  // namespace rl
