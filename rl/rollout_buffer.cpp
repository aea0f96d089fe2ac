#include "rl/rollout_buffer.hpp"

#include <stdexcept>
#include <string>

#include "rl/gae.hpp"

namespace rl {

RolloutBuffer::RolloutBuffer(int n_steps, int num_envs, int observation_size, int action_dims)
    : n_steps_(n_steps), num_envs_(num_envs) {
  if (n_steps < 1 || num_envs < 1 || observation_size < 1 || action_dims < 0) {
    throw std::invalid_argument("RolloutBuffer: steps, envs and observation size must be >= 1");
  }
  const std::int64_t rows = std::int64_t{n_steps} * num_envs;
  observations_ = torch::zeros({rows, observation_size});
  actions_ =
      action_dims > 0 ? torch::zeros({rows, action_dims}) : torch::zeros({rows}, torch::kLong);
  for (torch::Tensor* t :
       {&log_probs_, &values_, &rewards_, &next_values_, &advantages_, &returns_}) {
    *t = torch::zeros({rows});
  }
  terminated_.assign(static_cast<std::size_t>(rows), 0);
  truncated_.assign(static_cast<std::size_t>(rows), 0);
}

void RolloutBuffer::record_policy(int t, const torch::Tensor& observations,
                                  const torch::Tensor& actions, const torch::Tensor& log_probs) {
  const std::int64_t row = std::int64_t{t} * num_envs_;
  observations_.narrow(0, row, num_envs_).copy_(observations);
  actions_.narrow(0, row, num_envs_).copy_(actions);
  log_probs_.narrow(0, row, num_envs_).copy_(log_probs);
}

void RolloutBuffer::record_values(const torch::Tensor& values, const torch::Tensor& last_values) {
  if (values.numel() != rows() || last_values.numel() != num_envs_) {
    throw std::invalid_argument("RolloutBuffer::record_values: expected " + std::to_string(rows()) +
                                " and " + std::to_string(num_envs_) + " values");
  }
  values_.copy_(values.reshape({rows()}));
  const std::int64_t after_first = rows() - num_envs_;
  next_values_.narrow(0, 0, after_first).copy_(values_.narrow(0, num_envs_, after_first));
  next_values_.narrow(0, after_first, num_envs_).copy_(last_values.reshape({num_envs_}));
}

void RolloutBuffer::record_rewards(int t, const float* rewards) {
  rewards_.narrow(0, std::int64_t{t} * num_envs_, num_envs_)
      .copy_(torch::from_blob(const_cast<float*>(rewards), {num_envs_}));
}

void RolloutBuffer::record_done(int t, int i, bool terminated, bool truncated) {
  const auto k = static_cast<std::size_t>(t) * num_envs_ + i;
  terminated_[k] = terminated;
  truncated_[k] = truncated;
}

torch::Tensor RolloutBuffer::next_values(int t) {
  return next_values_.narrow(0, std::int64_t{t} * num_envs_, num_envs_);
}

void RolloutBuffer::compute_advantages(double gamma, double lambda) {
  const RolloutSignals signals{n_steps_,
                               num_envs_,
                               rewards_.data_ptr<float>(),
                               values_.data_ptr<float>(),
                               next_values_.data_ptr<float>(),
                               terminated_.data(),
                               truncated_.data()};
  compute_gae(signals, gamma, lambda, advantages_.data_ptr<float>(), returns_.data_ptr<float>());
}

double RolloutBuffer::explained_variance() const {
  const double returns_var = returns_.var().item<double>();
  return returns_var > 0 ? 1.0 - (returns_ - values_).var().item<double>() / returns_var : 0.0;
}

RolloutBatch RolloutBuffer::all() const {
  return {observations_, actions_, log_probs_, values_, advantages_, returns_};
}

RolloutBatch RolloutBuffer::select(const torch::Tensor& indices) const {
  return {observations_.index_select(0, indices), actions_.index_select(0, indices),
          log_probs_.index_select(0, indices),    values_.index_select(0, indices),
          advantages_.index_select(0, indices),   returns_.index_select(0, indices)};
}

}  // namespace rl
