#include "rl/replay_buffer.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <torch/serialize.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace rl {

ReplayBuffer::ReplayBuffer(std::int64_t capacity, int observation_size, std::uint64_t seed,
                           PrioritizedReplay prioritized)
    : capacity_(capacity),
      observation_size_(observation_size),
      rng_(seed),
      prioritized_(prioritized) {
  if (prioritized_.enabled && !(prioritized_.alpha >= 0 && prioritized_.epsilon > 0)) {
    throw std::invalid_argument("ReplayBuffer: prioritized alpha must be >= 0 and epsilon > 0");
  }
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
  if (prioritized_.enabled) {
    while (leaves_ < capacity) leaves_ *= 2;
    tree_.assign(static_cast<std::size_t>(2 * leaves_), 0.0);
  }
}

void ReplayBuffer::set_priority(std::int64_t index, double priority_alpha) {
  std::int64_t node = leaves_ + index;
  tree_[static_cast<std::size_t>(node)] = priority_alpha;
  for (node /= 2; node >= 1; node /= 2) {
    tree_[static_cast<std::size_t>(node)] =
        tree_[static_cast<std::size_t>(2 * node)] + tree_[static_cast<std::size_t>(2 * node + 1)];
  }
}

// The leaf where the running sum of priorities passes `mass`.
std::int64_t ReplayBuffer::find_prefix(double mass) const {
  std::int64_t node = 1;
  while (node < leaves_) {
    const double left = tree_[static_cast<std::size_t>(2 * node)];
    if (mass < left) {
      node = 2 * node;
    } else {
      mass -= left;
      node = 2 * node + 1;
    }
  }
  return std::min(node - leaves_, size_ - 1);
}

double ReplayBuffer::probability(std::int64_t index) const {
  if (!prioritized_.enabled) return 1.0 / static_cast<double>(size_);
  return tree_[static_cast<std::size_t>(leaves_ + index)] / tree_[1];
}

void ReplayBuffer::update_priorities(const std::vector<std::int64_t>& indices,
                                     const torch::Tensor& td_errors) {
  if (!prioritized_.enabled) return;
  const auto errors = td_errors.detach().to(torch::kFloat64).contiguous();
  if (errors.numel() != static_cast<std::int64_t>(indices.size())) {
    throw std::invalid_argument("update_priorities: one TD error per index is needed");
  }
  const double* e = errors.data_ptr<double>();
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const double priority = std::abs(e[k]) + prioritized_.epsilon;
    max_priority_ = std::max(max_priority_, priority);
    set_priority(indices[k], std::pow(priority, prioritized_.alpha));
  }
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
  if (prioritized_.enabled) set_priority(i, std::pow(max_priority_, prioritized_.alpha));
  position_ = (position_ + 1) % capacity_;
  size_ = std::min(size_ + 1, capacity_);
}

ReplayBatch ReplayBuffer::sample(int batch_size, double beta) {
  if (size_ == 0) throw std::logic_error("ReplayBuffer: sample() from an empty buffer");
  if (batch_size <= 0) throw std::invalid_argument("ReplayBuffer: batch_size must be positive");
  const auto floats = torch::TensorOptions().dtype(torch::kFloat32);
  ReplayBatch batch{torch::empty({batch_size, observation_size_}, floats),
                    torch::empty({batch_size}, torch::TensorOptions().dtype(torch::kInt64)),
                    torch::empty({batch_size}, floats),
                    torch::empty({batch_size, observation_size_}, floats),
                    torch::empty({batch_size}, floats),
                    torch::empty({batch_size}, floats),
                    torch::ones({batch_size}, floats),
                    std::vector<std::int64_t>(static_cast<std::size_t>(batch_size))};
  const std::size_t row_bytes = sizeof(float) * static_cast<std::size_t>(observation_size_);
  const int range = static_cast<int>(size_);
  const double segment = prioritized_.enabled ? tree_[1] / batch_size : 0.0;
  double largest_weight = 0.0;
  for (int b = 0; b < batch_size; ++b) {
    // Prioritized: one draw inside each of batch_size equal slices of the mass.
    const std::int64_t i = prioritized_.enabled ? find_prefix(segment * (b + uniform01(rng_)))
                                                : uniform_int(rng_, range);
    batch.indices[static_cast<std::size_t>(b)] = i;
    if (prioritized_.enabled) {
      const double weight = std::pow(static_cast<double>(size_) * probability(i), -beta);
      batch.weights.data_ptr<float>()[b] = static_cast<float>(weight);
      largest_weight = std::max(largest_weight, weight);
    }
    std::memcpy(batch.observations.data_ptr<float>() + b * observation_size_,
                observations_.data_ptr<float>() + i * observation_size_, row_bytes);
    std::memcpy(batch.next_observations.data_ptr<float>() + b * observation_size_,
                next_observations_.data_ptr<float>() + i * observation_size_, row_bytes);
    batch.actions.data_ptr<std::int64_t>()[b] = actions_.data_ptr<std::int64_t>()[i];
    batch.rewards.data_ptr<float>()[b] = rewards_.data_ptr<float>()[i];
    batch.terminated.data_ptr<float>()[b] = terminated_.data_ptr<float>()[i];
    batch.discounts.data_ptr<float>()[b] = discounts_.data_ptr<float>()[i];
  }
  if (prioritized_.enabled) batch.weights.div_(largest_weight);
  return batch;
}

// The stored columns by name, for save() and load(); const or not with `self`.
template <class Self>
auto ReplayBuffer::columns(Self& self) {
  return std::array{std::pair{"observations", &self.observations_},
                    std::pair{"next_observations", &self.next_observations_},
                    std::pair{"actions", &self.actions_},
                    std::pair{"rewards", &self.rewards_},
                    std::pair{"terminated", &self.terminated_},
                    std::pair{"truncated", &self.truncated_},
                    std::pair{"discounts", &self.discounts_}};
}

void ReplayBuffer::save(const std::filesystem::path& path) const {
  torch::serialize::OutputArchive archive;
  for (const auto& [name, tensor] : columns(*this)) archive.write(name, *tensor);
  archive.write("size", torch::tensor(size_));
  archive.write("priorities", torch::tensor(tree_, torch::kFloat64));
  archive.write("max_priority", torch::tensor(max_priority_, torch::kFloat64));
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
  for (const auto& [name, tensor] : columns(*this)) archive.read(name, *tensor);
  archive.read("size", size);
  torch::Tensor tree, max_priority;
  archive.read("priorities", tree);
  archive.read("max_priority", max_priority);
  if (tree.numel() != static_cast<std::int64_t>(tree_.size())) {
    throw std::runtime_error(path.string() + ": saved with a different prioritized setting");
  }
  tree = tree.contiguous();
  std::copy(tree.data_ptr<double>(), tree.data_ptr<double>() + tree.numel(), tree_.begin());
  max_priority_ = max_priority.item<double>();
  archive.read("position", position);
  archive.read("rng", rng_bytes);
  size_ = size.item<std::int64_t>();
  position_ = position.item<std::int64_t>();
  std::istringstream rng_state(
      std::string(static_cast<const char*>(rng_bytes.data_ptr()), rng_bytes.numel()));
  rng_state >> rng_;
}

}  // namespace rl
