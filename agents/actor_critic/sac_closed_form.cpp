#include "agents/actor_critic/sac_closed_form.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <typeinfo>

namespace rl {
namespace {

constexpr double kLogSqrtTwoPi = 0.91893853320467274178;  // log(sqrt(2 pi))
constexpr double kLogTwo = 0.69314718055994530942;

const float* floats(const torch::Tensor& t) { return t.data_ptr<float>(); }

/// log(1 + e^x) without overflow.
double softplus(double x) { return x > 0 ? x + std::log1p(std::exp(-x)) : std::log1p(std::exp(x)); }

ClosedFormMlp relu_mlp(const Mlp& network, bool gradients) {
  return ClosedFormMlp(network->layers(), ClosedFormMlp::Activation::kRelu, gradients);
}

}  // namespace

bool SacClosedForm::supports(const SquashedGaussianActor& actor, const TwinQ& critic,
                             const TwinQ& critic_target) {
  const auto builtin_twin = [](const TwinQ& q) {
    return typeid(*q.ptr()) == typeid(TwinQImpl) && q->twin();
  };
  return typeid(*actor.ptr()) == typeid(SquashedGaussianActorImpl) && builtin_twin(critic) &&
         builtin_twin(critic_target);
}

namespace {

/// The actor's action dims, once the networks are known to be ones it can take.
int checked_dims(const SquashedGaussianActor& actor, const TwinQ& critic,
                 const TwinQ& critic_target) {
  if (!SacClosedForm::supports(actor, critic, critic_target)) {
    throw std::invalid_argument(
        "SacClosedForm: the networks must be a SquashedGaussianActorImpl and twin TwinQImpls");
  }
  return actor->action_dims();
}

}  // namespace

SacClosedForm::SacClosedForm(SquashedGaussianActor actor, TwinQ critic, TwinQ critic_target)
    : dims_(checked_dims(actor, critic, critic_target)),
      actor_(relu_mlp(actor->network(), true)),
      q1_(relu_mlp(critic->first(), true)),
      q2_(relu_mlp(critic->second(), true)),
      target_q1_(relu_mlp(critic_target->first(), false)),
      target_q2_(relu_mlp(critic_target->second(), false)) {}

void SacClosedForm::draw(const torch::Tensor& observations, const torch::Tensor& noise, Draw& d) {
  d.observations = observations.to(torch::kFloat32).contiguous();
  const auto rows = d.observations.size(0);
  const auto eps = noise.to(torch::kFloat32).contiguous();
  if (eps.dim() != 2 || eps.size(0) != rows || eps.size(1) != dims_) {
    throw std::invalid_argument("SacClosedForm: the noise must be [B, action dims]");
  }
  const float* out = floats(actor_.forward(d.observations, d.pass));
  ensure_shape(d.sample.action, rows, dims_);
  ensure_shape(d.spread, rows, dims_);
  ensure_shape(d.clamped, rows, dims_);
  if (!d.sample.log_prob.defined() || d.sample.log_prob.size(0) != rows) {
    d.sample.log_prob = torch::empty({rows}, torch::kFloat32);
  }
  float* action = d.sample.action.data_ptr<float>();
  float* spread = d.spread.data_ptr<float>();
  float* clamped = d.clamped.data_ptr<float>();
  float* log_prob = d.sample.log_prob.data_ptr<float>();
  const float* e = floats(eps);
  constexpr auto kMin = static_cast<float>(SquashedGaussianActorImpl::kLogStdMin);
  constexpr auto kMax = static_cast<float>(SquashedGaussianActorImpl::kLogStdMax);
  double log_prob_sum = 0;
  std::int64_t saturated = 0;
  for (std::int64_t i = 0; i < rows; ++i) {
    double total = 0;
    for (int j = 0; j < dims_; ++j) {
      const float mean = out[i * 2 * dims_ + j];
      const float raw_log_std = out[i * 2 * dims_ + dims_ + j];
      const float log_std = std::clamp(raw_log_std, kMin, kMax);
      const auto k = i * dims_ + j;
      spread[k] = std::exp(log_std) * e[k];
      const float u = mean + spread[k];
      action[k] = std::tanh(u);
      clamped[k] = raw_log_std < kMin || raw_log_std > kMax ? 1.0f : 0.0f;
      const double z = (static_cast<double>(u) - mean) * std::exp(-static_cast<double>(log_std));
      total += -0.5 * z * z - log_std - kLogSqrtTwoPi - 2.0 * (kLogTwo - u - softplus(-2.0 * u));
      saturated += std::abs(action[k]) > 0.99f;
    }
    log_prob[i] = static_cast<float>(total);
    log_prob_sum += total;
  }
  d.entropy = -log_prob_sum / static_cast<double>(rows);
  d.saturation = static_cast<double>(saturated) / static_cast<double>(rows * dims_);
}

const SquashedSample& SacClosedForm::sample(const torch::Tensor& observations,
                                            const torch::Tensor& noise) {
  torch::NoGradGuard no_grad;
  draw(observations, noise, current_);
  return current_.sample;
}

SacClosedForm::CriticStep SacClosedForm::critic_gradient(const ReplayBatch& batch,
                                                         const torch::Tensor& unit_actions,
                                                         const torch::Tensor& next_noise,
                                                         double alpha) {
  torch::NoGradGuard no_grad;
  draw(batch.next_observations, next_noise, next_);
  join_columns(next_.observations, next_.sample.action, target_input_);
  const float* next_q1 = floats(target_q1_.forward(target_input_, target_q1_pass_));
  const float* next_q2 = floats(target_q2_.forward(target_input_, target_q2_pass_));

  const auto observations = batch.observations.to(torch::kFloat32).contiguous();
  join_columns(observations, unit_actions.to(torch::kFloat32).contiguous(), critic_input_);
  const float* q1 = floats(q1_.forward(critic_input_, q1_pass_));
  const float* q2 = floats(q2_.forward(critic_input_, q2_pass_));

  const auto rows = observations.size(0);
  const auto rewards = batch.rewards.to(torch::kFloat32).contiguous();
  const auto discounts = batch.discounts.to(torch::kFloat32).contiguous();
  const auto terminated = batch.terminated.to(torch::kFloat32).contiguous();
  const float* r = floats(rewards);
  const float* discount = floats(discounts);
  const float* done = floats(terminated);
  const float* next_log_prob = floats(next_.sample.log_prob);
  ensure_shape(d_q1_, rows, 1);
  ensure_shape(d_q2_, rows, 1);
  float* d1 = d_q1_.data_ptr<float>();
  float* d2 = d_q2_.data_ptr<float>();
  const double b = static_cast<double>(rows);
  CriticStep step;
  for (std::int64_t i = 0; i < rows; ++i) {
    const float soft_next =
        std::min(next_q1[i], next_q2[i]) - static_cast<float>(alpha) * next_log_prob[i];
    const float target = r[i] + discount[i] * (1.0f - done[i]) * soft_next;
    const double e1 = static_cast<double>(q1[i]) - target;
    const double e2 = static_cast<double>(q2[i]) - target;
    step.loss += 0.5 * (e1 * e1 + e2 * e2) / b;
    step.mean_q += 0.5 * (static_cast<double>(q1[i]) + q2[i]) / b;
    d1[i] = static_cast<float>(e1 / b);
    d2[i] = static_cast<float>(e2 / b);
  }
  q1_.backward(critic_input_, q1_pass_, d_q1_, /*parameters=*/true, /*input=*/false);
  q2_.backward(critic_input_, q2_pass_, d_q2_, /*parameters=*/true, /*input=*/false);
  return step;
}

double SacClosedForm::actor_gradient(double alpha) {
  torch::NoGradGuard no_grad;
  if (!current_.observations.defined()) {
    throw std::logic_error("SacClosedForm::actor_gradient before sample()");
  }
  const auto rows = current_.observations.size(0);
  join_columns(current_.observations, current_.sample.action, actor_input_);
  const float* q1 = floats(q1_.forward(actor_input_, q1_pass_));
  const float* q2 = floats(q2_.forward(actor_input_, q2_pass_));
  ensure_shape(d_q1_, rows, 1);
  ensure_shape(d_q2_, rows, 1);
  float* d1 = d_q1_.data_ptr<float>();
  float* d2 = d_q2_.data_ptr<float>();
  const float* log_prob = floats(current_.sample.log_prob);
  const double b = static_cast<double>(rows);
  double loss = 0;
  for (std::int64_t i = 0; i < rows; ++i) {
    // min sends the gradient to the smaller estimate, half to each on a tie.
    const double to_first = q1[i] < q2[i] ? 1.0 : q1[i] == q2[i] ? 0.5 : 0.0;
    d1[i] = static_cast<float>(-to_first / b);
    d2[i] = static_cast<float>(-(1.0 - to_first) / b);
    loss += (alpha * log_prob[i] - std::min(q1[i], q2[i])) / b;
  }
  const float* d_x1 = floats(q1_.backward(actor_input_, q1_pass_, d_q1_, false, true));
  const float* d_x2 = floats(q2_.backward(actor_input_, q2_pass_, d_q2_, false, true));

  ensure_shape(d_actor_output_, rows, 2 * dims_);
  float* d_out = d_actor_output_.data_ptr<float>();
  const float* action = floats(current_.sample.action);
  const float* spread = floats(current_.spread);
  const float* clamped = floats(current_.clamped);
  const auto width = actor_input_.size(1);
  const auto obs = width - dims_;
  for (std::int64_t i = 0; i < rows; ++i) {
    for (int j = 0; j < dims_; ++j) {
      const auto k = i * dims_ + j;
      const double a = action[k];
      const double d_action =
          static_cast<double>(d_x1[i * width + obs + j]) + d_x2[i * width + obs + j];
      const double d_u = 2.0 * alpha * a / b + d_action * (1.0 - a * a);
      d_out[i * 2 * dims_ + j] = static_cast<float>(d_u);
      d_out[i * 2 * dims_ + dims_ + j] =
          clamped[k] != 0.0f ? 0.0f : static_cast<float>(d_u * spread[k] - alpha / b);
    }
  }
  actor_.backward(current_.observations, current_.pass, d_actor_output_, /*parameters=*/true,
                  /*input=*/false);
  return loss;
}

}  // namespace rl
