#include "agents/policy_gradient/fast_actor_critic.hpp"

#include <ATen/CPUGeneratorImpl.h>
#include <ATen/core/DistributionsHelper.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>

namespace rl {
namespace {

constexpr double kLogSqrtTwoPi = 0.91893853320467274178;  // log(sqrt(2 pi))

const float* floats(const torch::Tensor& t) { return t.data_ptr<float>(); }

/// log(sum_j exp(logits[j])), shifted by the largest logit for stability.
double log_sum_exp(const float* logits, int dims) {
  const double top = *std::max_element(logits, logits + dims);
  double sum = 0;
  for (int j = 0; j < dims; ++j) sum += std::exp(logits[j] - top);
  return top + std::log(sum);
}

/// Advantages as the loss sees them: normalised with the minibatch's mean and
/// unbiased standard deviation (torch's std) when asked.
std::vector<double> loss_advantages(const torch::Tensor& advantages, bool normalize) {
  const auto b = advantages.size(0);
  const float* a = floats(advantages);
  std::vector<double> result(a, a + b);
  if (!normalize || b < 2) return result;
  double mean = 0;
  for (double x : result) mean += x;
  mean /= static_cast<double>(b);
  double squares = 0;
  for (double x : result) squares += (x - mean) * (x - mean);
  const double std = std::sqrt(squares / static_cast<double>(b - 1));
  for (double& x : result) x = (x - mean) / (std + 1e-8);
  return result;
}

/// The policy part per sample: its loss, d loss / d log pi(a|s), and the ratio's
/// statistics.
struct SurrogateTerm {
  double loss = 0, d_log_prob = 0, kl = 0;
  bool clipped = false;
};

SurrogateTerm surrogate_term(const PolicyGradientLoss& loss, double advantage, double log_prob,
                             double old_log_prob, double batch) {
  SurrogateTerm term;
  if (loss.surrogate == PolicyGradientLoss::Surrogate::kLogProb) {
    term.loss = -advantage * log_prob / batch;
    term.d_log_prob = -advantage / batch;
    return term;
  }
  const double log_ratio = log_prob - old_log_prob;
  const double ratio = std::exp(log_ratio);
  term.kl = (ratio - 1) - log_ratio;
  if (loss.clip_range <= 0) {
    term.loss = -advantage * ratio / batch;
    term.d_log_prob = -advantage * ratio / batch;
    return term;
  }
  const double low = 1 - loss.clip_range, high = 1 + loss.clip_range;
  const double clipped = std::clamp(ratio, low, high);
  const double plain = advantage * ratio, bounded = advantage * clipped;
  term.loss = -std::min(plain, bounded) / batch;
  term.clipped = std::abs(ratio - 1) > loss.clip_range;
  // torch::min sends the gradient to the smaller operand, half to each on a
  // tie; clamp passes it inside [low, high], bounds included.
  const double to_plain = plain < bounded ? 1.0 : plain == bounded ? 0.5 : 0.0;
  const double to_bounded = (1.0 - to_plain) * (ratio >= low && ratio <= high ? 1.0 : 0.0);
  term.d_log_prob = -advantage * (to_plain + to_bounded) * ratio / batch;
  return term;
}

ClosedFormMlp::Activation activation_of(const ActorCritic& network) {
  return network->options().activation == "tanh" ? ClosedFormMlp::Activation::kTanh
                                                 : ClosedFormMlp::Activation::kRelu;
}

}  // namespace

FastActorCritic::FastActorCritic(ActorCritic network)
    : network_(std::move(network)),
      actor_(network_->actor_layers(), activation_of(network_), /*gradients=*/true),
      critic_(network_->critic_layers(), activation_of(network_), /*gradients=*/true) {
  if (network_->options().continuous && !network_->log_std().grad().defined()) {
    throw std::invalid_argument("FastActorCritic: log_std has no gradient tensor");
  }
}

void FastActorCritic::sample(const torch::Tensor& observations, at::Generator& generator,
                             torch::Tensor& actions, torch::Tensor& log_probs) {
  torch::NoGradGuard no_grad;
  const auto& options = network_->options();
  const auto& output = actor_.forward(observations, actor_acting_);
  const auto rows = observations.size(0);
  const int dims = options.num_actions;
  const float* out = floats(output);
  if (!log_probs.defined() || log_probs.size(0) != rows) {
    log_probs = torch::empty({rows}, torch::kFloat32);
  }
  float* log_prob = log_probs.data_ptr<float>();
  auto* engine = at::check_generator<at::CPUGeneratorImpl>(generator);
  std::lock_guard<std::mutex> lock(generator.mutex());
  if (!options.continuous) {
    if (!actions.defined() || actions.size(0) != rows || actions.scalar_type() != torch::kLong) {
      actions = torch::empty({rows}, torch::kLong);
    }
    std::int64_t* action = actions.data_ptr<std::int64_t>();
    at::uniform_real_distribution<double> uniform(0.0, 1.0);
    for (std::int64_t i = 0; i < rows; ++i) {
      const float* logits = out + i * dims;
      const double log_sum = log_sum_exp(logits, dims);
      // Inverse CDF: the first action whose cumulative probability passes u.
      const double u = uniform(engine);
      int chosen = dims - 1;
      double cumulative = 0;
      for (int j = 0; j + 1 < dims; ++j) {
        cumulative += std::exp(logits[j] - log_sum);
        if (u < cumulative) {
          chosen = j;
          break;
        }
      }
      action[i] = chosen;
      log_prob[i] = static_cast<float>(logits[chosen] - log_sum);
    }
    return;
  }
  if (!actions.defined() || actions.size(0) != rows || actions.dim() != 2 ||
      actions.size(1) != dims || actions.scalar_type() != torch::kFloat32) {
    actions = torch::empty({rows, dims}, torch::kFloat32);
  }
  float* action = actions.data_ptr<float>();
  const auto log_std = network_->log_std().detach().contiguous();
  const float* s = floats(log_std);
  at::normal_distribution<double> normal(0.0, 1.0);
  for (std::int64_t i = 0; i < rows; ++i) {
    double total = 0;
    for (int j = 0; j < dims; ++j) {
      const double noise = normal(engine);
      action[i * dims + j] = static_cast<float>(out[i * dims + j] + noise * std::exp(s[j]));
      total += -0.5 * noise * noise - s[j] - kLogSqrtTwoPi;
    }
    log_prob[i] = static_cast<float>(total);
  }
}

void FastActorCritic::value(const torch::Tensor& observations, torch::Tensor& values) {
  torch::NoGradGuard no_grad;
  const auto& output = critic_.forward(observations, critic_acting_);
  const auto rows = observations.size(0);
  if (!values.defined() || values.size(0) != rows) values = torch::empty({rows}, torch::kFloat32);
  std::copy_n(floats(output), rows, values.data_ptr<float>());
}

void FastActorCritic::gradient(const RolloutBatch& batch, const PolicyGradientLoss& loss,
                               UpdateStats& stats) {
  torch::NoGradGuard no_grad;
  const auto& options = network_->options();
  const auto observations = batch.observations.to(torch::kFloat32).contiguous();
  const auto rows = observations.size(0);
  if (rows == 0) throw std::invalid_argument("FastActorCritic: empty batch");
  const auto& policy_output = actor_.forward(observations, actor_learning_);
  const auto& value_output = critic_.forward(observations, critic_learning_);
  const int dims = options.num_actions;
  ensure_shape(d_policy_output_, rows, dims);
  ensure_shape(d_value_, rows, 1);

  const auto advantages =
      loss_advantages(batch.advantages.to(torch::kFloat32).contiguous(), loss.normalize_advantage);
  const auto old_log_probs = batch.log_probs.to(torch::kFloat32).contiguous();
  const auto returns = batch.returns.to(torch::kFloat32).contiguous();
  const auto old_values = batch.values.to(torch::kFloat32).contiguous();
  const float* old_log_prob = floats(old_log_probs);
  const float* out = floats(policy_output);
  float* d_out = d_policy_output_.data_ptr<float>();
  const double b = static_cast<double>(rows);

  double policy_loss = 0, entropy_sum = 0, kl_sum = 0;
  std::int64_t clipped = 0;
  if (!options.continuous) {
    const auto actions = batch.actions.to(torch::kLong).contiguous();
    const std::int64_t* action = actions.data_ptr<std::int64_t>();
    std::vector<double> log_p(static_cast<std::size_t>(dims));
    for (std::int64_t i = 0; i < rows; ++i) {
      const float* logits = out + i * dims;
      const double log_sum = log_sum_exp(logits, dims);
      double entropy = 0;
      for (int j = 0; j < dims; ++j) {
        log_p[j] = logits[j] - log_sum;
        entropy -= std::exp(log_p[j]) * log_p[j];
      }
      const auto a = action[i];
      if (a < 0 || a >= dims) throw std::invalid_argument("FastActorCritic: action out of range");
      const auto term = surrogate_term(loss, advantages[i], log_p[a], old_log_prob[i], b);
      // d log pi(a) / d logit_j = [j = a] - p_j; d H / d logit_j = -p_j (log p_j + H).
      for (int j = 0; j < dims; ++j) {
        const double p = std::exp(log_p[j]);
        d_out[i * dims + j] = static_cast<float>(term.d_log_prob * ((j == a ? 1.0 : 0.0) - p) +
                                                 loss.ent_coef / b * p * (log_p[j] + entropy));
      }
      policy_loss += term.loss;
      entropy_sum += entropy;
      kl_sum += term.kl;
      clipped += term.clipped;
    }
  } else {
    const auto actions = batch.actions.to(torch::kFloat32).contiguous();
    const float* action = floats(actions);
    const auto log_std = network_->log_std().contiguous();
    const float* s = floats(log_std);
    std::vector<double> d_log_std(static_cast<std::size_t>(dims), 0.0);
    std::vector<double> inverse_std(static_cast<std::size_t>(dims)), z(inverse_std.size());
    double entropy = 0;
    for (int j = 0; j < dims; ++j) {
      entropy += s[j] + 0.5 + kLogSqrtTwoPi;
      inverse_std[j] = std::exp(-s[j]);
    }
    for (std::int64_t i = 0; i < rows; ++i) {
      double log_prob = 0;
      for (int j = 0; j < dims; ++j) {
        z[j] = (action[i * dims + j] - out[i * dims + j]) * inverse_std[j];
        log_prob += -0.5 * z[j] * z[j] - s[j] - kLogSqrtTwoPi;
      }
      const auto term = surrogate_term(loss, advantages[i], log_prob, old_log_prob[i], b);
      // d log pi / d mean_j = z_j / sigma_j; d log pi / d log_std_j = z_j^2 - 1.
      for (int j = 0; j < dims; ++j) {
        d_out[i * dims + j] = static_cast<float>(term.d_log_prob * z[j] * inverse_std[j]);
        d_log_std[j] += term.d_log_prob * (z[j] * z[j] - 1);
      }
      policy_loss += term.loss;
      entropy_sum += entropy;
      kl_sum += term.kl;
      clipped += term.clipped;
    }
    // The entropy, sum_j log_std_j + const, is the same in every row.
    float* g = network_->log_std().grad().data_ptr<float>();
    for (int j = 0; j < dims; ++j) g[j] = static_cast<float>(d_log_std[j] - loss.ent_coef);
  }

  double value_loss = 0;
  const float* value = floats(value_output);
  float* d_value = d_value_.data_ptr<float>();
  const float* old_value = floats(old_values);
  const float* target = floats(returns);
  for (std::int64_t i = 0; i < rows; ++i) {
    double predicted = value[i];
    double passes = 1.0;
    if (loss.clip_range_vf > 0) {
      const double old = old_value[i];
      const double change = predicted - old;
      predicted = old + std::clamp(change, -loss.clip_range_vf, loss.clip_range_vf);
      passes = std::abs(change) <= loss.clip_range_vf ? 1.0 : 0.0;
    }
    const double error = predicted - target[i];
    value_loss += error * error / b;
    d_value[i] = static_cast<float>(loss.vf_coef * 2 * error / b * passes);
  }

  actor_.backward(observations, actor_learning_, d_policy_output_, /*parameters=*/true,
                  /*input=*/false);
  critic_.backward(observations, critic_learning_, d_value_, /*parameters=*/true,
                   /*input=*/false);

  stats.policy_loss = policy_loss;
  stats.value_loss = value_loss;
  stats.entropy = entropy_sum / b;
  stats.approx_kl = kl_sum / b;
  stats.clip_fraction =
      loss.surrogate == PolicyGradientLoss::Surrogate::kClippedRatio && loss.clip_range > 0
          ? static_cast<double>(clipped) / b
          : 0.0;
}

}  // namespace rl
