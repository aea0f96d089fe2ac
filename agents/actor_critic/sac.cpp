#include "agents/actor_critic/sac.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <typeinfo>

#include "agents/actor_critic/tanh_policy_export.hpp"
#include "agents/learner_checkpoint.hpp"
#include "agents/torch_generator.hpp"
#include "rl/config.hpp"
#include "rl/serialize.hpp"
#include "rl/torch_files.hpp"

namespace rl {

SacConfig::SacConfig() {
  // Stable-Baselines3's SAC defaults (its buffer of a million is cut to what
  // the tasks here use).
  buffer_size = 300000;
  batch_size = 256;
  learning_starts = 100;
  train_freq = 1;
  gradient_steps = 1;
}

void SacConfig::validate() const {
  OffPolicyConfig::validate();
  auto fail = [](const std::string& message) { throw std::invalid_argument("sac: " + message); };
  if (hidden.empty()) fail("hidden must list at least one layer width");
  for (const int width : hidden) {
    if (width <= 0) fail(fmt::format("hidden widths must be positive, got {}", width));
  }
  validate_step_size(learning_rate, "sac: learning_rate", /*counts_episodes=*/false);
  if (!(tau > 0 && tau <= 1)) fail(fmt::format("tau must be in (0, 1], got {}", tau));
  if (target_update_interval < 1) {
    fail(fmt::format("target_update_interval must be at least 1, got {}", target_update_interval));
  }
  if (!(ent_coef > 0) || !std::isfinite(ent_coef)) {
    fail(fmt::format("ent_coef must be a positive number, got {}", ent_coef));
  }
  if (!std::isfinite(target_entropy_per_dim)) fail("target_entropy_per_dim must be finite");
  if (n_step != 1) fail("n_step must be 1 (n-step returns are for discrete actions here)");
  if (prioritized) fail("prioritized replay is not implemented for SAC");
}

void SacConfig::bind(Config& config, const std::string& p) {
  config.bind(p + "hidden", &hidden, "actor and critic ReLU layer widths, e.g. 256,256");
  bind_schedule(config, p + "learning_rate", &learning_rate);
  OffPolicyConfig::bind(config, p);
  config.bind(p + "tau", &tau, "target update rate");
  config.bind(p + "target_update_interval", &target_update_interval,
              "gradient steps between target updates");
  config.bind(p + "ent_coef", &ent_coef, "entropy temperature alpha (its start when learned)");
  config.bind(p + "learn_ent_coef", &learn_ent_coef, "tune alpha toward the target entropy");
  config.bind(p + "target_entropy_per_dim", &target_entropy_per_dim,
              "target entropy per action dimension (-1: -|A|)");
  config.bind(p + "closed_form_gradient", &closed_form_gradient,
              "the built-in networks' gradients in closed form (false: autograd)");
}

Sac::Sac(int observation_size, const Box& action_space, SacConfig config, std::uint64_t seed)
    : OffPolicyAgent({observation_size}, ActionSpec::continuous(action_space.size()),
                     (config.validate(), config), seed, "sac"),
      config_(std::move(config)),
      observation_size_(observation_size),
      actions_(action_space, "sac"),
      target_entropy_(config_.target_entropy_per_dim * action_space.size()),
      init_generator_(make_cpu_generator(derive_seed(seed, "sac weights"))),
      generator_(make_cpu_generator(derive_seed(seed, "sac sampling"))) {}

Sac& Sac::built() {
  if (ent_coef_optimizer_) return *this;  // the last thing built: a failed build is tried again
  with_generator(init_generator_, [&] {
    actor_ = make_actor();
    critic_ = make_critic();
    critic_target_ = make_critic();
  });
  actor_flat_.emplace(*actor_);
  critic_flat_.emplace(*critic_);
  critic_target_flat_.emplace(*critic_target_);
  if (critic_flat_->size() != critic_target_flat_->size()) {
    throw std::logic_error("Sac: make_critic() built critics of different sizes");
  }
  {
    torch::NoGradGuard no_grad;
    critic_target_flat_->values().copy_(critic_flat_->values());
  }
  const double lr = config_.learning_rate.value(0, 0, 0.0);
  actor_optimizer_ = std::make_unique<torch::optim::Adam>(
      std::vector<torch::Tensor>{actor_flat_->values()}, torch::optim::AdamOptions(lr));
  critic_optimizer_ = std::make_unique<torch::optim::Adam>(
      std::vector<torch::Tensor>{critic_flat_->values()}, torch::optim::AdamOptions(lr));
  log_ent_coef_ = torch::full({1}, std::log(config_.ent_coef)).requires_grad_(true);
  if (config_.closed_form_gradient && loss_is_builtin() &&
      SacClosedForm::supports(actor_, critic_, critic_target_)) {
    closed_form_.emplace(actor_, critic_, critic_target_);
    closed_form_state_ = ClosedFormState::kUntried;
  }
  ent_coef_optimizer_ = std::make_unique<torch::optim::Adam>(
      std::vector<torch::Tensor>{log_ent_coef_}, torch::optim::AdamOptions(lr));
  return *this;
}

SquashedGaussianActor Sac::make_actor() const {
  return SquashedGaussianActor(observation_size_, actions_.dims(), config_.hidden);
}

TwinQ Sac::make_critic() const { return TwinQ(observation_size_, actions_.dims(), config_.hidden); }

bool Sac::loss_is_builtin() const { return typeid(*this) == typeid(Sac); }

void Sac::prepare(const VectorEnv<Eigen::VectorXf>& env) {
  if (std::get<Box>(env.single_observation_space()).size() != observation_size_ ||
      !actions_.same_as(std::get<Box>(env.single_action_space()))) {
    throw std::invalid_argument("Sac: the env's spaces do not match the agent's");
  }
  built();
}

double Sac::ent_coef() const {
  if (!log_ent_coef_.defined()) return config_.ent_coef;
  return std::exp(log_ent_coef_.item<double>());
}

std::vector<Eigen::VectorXf> Sac::explore(const torch::Tensor& observations) {
  if (env_steps() < config_.learning_starts) {
    return actions_.uniform(static_cast<std::size_t>(observations.size(0)), rng_);
  }
  torch::NoGradGuard no_grad;
  return actions_.env_actions(built().actor_->sample(observations, generator_).action);
}

std::vector<Eigen::VectorXf> Sac::act_deterministic(const torch::Tensor& observations) {
  torch::NoGradGuard no_grad;
  return actions_.env_actions(built().actor_->deterministic(observations));
}

torch::Tensor Sac::compute_temperature_loss(const torch::Tensor& log_prob) {
  return -(log_ent_coef_ * (log_prob.detach() + target_entropy_)).mean();
}

torch::Tensor Sac::compute_critic_loss(const ReplayBatch& batch, double alpha) {
  torch::Tensor target;
  {
    torch::NoGradGuard no_grad;
    const auto next = actor_->sample(batch.next_observations, generator_);
    const auto next_q =
        critic_target_->min_q(batch.next_observations, next.action) - alpha * next.log_prob;
    target = batch.rewards + batch.discounts * (1.0f - batch.terminated) * next_q;
  }
  const auto [q1, q2] = critic_->forward(batch.observations, actions_.to_unit(batch.actions));
  stats_.mean_q = 0.5 * (q1.mean().item<double>() + q2.mean().item<double>());
  return 0.5 * (torch::mse_loss(q1, target) + torch::mse_loss(q2, target));
}

torch::Tensor Sac::compute_actor_loss(const ReplayBatch& batch, const SquashedSample& sample,
                                      double alpha) {
  return (alpha * sample.log_prob - critic_->min_q(batch.observations, sample.action)).mean();
}

double Sac::update() {
  built();
  const double lr = config_.learning_rate.value(env_steps(), 0, progress());
  for (auto* optimizer :
       {actor_optimizer_.get(), critic_optimizer_.get(), ent_coef_optimizer_.get()}) {
    for (auto& group : optimizer->param_groups()) {
      static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
    }
  }
  const ReplayBatch batch = replay().sample(config_.batch_size);
  const double alpha = ent_coef();
  stats_.ent_coef = alpha;
  if (closed_form_state_ == ClosedFormState::kOn) {
    update_in_closed_form(batch, alpha);
  } else {
    update_by_autograd(batch, alpha);
  }
  if (++gradient_steps_done_ % config_.target_update_interval == 0) {
    torch::NoGradGuard no_grad;
    critic_target_flat_->values().lerp_(critic_flat_->values(), config_.tau);
  }
  count_update();
  return stats_.critic_loss;
}

void Sac::update_by_autograd(const ReplayBatch& batch, double alpha) {
  bool compare = closed_form_state_ == ClosedFormState::kUntried;
  const torch::Tensor generator_start = compare ? generator_.get_state() : torch::Tensor();
  const SquashedSample sample = actor_->sample(batch.observations, generator_);
  stats_.entropy = -sample.log_prob.mean().item<double>();
  stats_.saturation = (sample.action.abs() > 0.99f).to(torch::kFloat32).mean().item<double>();
  if (config_.learn_ent_coef) {
    const auto loss = compute_temperature_loss(sample.log_prob);
    ent_coef_optimizer_->zero_grad();
    loss.backward();
    ent_coef_optimizer_->step();
    stats_.temperature_loss = loss.item<double>();
  }

  const auto critic_loss = compute_critic_loss(batch, alpha);
  critic_flat_->zero_grad();
  critic_loss.backward();
  if (compare) {
    compare = closed_form_agrees(*critic_flat_, "sac", "critic", [&] {
      // The same two draws of noise as the autograd pass took.
      const auto generator_now = generator_.get_state();
      generator_.set_state(generator_start);
      const auto rows = batch.observations.size(0);
      const auto noise = at::randn({rows, actions_.dims()}, generator_);
      const auto next_noise = at::randn({rows, actions_.dims()}, generator_);
      generator_.set_state(generator_now);
      closed_form_->sample(batch.observations, noise);
      closed_form_->critic_gradient(batch, actions_.to_unit(batch.actions), next_noise, alpha);
    });
  }
  critic_optimizer_->step();
  stats_.critic_loss = critic_loss.item<double>();

  // The actor's loss also reaches the critics' gradients, which the next
  // critic step zeroes first.
  const auto actor_loss = compute_actor_loss(batch, sample, alpha);
  actor_flat_->zero_grad();
  actor_loss.backward();
  if (compare) {
    compare = closed_form_agrees(*actor_flat_, "sac", "actor",
                                 [&] { closed_form_->actor_gradient(alpha); });
  }
  actor_optimizer_->step();
  stats_.actor_loss = actor_loss.item<double>();
  if (closed_form_state_ == ClosedFormState::kUntried) {
    closed_form_state_ = compare ? ClosedFormState::kOn : ClosedFormState::kOff;
  }
}

void Sac::update_in_closed_form(const ReplayBatch& batch, double alpha) {
  // Drawn in the order the autograd pass draws them: this sample's, then the next actions'.
  const auto rows = batch.observations.size(0);
  const auto noise = at::randn({rows, actions_.dims()}, generator_);
  const auto next_noise = at::randn({rows, actions_.dims()}, generator_);
  closed_form_->sample(batch.observations, noise);
  stats_.entropy = closed_form_->sample_entropy();
  stats_.saturation = closed_form_->sample_saturation();
  if (config_.learn_ent_coef) step_temperature_in_closed_form(-stats_.entropy);

  const auto critic =
      closed_form_->critic_gradient(batch, actions_.to_unit(batch.actions), next_noise, alpha);
  critic_optimizer_->step();
  stats_.critic_loss = critic.loss;
  stats_.mean_q = critic.mean_q;

  stats_.actor_loss = closed_form_->actor_gradient(alpha);
  actor_optimizer_->step();
}

void Sac::step_temperature_in_closed_form(double mean_log_prob) {
  torch::NoGradGuard no_grad;
  const double gap = mean_log_prob + target_entropy_;
  auto& gradient = log_ent_coef_.mutable_grad();
  if (!gradient.defined()) gradient = torch::zeros_like(log_ent_coef_);
  gradient.fill_(-gap);
  stats_.temperature_loss = -log_ent_coef_.item<double>() * gap;
  ent_coef_optimizer_->step();
}

void Sac::save_learner(const std::filesystem::path& folder, std::ostream& state) const {
  save_tensor_archive(folder / "networks.pt", {{"actor", actor_flat_->values()},
                                               {"critic", critic_flat_->values()},
                                               {"critic_target", critic_target_flat_->values()},
                                               {"log_ent_coef", log_ent_coef_},
                                               {"generator", generator_.get_state()}});
  save_value(*actor_optimizer_, folder / "actor_optimizer.pt");
  save_value(*critic_optimizer_, folder / "critic_optimizer.pt");
  save_value(*ent_coef_optimizer_, folder / "ent_coef_optimizer.pt");
  state << gradient_steps_done_ << ' ' << static_cast<int>(closed_form_state_) << ' ';
  for (const double value : {stats_.critic_loss, stats_.actor_loss, stats_.temperature_loss,
                             stats_.ent_coef, stats_.entropy, stats_.mean_q, stats_.saturation}) {
    write_exact(state, value);
  }
}

void Sac::load_learner(const std::filesystem::path& folder, std::istream& state) {
  const auto file = folder / "networks.pt";
  const auto saved =
      load_tensor_archive(file, {"actor", "critic", "critic_target", "log_ent_coef", "generator"});
  restore_flat(*actor_flat_, saved[0], file, "actor");
  restore_flat(*critic_flat_, saved[1], file, "critic");
  restore_flat(*critic_target_flat_, saved[2], file, "critic_target");
  {
    torch::NoGradGuard no_grad;
    log_ent_coef_.copy_(saved[3]);
  }
  generator_.set_state(saved[4]);
  load_value(*actor_optimizer_, folder / "actor_optimizer.pt");
  load_value(*critic_optimizer_, folder / "critic_optimizer.pt");
  load_value(*ent_coef_optimizer_, folder / "ent_coef_optimizer.pt");
  state >> gradient_steps_done_;
  closed_form_state_ =
      read_closed_form_state(state, closed_form_.has_value(), (folder / "state.txt").string());
  for (double* value : {&stats_.critic_loss, &stats_.actor_loss, &stats_.temperature_loss,
                        &stats_.ent_coef, &stats_.entropy, &stats_.mean_q, &stats_.saturation}) {
    *value = read_exact(state);
  }
}

void Sac::export_policy(const std::filesystem::path& path) {
  const SquashedGaussianActor network = actor();
  if (typeid(*network.ptr()) != typeid(SquashedGaussianActorImpl)) {
    throw std::logic_error(
        "Sac::export_policy: make_actor() returned an actor of another type, which the "
        "built-in export cannot write out; override export_policy() for it");
  }
  save_tanh_policy(network->network(), actions_.box(), path);
}

}  // namespace rl
