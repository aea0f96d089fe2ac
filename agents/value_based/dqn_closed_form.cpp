#include "agents/value_based/dqn_closed_form.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <typeinfo>

namespace rl {
namespace {

const float* floats(const torch::Tensor& t) { return t.data_ptr<float>(); }
torch::Tensor contiguous_floats(const torch::Tensor& t) {
  return t.to(torch::kFloat32).contiguous();
}

/// The network's layers as a plain MLP, once it is known to be one.
std::vector<torch::nn::Linear> plain_layers(const QNetwork& network) {
  auto layers = network->hidden_layers();
  layers.push_back(network->head());
  return layers;
}

const QNetwork& checked(const QNetwork& online, const QNetwork& target) {
  if (!DqnClosedForm::supports(online, target)) {
    throw std::invalid_argument(
        "DqnClosedForm: both networks must be QNetworkImpls with one value per action, no "
        "dueling head and no noisy layers");
  }
  return online;
}

/// The index of the row's largest entry, the first of ties (as torch's argmax).
std::int64_t argmax(const float* row, std::int64_t n) {
  return std::max_element(row, row + n) - row;
}

}  // namespace

bool DqnClosedForm::supports(const QNetwork& online, const QNetwork& target) {
  const auto plain = [](const QNetwork& q) {
    if (typeid(*q.ptr()) != typeid(QNetworkImpl)) return false;
    const auto& o = q->options();
    return o.distribution == ValueDistribution::kExpected && !o.dueling && o.noisy_sigma == 0;
  };
  return plain(online) && plain(target);
}

DqnClosedForm::DqnClosedForm(QNetwork online, QNetwork target)
    : online_(plain_layers(checked(online, target)), ClosedFormMlp::Activation::kRelu, true),
      target_(plain_layers(target), ClosedFormMlp::Activation::kRelu, false) {}

DqnClosedForm::Step DqnClosedForm::gradient(const ReplayBatch& batch, bool double_dqn, Loss loss,
                                            bool weighted, torch::Tensor& td_errors) {
  torch::NoGradGuard no_grad;
  const auto observations = contiguous_floats(batch.observations);
  const auto next_observations = contiguous_floats(batch.next_observations);
  const float* next_target = floats(target_.forward(next_observations, next_target_pass_));
  const float* next_online =
      double_dqn ? floats(online_.forward(next_observations, next_online_pass_)) : nullptr;
  const torch::Tensor& q_all = online_.forward(observations, pass_);
  const float* q = floats(q_all);

  const auto rows = q_all.size(0), actions = q_all.size(1);
  const auto taken = batch.actions.to(torch::kInt64).contiguous();
  const auto rewards = contiguous_floats(batch.rewards);
  const auto discounts = contiguous_floats(batch.discounts);
  const auto terminated = contiguous_floats(batch.terminated);
  const auto weights = weighted ? contiguous_floats(batch.weights) : torch::Tensor();
  const std::int64_t* a = taken.data_ptr<std::int64_t>();
  const float* r = floats(rewards);
  const float* discount = floats(discounts);
  const float* done = floats(terminated);
  const float* w = weighted ? floats(weights) : nullptr;
  ensure_shape(d_output_, rows, actions);
  d_output_.zero_();
  float* d = d_output_.data_ptr<float>();
  if (!td_errors.defined() || td_errors.size(0) != rows) {
    td_errors = torch::empty({rows}, torch::kFloat32);
  }
  float* errors = td_errors.data_ptr<float>();
  const double b = static_cast<double>(rows);
  Step step;
  for (std::int64_t i = 0; i < rows; ++i) {
    const float* next = next_target + i * actions;
    const std::int64_t best = argmax(double_dqn ? next_online + i * actions : next, actions);
    const float y = r[i] + discount[i] * (1.0f - done[i]) * next[best];
    const float q_taken = q[i * actions + a[i]];
    const double delta = static_cast<double>(q_taken) - y;
    const double weight = weighted ? w[i] : 1.0;
    double value = 0, slope = 0;
    if (loss == Loss::kHuber) {
      value = std::abs(delta) < 1 ? 0.5 * delta * delta : std::abs(delta) - 0.5;
      slope = std::clamp(delta, -1.0, 1.0);
    } else {
      value = delta * delta;
      slope = 2 * delta;
    }
    step.loss += weight * value / b;
    step.mean_q += q_taken / b;
    d[i * actions + a[i]] = static_cast<float>(weight * slope / b);
    errors[i] = y - q_taken;
  }
  online_.backward(observations, pass_, d_output_, /*parameters=*/true, /*input=*/false);
  return step;
}

}  // namespace rl
