#include "rl/replay_buffer.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <torch/serialize.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "rl/rng_archive.hpp"
#include "rl/torch_files.hpp"

namespace rl {
namespace {

// The version written into save()'s files. Files without a "format" entry are
// version 1: flat observations and discrete actions.
constexpr std::int64_t kFormat = 2;

std::string shape_text(const std::vector<int>& shape) {
  return shape.size() == 1 ? fmt::format("({},)", shape[0])
                           : fmt::format("({})", fmt::join(shape, ", "));
}

// {rows, *shape}: the sizes of a column of observations.
std::vector<std::int64_t> batch_sizes(std::int64_t rows, const std::vector<int>& shape) {
  std::vector<std::int64_t> sizes{rows};
  sizes.insert(sizes.end(), shape.begin(), shape.end());
  return sizes;
}

}  // namespace

ActionSpec ActionSpec::for_space(const Space& space) {
  if (std::holds_alternative<Discrete>(space)) return discrete();
  if (const auto* multi = std::get_if<MultiDiscrete>(&space)) return multi_discrete(multi->size());
  return continuous(std::get<Box>(space).size());
}

std::string describe(const ActionSpec& spec) {
  switch (spec.kind) {
    case ActionSpec::Kind::kDiscrete:
      return "discrete";
    case ActionSpec::Kind::kMultiDiscrete:
      return fmt::format("multi-discrete ({} dims)", spec.dims);
    case ActionSpec::Kind::kContinuous:
      return fmt::format("continuous ({} dims)", spec.dims);
  }
  return "?";
}

ReplayBuffer::ReplayBuffer(std::int64_t capacity, int observation_size, std::uint64_t seed,
                           PrioritizedReplay prioritized)
    : ReplayBuffer(capacity, std::vector<int>{observation_size}, ActionSpec::discrete(), seed,
                   prioritized) {}

ReplayBuffer::ReplayBuffer(std::int64_t capacity, std::vector<int> observation_shape,
                           ActionSpec actions, std::uint64_t seed, PrioritizedReplay prioritized)
    : capacity_(capacity),
      observation_shape_(std::move(observation_shape)),
      observation_size_(1),
      action_spec_(actions),
      rng_(seed),
      prioritized_(prioritized) {
  if (prioritized_.enabled && !(prioritized_.alpha >= 0 && prioritized_.epsilon > 0)) {
    throw std::invalid_argument(
        fmt::format("ReplayBuffer: prioritized alpha must be >= 0 and epsilon > 0, got {} and {}",
                    prioritized_.alpha, prioritized_.epsilon));
  }
  if (capacity <= 0) {
    throw std::invalid_argument(
        fmt::format("ReplayBuffer: capacity must be positive, got {}", capacity));
  }
  if (observation_shape_.empty()) {
    throw std::invalid_argument("ReplayBuffer: the observation shape has no dimensions");
  }
  std::int64_t floats_per_row = 1;
  for (int dim : observation_shape_) {
    if (dim <= 0) {
      throw std::invalid_argument(
          fmt::format("ReplayBuffer: observation shape {} has a dimension of size {}",
                      shape_text(observation_shape_), dim));
    }
    floats_per_row *= dim;
  }
  if (floats_per_row > std::numeric_limits<int>::max()) {
    throw std::invalid_argument(fmt::format("ReplayBuffer: observation shape {} is too large",
                                            shape_text(observation_shape_)));
  }
  observation_size_ = static_cast<int>(floats_per_row);
  const bool discrete = action_spec_.kind == ActionSpec::Kind::kDiscrete;
  if (discrete ? action_spec_.dims != 1 : action_spec_.dims <= 0) {
    throw std::invalid_argument(fmt::format("ReplayBuffer: {} actions cannot have {} dims",
                                            describe(action_spec_), action_spec_.dims));
  }
  const auto floats = torch::TensorOptions().dtype(torch::kFloat32);
  const auto observation_sizes = batch_sizes(capacity, observation_shape_);
  observations_ = torch::zeros(observation_sizes, floats);
  next_observations_ = torch::zeros(observation_sizes, floats);
  if (discrete) {
    actions_ = torch::zeros({capacity}, torch::TensorOptions().dtype(torch::kInt64));
  } else {
    actions_ = torch::zeros({capacity, action_spec_.dims},
                            action_spec_.kind == ActionSpec::Kind::kContinuous
                                ? floats
                                : torch::TensorOptions().dtype(torch::kInt64));
  }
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

void ReplayBuffer::require_actions(ActionSpec::Kind kind, const char* given) const {
  if (action_spec_.kind != kind) {
    throw std::invalid_argument(
        fmt::format("ReplayBuffer: add() with {}, but this buffer stores {} actions", given,
                    describe(action_spec_)));
  }
}

void ReplayBuffer::add(const float* observation, std::int64_t action, float reward,
                       const float* next_observation, bool terminated, bool truncated,
                       float discount) {
  require_actions(ActionSpec::Kind::kDiscrete, "one integer action");
  actions_.data_ptr<std::int64_t>()[position_] = action;
  store(observation, reward, next_observation, terminated, truncated, discount);
}

void ReplayBuffer::write_action(const float* action) {
  require_actions(ActionSpec::Kind::kContinuous, "float actions");
  std::memcpy(actions_.data_ptr<float>() + position_ * action_spec_.dims, action,
              sizeof(float) * static_cast<std::size_t>(action_spec_.dims));
}

void ReplayBuffer::write_action(const int* action) {
  require_actions(ActionSpec::Kind::kMultiDiscrete, "integer actions");
  std::int64_t* row = actions_.data_ptr<std::int64_t>() + position_ * action_spec_.dims;
  std::copy(action, action + action_spec_.dims, row);
}

void ReplayBuffer::write_action(const std::int64_t* action) {
  require_actions(ActionSpec::Kind::kMultiDiscrete, "integer actions");
  std::memcpy(actions_.data_ptr<std::int64_t>() + position_ * action_spec_.dims, action,
              sizeof(std::int64_t) * static_cast<std::size_t>(action_spec_.dims));
}

void ReplayBuffer::store(const float* observation, float reward, const float* next_observation,
                         bool terminated, bool truncated, float discount) {
  const std::int64_t i = position_;
  const std::size_t row_bytes = sizeof(float) * static_cast<std::size_t>(observation_size_);
  std::memcpy(observations_.data_ptr<float>() + i * observation_size_, observation, row_bytes);
  std::memcpy(next_observations_.data_ptr<float>() + i * observation_size_, next_observation,
              row_bytes);
  rewards_.data_ptr<float>()[i] = reward;
  terminated_.data_ptr<float>()[i] = terminated ? 1.0f : 0.0f;
  truncated_.data_ptr<float>()[i] = truncated ? 1.0f : 0.0f;
  discounts_.data_ptr<float>()[i] = discount;
  if (prioritized_.enabled) set_priority(i, std::pow(max_priority_, prioritized_.alpha));
  position_ = (position_ + 1) % capacity_;
  size_ = std::min(size_ + 1, capacity_);
}

std::size_t ReplayBuffer::transition_bytes() const {
  const std::size_t action_bytes =
      action_spec_.kind == ActionSpec::Kind::kContinuous ? sizeof(float) : sizeof(std::int64_t);
  return 2 * sizeof(float) * static_cast<std::size_t>(observation_size_) +
         action_bytes * static_cast<std::size_t>(action_spec_.dims) + 4 * sizeof(float);
}

std::size_t ReplayBuffer::bytes() const {
  std::size_t held = 0;
  for (const auto* column : {&observations_, &next_observations_, &actions_, &rewards_,
                             &terminated_, &truncated_, &discounts_}) {
    held += column->nbytes();
  }
  return held + tree_.size() * sizeof(double);
}

ReplayBatch ReplayBuffer::sample(int batch_size, double beta) {
  if (size_ == 0) throw std::logic_error("ReplayBuffer: sample() from an empty buffer");
  if (batch_size <= 0) {
    throw std::invalid_argument(
        fmt::format("ReplayBuffer: batch_size must be positive, got {}", batch_size));
  }
  const auto floats = torch::TensorOptions().dtype(torch::kFloat32);
  const auto observation_sizes = batch_sizes(batch_size, observation_shape_);
  std::vector<std::int64_t> action_sizes(actions_.sizes().begin(), actions_.sizes().end());
  action_sizes[0] = batch_size;
  ReplayBatch batch{torch::empty(observation_sizes, floats),
                    torch::empty(action_sizes, actions_.options()),
                    torch::empty({batch_size}, floats),
                    torch::empty(observation_sizes, floats),
                    torch::empty({batch_size}, floats),
                    torch::empty({batch_size}, floats),
                    torch::ones({batch_size}, floats),
                    std::vector<std::int64_t>(static_cast<std::size_t>(batch_size))};
  const std::size_t row_bytes = sizeof(float) * static_cast<std::size_t>(observation_size_);
  // Discrete, multi-discrete and continuous actions alike: a row of 4- or 8-byte values.
  const std::size_t action_bytes =
      actions_.element_size() * static_cast<std::size_t>(action_spec_.dims);
  const auto* stored_actions = static_cast<const char*>(actions_.data_ptr());
  auto* batch_actions = static_cast<char*>(batch.actions.data_ptr());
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
    std::memcpy(batch_actions + static_cast<std::size_t>(b) * action_bytes,
                stored_actions + static_cast<std::size_t>(i) * action_bytes, action_bytes);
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
  archive.write("format", torch::tensor(kFormat));
  archive.write("observation_shape", torch::tensor(std::vector<std::int64_t>(
                                         observation_shape_.begin(), observation_shape_.end())));
  archive.write("action_kind", torch::tensor(static_cast<std::int64_t>(action_spec_.kind)));
  archive.write("action_dims", torch::tensor(static_cast<std::int64_t>(action_spec_.dims)));
  archive.write("size", torch::tensor(size_));
  archive.write("priorities", torch::tensor(tree_, torch::kFloat64));
  archive.write("max_priority", torch::tensor(max_priority_, torch::kFloat64));
  archive.write("position", torch::tensor(position_));
  write_rng(archive, "rng", rng_);
  save_archive(archive, path);
}

void ReplayBuffer::load(const std::filesystem::path& path) {
  torch::serialize::InputArchive archive;
  load_archive(archive, path);
  // What the file holds. Version 1 (no "format" entry) had flat observations and
  // discrete actions only.
  torch::Tensor format, observations, saved_shape, kind, dims;
  archive.read("observations", observations);
  std::vector<int> shape(observations.sizes().begin() + 1, observations.sizes().end());
  ActionSpec actions = ActionSpec::discrete();
  if (archive.try_read("format", format)) {
    if (format.item<std::int64_t>() != kFormat) {
      throw std::runtime_error(
          fmt::format("{}: replay buffer file format {}, this program reads formats 1 and {}",
                      path.string(), format.item<std::int64_t>(), kFormat));
    }
    archive.read("observation_shape", saved_shape);
    archive.read("action_kind", kind);
    archive.read("action_dims", dims);
    saved_shape = saved_shape.contiguous();
    shape.assign(saved_shape.data_ptr<std::int64_t>(),
                 saved_shape.data_ptr<std::int64_t>() + saved_shape.numel());
    actions = {static_cast<ActionSpec::Kind>(kind.item<std::int64_t>()),
               static_cast<int>(dims.item<std::int64_t>())};
  }
  const std::int64_t capacity = observations.dim() > 0 ? observations.size(0) : 0;
  if (capacity != capacity_ || shape != observation_shape_ || actions != action_spec_) {
    throw std::runtime_error(fmt::format(
        "{}: replay buffer of capacity {}, observations {}, {} actions; this buffer has capacity "
        "{}, observations {}, {} actions",
        path.string(), capacity, shape_text(shape), describe(actions), capacity_,
        shape_text(observation_shape_), describe(action_spec_)));
  }
  torch::Tensor size, position, tree, max_priority;
  archive.read("priorities", tree);
  if (tree.numel() != static_cast<std::int64_t>(tree_.size())) {
    throw std::runtime_error(
        fmt::format("{}: saved with prioritized replay {}, this buffer has it {}", path.string(),
                    tree.numel() > 0 ? "on" : "off", prioritized_.enabled ? "on" : "off"));
  }
  for (const auto& [name, tensor] : columns(*this)) {
    archive.read(name, *tensor);
    *tensor = tensor->contiguous();
  }
  archive.read("size", size);
  archive.read("max_priority", max_priority);
  tree = tree.contiguous();
  std::copy(tree.data_ptr<double>(), tree.data_ptr<double>() + tree.numel(), tree_.begin());
  max_priority_ = max_priority.item<double>();
  archive.read("position", position);
  size_ = size.item<std::int64_t>();
  position_ = position.item<std::int64_t>();
  read_rng(archive, "rng", rng_);
}

}  // namespace rl
