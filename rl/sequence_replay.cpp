#include "rl/sequence_replay.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <torch/serialize.h>
#include <torch/torch.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "rl/rng_archive.hpp"
#include "rl/torch_files.hpp"

namespace rl {

SequenceReplay::SequenceReplay(std::int64_t capacity, int length, int streams, int row_size,
                               int action_dims, std::uint64_t seed)
    : capacity_(capacity),
      length_(length),
      streams_(streams),
      row_size_(row_size),
      action_dims_(action_dims),
      rng_(seed) {
  if (length < 1 || streams < 1 || row_size < 1 || action_dims < 1) {
    throw std::invalid_argument(
        fmt::format("SequenceReplay: length, streams, row size and action dims must be >= 1, got "
                    "{}, {}, {} and {}",
                    length, streams, row_size, action_dims));
  }
  if (capacity <= streams) {
    throw std::invalid_argument(fmt::format(
        "SequenceReplay: a capacity of {} sequences cannot hold one being filled for each of {} "
        "streams and a complete one",
        capacity, streams));
  }
  rows_ = torch::zeros({capacity, length + 1, row_size});
  actions_ = torch::zeros({capacity, length, action_dims}, torch::kInt64);
  rewards_ = torch::zeros({capacity, length});
  terminated_ = torch::zeros({capacity, length});
  filled_ = torch::zeros({capacity, length});
  slot_of_stream_.assign(static_cast<std::size_t>(streams), -1);
  steps_of_stream_.assign(static_cast<std::size_t>(streams), 0);
  complete_.assign(static_cast<std::size_t>(capacity), 0);
  held_.assign(static_cast<std::size_t>(capacity), 0);
}

void SequenceReplay::open_slot(int stream, const float* row) {
  while (held_[static_cast<std::size_t>(next_slot_)]) next_slot_ = (next_slot_ + 1) % capacity_;
  const std::int64_t slot = next_slot_;
  next_slot_ = (next_slot_ + 1) % capacity_;
  used_slots_ = std::min(capacity_, used_slots_ + 1);
  auto& complete = complete_[static_cast<std::size_t>(slot)];
  if (complete) --complete_count_;  // the oldest sequence makes way
  complete = 0;
  held_[static_cast<std::size_t>(slot)] = 1;
  rows_[slot].zero_();
  actions_[slot].zero_();
  rewards_[slot].zero_();
  terminated_[slot].zero_();
  filled_[slot].zero_();
  std::copy(row, row + row_size_, rows_.data_ptr<float>() + slot * (length_ + 1) * row_size_);
  slot_of_stream_[static_cast<std::size_t>(stream)] = slot;
  steps_of_stream_[static_cast<std::size_t>(stream)] = 0;
}

void SequenceReplay::start(int stream, const float* row) {
  if (stream < 0 || stream >= streams_) {
    throw std::out_of_range(fmt::format("SequenceReplay: no stream {}", stream));
  }
  const auto held = slot_of_stream_[static_cast<std::size_t>(stream)];
  if (held >= 0) held_[static_cast<std::size_t>(held)] = 0;  // a restart drops what it had
  open_slot(stream, row);
}

void SequenceReplay::add(int stream, const int* actions, float reward, const float* next_row,
                         bool terminated, bool episode_ended, const float* continuation) {
  if (stream < 0 || stream >= streams_ || slot_of_stream_[static_cast<std::size_t>(stream)] < 0) {
    throw std::logic_error(fmt::format("SequenceReplay: stream {} was not started", stream));
  }
  const std::int64_t slot = slot_of_stream_[static_cast<std::size_t>(stream)];
  int& t = steps_of_stream_[static_cast<std::size_t>(stream)];
  const std::int64_t step = slot * length_ + t;
  std::int64_t* action_out = actions_.data_ptr<std::int64_t>() + step * action_dims_;
  for (int k = 0; k < action_dims_; ++k) action_out[k] = actions[k];
  rewards_.data_ptr<float>()[step] = reward;
  terminated_.data_ptr<float>()[step] = terminated ? 1.0f : 0.0f;
  filled_.data_ptr<float>()[step] = 1.0f;
  ++t;
  std::copy(next_row, next_row + row_size_,
            rows_.data_ptr<float>() + (slot * (length_ + 1) + t) * row_size_);
  if (!episode_ended && t < length_) return;
  complete_[static_cast<std::size_t>(slot)] = 1;
  held_[static_cast<std::size_t>(slot)] = 0;
  ++complete_count_;
  open_slot(stream, continuation);
}

SequenceBatch SequenceReplay::sample(int batch) {
  if (complete_count_ == 0) throw std::logic_error("SequenceReplay: no complete sequence yet");
  if (batch < 1) throw std::invalid_argument("SequenceReplay: a batch needs at least 1 sequence");
  std::vector<std::int64_t> picks;
  picks.reserve(static_cast<std::size_t>(batch));
  while (static_cast<int>(picks.size()) < batch) {
    const auto slot = static_cast<std::int64_t>(uniform_int(rng_, static_cast<int>(used_slots_)));
    if (complete_[static_cast<std::size_t>(slot)]) picks.push_back(slot);
  }
  const auto index = torch::tensor(picks, torch::kInt64);
  const auto time_major = [&](const torch::Tensor& column) {
    return column.index_select(0, index).transpose(0, 1).contiguous();
  };
  return {time_major(rows_), time_major(actions_), time_major(rewards_), time_major(terminated_),
          time_major(filled_)};
}

namespace {

template <class T>
torch::Tensor int64_tensor(const std::vector<T>& values) {
  return torch::tensor(std::vector<std::int64_t>(values.begin(), values.end()), torch::kInt64);
}

template <class T>
void assign_from(std::vector<T>& values, const torch::Tensor& tensor) {
  const auto flat = tensor.to(torch::kInt64).contiguous();
  values.assign(flat.data_ptr<std::int64_t>(), flat.data_ptr<std::int64_t>() + flat.numel());
}

}  // namespace

void SequenceReplay::save(const std::filesystem::path& path) const {
  torch::serialize::OutputArchive archive;
  archive.write("rows", rows_);
  archive.write("actions", actions_);
  archive.write("rewards", rewards_);
  archive.write("terminated", terminated_);
  archive.write("filled", filled_);
  archive.write("slot_of_stream", int64_tensor(slot_of_stream_));
  archive.write("steps_of_stream", int64_tensor(steps_of_stream_));
  archive.write("complete", int64_tensor(complete_));
  archive.write("held", int64_tensor(held_));
  archive.write("counters", torch::tensor({next_slot_, used_slots_, complete_count_}));
  write_rng(archive, "rng", rng_);
  save_archive(archive, path);
}

void SequenceReplay::load(const std::filesystem::path& path) {
  torch::serialize::InputArchive archive;
  load_archive(archive, path);
  torch::Tensor rows, actions, streams;
  archive.read("rows", rows);
  archive.read("actions", actions);
  archive.read("slot_of_stream", streams);
  if (rows.sizes() != rows_.sizes() || actions.sizes() != actions_.sizes() ||
      streams.numel() != streams_) {
    throw std::runtime_error(fmt::format(
        "{}: a sequence replay of rows [{}] and {} streams; this one holds [{}, {}, {}] and {}",
        path.string(), fmt::join(rows.sizes(), ", "), streams.numel(), capacity_, length_ + 1,
        row_size_, streams_));
  }
  rows_ = rows.contiguous();
  actions_ = actions.contiguous();
  for (auto [name, column] :
       {std::pair{"rewards", &rewards_}, std::pair{"terminated", &terminated_},
        std::pair{"filled", &filled_}}) {
    archive.read(name, *column);
    *column = column->contiguous();
  }
  torch::Tensor steps, complete, held, counters;
  archive.read("steps_of_stream", steps);
  archive.read("complete", complete);
  archive.read("held", held);
  archive.read("counters", counters);
  assign_from(slot_of_stream_, streams);
  assign_from(steps_of_stream_, steps);
  assign_from(complete_, complete);
  assign_from(held_, held);
  counters = counters.contiguous();
  next_slot_ = counters.data_ptr<std::int64_t>()[0];
  used_slots_ = counters.data_ptr<std::int64_t>()[1];
  complete_count_ = counters.data_ptr<std::int64_t>()[2];
  read_rng(archive, "rng", rng_);
}

}  // namespace rl
