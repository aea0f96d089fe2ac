#include "agents/actor_critic/td3_closed_form.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <typeinfo>

namespace rl {
namespace {

const float* floats(const torch::Tensor& t) { return t.data_ptr<float>(); }

ClosedFormMlp relu_mlp(const Mlp& network, bool gradients) {
  return ClosedFormMlp(network->layers(), ClosedFormMlp::Activation::kRelu, gradients);
}

std::optional<ClosedFormMlp> second_critic(const TwinQ& critic, bool gradients) {
  if (!critic->twin()) return std::nullopt;
  return relu_mlp(critic->second(), gradients);
}

/// The actor's network, once all four networks are known to be ones it can take.
Mlp checked_actor(const DeterministicActor& actor, const DeterministicActor& actor_target,
                  const TwinQ& critic, const TwinQ& critic_target) {
  if (!Td3ClosedForm::supports(actor, actor_target, critic, critic_target)) {
    throw std::invalid_argument(
        "Td3ClosedForm: the networks must be DeterministicActorImpls and TwinQImpls, the "
        "critics both twin or both single");
  }
  return actor->network();
}

torch::Tensor contiguous_floats(const torch::Tensor& t) {
  return t.to(torch::kFloat32).contiguous();
}

}  // namespace

bool Td3ClosedForm::supports(const DeterministicActor& actor,
                             const DeterministicActor& actor_target, const TwinQ& critic,
                             const TwinQ& critic_target) {
  const auto builtin_actor = [](const DeterministicActor& a) {
    return typeid(*a.ptr()) == typeid(DeterministicActorImpl);
  };
  const auto builtin_critic = [](const TwinQ& q) { return typeid(*q.ptr()) == typeid(TwinQImpl); };
  return builtin_actor(actor) && builtin_actor(actor_target) && builtin_critic(critic) &&
         builtin_critic(critic_target) && critic->twin() == critic_target->twin();
}

Td3ClosedForm::Td3ClosedForm(DeterministicActor actor, DeterministicActor actor_target,
                             TwinQ critic, TwinQ critic_target)
    : actor_(relu_mlp(checked_actor(actor, actor_target, critic, critic_target), true)),
      actor_target_(relu_mlp(actor_target->network(), false)),
      q1_(relu_mlp(critic->first(), true)),
      target_q1_(relu_mlp(critic_target->first(), false)),
      q2_(second_critic(critic, true)),
      target_q2_(second_critic(critic_target, false)) {}

const torch::Tensor& Td3ClosedForm::act(ClosedFormMlp& network, const torch::Tensor& observations,
                                        ClosedFormMlp::Pass& pass, torch::Tensor& actions) const {
  const torch::Tensor& raw = network.forward(observations, pass);
  ensure_shape(actions, raw.size(0), raw.size(1));
  at::tanh_out(actions, raw);
  return actions;
}

Td3ClosedForm::CriticStep Td3ClosedForm::critic_gradient(const ReplayBatch& batch,
                                                         const torch::Tensor& unit_actions,
                                                         const torch::Tensor& target_noise,
                                                         double sigma, double clip) {
  torch::NoGradGuard no_grad;
  const auto next_observations = contiguous_floats(batch.next_observations);
  act(actor_target_, next_observations, target_actor_pass_, next_actions_);
  if (target_noise.defined()) {
    const auto eps = contiguous_floats(target_noise);
    if (!eps.sizes().equals(next_actions_.sizes())) {
      throw std::invalid_argument("Td3ClosedForm: the target noise must be [B, action dims]");
    }
    // As smoothed_target_actions() computes it, in float.
    float* a = next_actions_.data_ptr<float>();
    const float* e = floats(eps);
    const auto s = static_cast<float>(sigma), c = static_cast<float>(clip);
    for (std::int64_t k = 0; k < next_actions_.numel(); ++k) {
      a[k] = std::clamp(a[k] + std::clamp(s * e[k], -c, c), -1.0f, 1.0f);
    }
  }
  join_columns(next_observations, next_actions_, target_input_);
  const float* next_q1 = floats(target_q1_.forward(target_input_, target_q1_pass_));
  const float* next_q2 =
      target_q2_ ? floats(target_q2_->forward(target_input_, target_q2_pass_)) : next_q1;

  const auto observations = contiguous_floats(batch.observations);
  join_columns(observations, contiguous_floats(unit_actions), critic_input_);
  const float* q1 = floats(q1_.forward(critic_input_, q1_pass_));
  const float* q2 = q2_ ? floats(q2_->forward(critic_input_, q2_pass_)) : q1;

  const auto rows = observations.size(0);
  const auto rewards = contiguous_floats(batch.rewards);
  const auto discounts = contiguous_floats(batch.discounts);
  const auto terminated = contiguous_floats(batch.terminated);
  const float* r = floats(rewards);
  const float* discount = floats(discounts);
  const float* done = floats(terminated);
  ensure_shape(d_q1_, rows, 1);
  ensure_shape(d_q2_, rows, 1);
  float* d1 = d_q1_.data_ptr<float>();
  float* d2 = d_q2_.data_ptr<float>();
  const double b = static_cast<double>(rows);
  // A single critic is both terms of the sum: its gradient counts twice.
  const double per_term = q2_ ? 2.0 / b : 4.0 / b;
  CriticStep step;
  for (std::int64_t i = 0; i < rows; ++i) {
    const float target = r[i] + discount[i] * (1.0f - done[i]) * std::min(next_q1[i], next_q2[i]);
    const double e1 = static_cast<double>(q1[i]) - target;
    const double e2 = static_cast<double>(q2[i]) - target;
    step.loss += (e1 * e1 + e2 * e2) / b;
    step.mean_q += static_cast<double>(q1[i]) / b;
    d1[i] = static_cast<float>(per_term * e1);
    d2[i] = static_cast<float>(per_term * e2);
  }
  q1_.backward(critic_input_, q1_pass_, d_q1_, /*parameters=*/true, /*input=*/false);
  if (q2_) q2_->backward(critic_input_, q2_pass_, d_q2_, /*parameters=*/true, /*input=*/false);
  return step;
}

double Td3ClosedForm::actor_gradient(const torch::Tensor& observations) {
  torch::NoGradGuard no_grad;
  const auto x = contiguous_floats(observations);
  const auto rows = x.size(0);
  act(actor_, x, actor_pass_, actions_);
  join_columns(x, actions_, actor_input_);
  const float* q1 = floats(q1_.forward(actor_input_, q1_pass_));
  ensure_shape(d_q1_, rows, 1);
  const double b = static_cast<double>(rows);
  double loss = 0;
  for (std::int64_t i = 0; i < rows; ++i) loss -= static_cast<double>(q1[i]) / b;
  d_q1_.fill_(static_cast<float>(-1.0 / b));
  const float* d_x = floats(q1_.backward(actor_input_, q1_pass_, d_q1_, false, true));

  const auto dims = actions_.size(1);
  const auto width = actor_input_.size(1);
  const auto obs = width - dims;
  ensure_shape(d_actor_output_, rows, dims);
  float* d_out = d_actor_output_.data_ptr<float>();
  const float* action = floats(actions_);
  for (std::int64_t i = 0; i < rows; ++i) {
    for (std::int64_t j = 0; j < dims; ++j) {
      const double a = action[i * dims + j];
      d_out[i * dims + j] = static_cast<float>(d_x[i * width + obs + j] * (1.0 - a * a));
    }
  }
  actor_.backward(x, actor_pass_, d_actor_output_, /*parameters=*/true, /*input=*/false);
  return loss;
}

double Td3ClosedForm::saturation(const torch::Tensor& observations) {
  torch::NoGradGuard no_grad;
  const auto x = contiguous_floats(observations);
  const float* a = floats(act(actor_, x, actor_pass_, actions_));
  std::int64_t saturated = 0;
  for (std::int64_t k = 0; k < actions_.numel(); ++k) saturated += std::abs(a[k]) > 0.99f;
  return static_cast<double>(saturated) / static_cast<double>(actions_.numel());
}

}  // namespace rl
