#include "agents/actor_critic/td3.hpp"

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

Td3Config::Td3Config() {
  // Stable-Baselines3's TD3 defaults (its buffer of a million is cut to what
  // the tasks here use).
  buffer_size = 300000;
  batch_size = 256;
  learning_starts = 100;
  train_freq = 1;
  gradient_steps = 1;
}

Td3Config ddpg_config() {
  Td3Config config;
  config.twin_critics = false;
  config.policy_delay = 1;
  config.target_policy_noise = 0.0;
  return config;
}

void Td3Config::validate() const {
  OffPolicyConfig::validate();
  auto fail = [](const std::string& message) { throw std::invalid_argument("td3: " + message); };
  if (hidden.empty()) fail("hidden must list at least one layer width");
  for (const int width : hidden) {
    if (width <= 0) fail(fmt::format("hidden widths must be positive, got {}", width));
  }
  validate_step_size(learning_rate, "td3: learning_rate", /*counts_episodes=*/false);
  if (!(tau > 0 && tau <= 1)) fail(fmt::format("tau must be in (0, 1], got {}", tau));
  if (policy_delay < 1) fail(fmt::format("policy_delay must be at least 1, got {}", policy_delay));
  for (const auto& [name, value] : {std::pair{"target_policy_noise", target_policy_noise},
                                    std::pair{"target_noise_clip", target_noise_clip},
                                    std::pair{"action_noise", action_noise}}) {
    if (!(value >= 0) || !std::isfinite(value)) {
      fail(fmt::format("{} must be a number >= 0, got {}", name, value));
    }
  }
  if (action_noise_type != "normal" && action_noise_type != "ornstein_uhlenbeck" &&
      action_noise_type != "parameter") {
    fail(fmt::format("action_noise_type must be normal, ornstein_uhlenbeck or parameter, got '{}'",
                     action_noise_type));
  }
  if (parameter_noise_interval < 1) {
    fail(fmt::format("parameter_noise_interval must be at least 1, got {}",
                     parameter_noise_interval));
  }
  if (!(ou_dt > 0) || !(ou_theta >= 0) || !(ou_theta * ou_dt <= 1)) {
    fail(
        fmt::format("ou_dt must be > 0 and ou_theta >= 0 with ou_theta x ou_dt <= 1, got {} "
                    "and {}",
                    ou_dt, ou_theta));
  }
  if (n_step != 1) fail("n_step must be 1 (n-step returns are for discrete actions here)");
  if (prioritized) fail("prioritized replay is not implemented for TD3");
}

void Td3Config::bind(Config& config, const std::string& p) {
  config.bind(p + "hidden", &hidden, "actor and critic ReLU layer widths, e.g. 400,300");
  bind_schedule(config, p + "learning_rate", &learning_rate);
  OffPolicyConfig::bind(config, p);
  config.bind(p + "tau", &tau, "target update rate");
  config.bind(p + "policy_delay", &policy_delay, "critic updates per actor update");
  config.bind(p + "target_policy_noise", &target_policy_noise,
              "std of the target action's noise, in [-1, 1] units (0: no smoothing)");
  config.bind(p + "target_noise_clip", &target_noise_clip, "that noise clipped to +-this");
  config.bind(p + "action_noise", &action_noise, "std of the exploration noise, in [-1, 1] units");
  config.bind(p + "action_noise_type", &action_noise_type,
              "normal (independent each step), ornstein_uhlenbeck (a random walk per episode) or "
              "parameter (perturbed actor weights per episode)");
  config.bind(p + "ou_theta", &ou_theta, "Ornstein-Uhlenbeck mean reversion rate");
  config.bind(p + "ou_dt", &ou_dt, "Ornstein-Uhlenbeck time step");
  config.bind(p + "parameter_noise_interval", &parameter_noise_interval,
              "env steps between adaptations of the parameter noise's scale");
  config.bind(p + "twin_critics", &twin_critics, "two critics, the smaller target (false: DDPG)");
  config.bind(p + "closed_form_gradient", &closed_form_gradient,
              "the built-in networks' gradients in closed form (false: autograd)");
}

torch::Tensor ornstein_uhlenbeck_step(const torch::Tensor& state, const torch::Tensor& draws,
                                      double sigma, double theta, double dt) {
  return state - theta * dt * state + sigma * std::sqrt(dt) * draws;
}

torch::Tensor smoothed_target_actions(const torch::Tensor& actions, const torch::Tensor& noise,
                                      double sigma, double clip) {
  return (actions + (sigma * noise).clamp(-clip, clip)).clamp(-1.0, 1.0);
}

Td3::Td3(int observation_size, const Box& action_space, Td3Config config, std::uint64_t seed)
    : OffPolicyAgent({observation_size}, ActionSpec::continuous(action_space.size()),
                     (config.validate(), config), seed, "td3"),
      config_(std::move(config)),
      observation_size_(observation_size),
      actions_(action_space, "td3"),
      init_generator_(make_cpu_generator(derive_seed(seed, "td3 weights"))),
      generator_(make_cpu_generator(derive_seed(seed, "td3 noise"))) {}

Td3& Td3::built() {
  if (critic_optimizer_) return *this;  // the last thing built: a failed build is tried again
  with_generator(init_generator_, [&] {
    actor_ = make_actor();
    actor_target_ = make_actor();
    critic_ = make_critic();
    critic_target_ = make_critic();
    perturbed_actor_ = make_actor();  // last: the others' weights are as without it
  });
  perturbed_flat_.emplace(*perturbed_actor_);
  actor_flat_.emplace(*actor_);
  actor_target_flat_.emplace(*actor_target_);
  critic_flat_.emplace(*critic_);
  critic_target_flat_.emplace(*critic_target_);
  if (actor_flat_->size() != actor_target_flat_->size() ||
      actor_flat_->size() != perturbed_flat_->size() ||
      critic_flat_->size() != critic_target_flat_->size()) {
    throw std::logic_error("Td3: make_actor() or make_critic() built networks of different sizes");
  }
  {
    torch::NoGradGuard no_grad;
    actor_target_flat_->values().copy_(actor_flat_->values());
    critic_target_flat_->values().copy_(critic_flat_->values());
  }
  const double lr = config_.learning_rate.value(0, 0, 0.0);
  actor_optimizer_ = std::make_unique<torch::optim::Adam>(
      std::vector<torch::Tensor>{actor_flat_->values()}, torch::optim::AdamOptions(lr));
  if (config_.closed_form_gradient && loss_is_builtin() &&
      Td3ClosedForm::supports(actor_, actor_target_, critic_, critic_target_)) {
    closed_form_.emplace(actor_, actor_target_, critic_, critic_target_);
    closed_form_state_ = ClosedFormState::kUntried;
  }
  critic_optimizer_ = std::make_unique<torch::optim::Adam>(
      std::vector<torch::Tensor>{critic_flat_->values()}, torch::optim::AdamOptions(lr));
  return *this;
}

bool Td3::loss_is_builtin() const { return typeid(*this) == typeid(Td3); }

DeterministicActor Td3::make_actor() const {
  return DeterministicActor(observation_size_, actions_.dims(), config_.hidden);
}

TwinQ Td3::make_critic() const {
  return TwinQ(observation_size_, actions_.dims(), config_.hidden, config_.twin_critics);
}

void Td3::prepare(const VectorEnv<Eigen::VectorXf>& env) {
  if (std::get<Box>(env.single_observation_space()).size() != observation_size_ ||
      !actions_.same_as(std::get<Box>(env.single_action_space()))) {
    throw std::invalid_argument("Td3: the env's spaces do not match the agent's");
  }
  built();
  noise_state_ = torch::zeros({env.num_envs(), actions_.dims()});
  parameter_sigma_ = config_.action_noise;
  // Only parameter noise draws a perturbation: the other kinds' runs keep the
  // generator's stream they had before it existed.
  if (config_.action_noise_type == "parameter") perturb_actor();
}

void Td3::on_episode_end(int env_index) {
  noise_state_[env_index].zero_();
  // One perturbation serves every env; any episode's end draws the next.
  if (config_.action_noise_type == "parameter") perturb_actor();
}

void Td3::perturb_actor() {
  torch::NoGradGuard no_grad;
  const auto& values = actor_flat_->values();
  const auto draws = at::randn(values.sizes(), generator_, values.options());
  perturbed_flat_->values().copy_(values + parameter_sigma_ * draws);
}

void Td3::adapt_parameter_noise() {
  if (replay().size() == 0) return;  // nothing to measure the distance on yet
  torch::NoGradGuard no_grad;
  const auto observations = replay().sample(config_.batch_size).observations;
  const double distance = (actor_->forward(observations) - perturbed_actor_->forward(observations))
                              .pow(2)
                              .mean()
                              .sqrt()
                              .item<double>();
  // Plappert et al.'s rule: grow the scale by 1.01 while the actions differ by
  // less than the target, shrink it otherwise.
  parameter_sigma_ =
      distance < config_.action_noise ? parameter_sigma_ * 1.01 : parameter_sigma_ / 1.01;
}

std::vector<Eigen::VectorXf> Td3::explore(const torch::Tensor& observations) {
  if (env_steps() < config_.learning_starts) {
    return actions_.uniform(static_cast<std::size_t>(observations.size(0)), rng_);
  }
  torch::NoGradGuard no_grad;
  if (config_.action_noise_type == "parameter") {
    if (env_steps() % config_.parameter_noise_interval < observations.size(0)) {
      adapt_parameter_noise();
    }
    return actions_.env_actions(built().perturbed_actor_->forward(observations));
  }
  const auto mean = built().actor_->forward(observations);
  const auto draws = at::randn(mean.sizes(), generator_, mean.options());
  if (config_.action_noise_type == "normal") {
    return actions_.env_actions((mean + config_.action_noise * draws).clamp(-1.0, 1.0));
  }
  if (!noise_state_.defined() || !noise_state_.sizes().equals(mean.sizes())) {
    throw std::logic_error("Td3::explore: observations for other envs than begin() was given");
  }
  noise_state_ = ornstein_uhlenbeck_step(noise_state_, draws, config_.action_noise,
                                         config_.ou_theta, config_.ou_dt);
  return actions_.env_actions((mean + noise_state_).clamp(-1.0, 1.0));
}

std::vector<Eigen::VectorXf> Td3::act_deterministic(const torch::Tensor& observations) {
  torch::NoGradGuard no_grad;
  return actions_.env_actions(built().actor_->forward(observations));
}

torch::Tensor Td3::draw_target_noise(std::int64_t rows) {
  if (config_.target_policy_noise <= 0) return {};
  return at::randn({rows, actions_.dims()}, generator_);
}

torch::Tensor Td3::compute_critic_loss(const ReplayBatch& batch) {
  torch::Tensor target;
  {
    torch::NoGradGuard no_grad;
    auto next_actions = actor_target_->forward(batch.next_observations);
    const auto noise = draw_target_noise(next_actions.size(0));
    if (noise.defined()) {
      next_actions = smoothed_target_actions(next_actions, noise, config_.target_policy_noise,
                                             config_.target_noise_clip);
    }
    const auto next_q = critic_target_->min_q(batch.next_observations, next_actions);
    target = batch.rewards + batch.discounts * (1.0f - batch.terminated) * next_q;
  }
  const auto [q1, q2] = critic_->forward(batch.observations, actions_.to_unit(batch.actions));
  stats_.mean_q = q1.mean().item<double>();
  return torch::mse_loss(q1, target) + torch::mse_loss(q2, target);
}

torch::Tensor Td3::compute_actor_loss(const ReplayBatch& batch) {
  return -critic_->q1(batch.observations, actor_->forward(batch.observations)).mean();
}

double Td3::update() {
  built();
  const double lr = config_.learning_rate.value(env_steps(), 0, progress());
  for (auto* optimizer : {actor_optimizer_.get(), critic_optimizer_.get()}) {
    for (auto& group : optimizer->param_groups()) {
      static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
    }
  }
  const ReplayBatch batch = replay().sample(config_.batch_size);
  const bool actor_step = ++critic_updates_ % config_.policy_delay == 0;
  if (closed_form_state_ == ClosedFormState::kOn) {
    update_in_closed_form(batch, actor_step);
  } else {
    update_by_autograd(batch, actor_step);
  }
  if (actor_step) {
    torch::NoGradGuard no_grad;
    critic_target_flat_->values().lerp_(critic_flat_->values(), config_.tau);
    actor_target_flat_->values().lerp_(actor_flat_->values(), config_.tau);
  }
  count_update();
  return stats_.critic_loss;
}

void Td3::update_by_autograd(const ReplayBatch& batch, bool actor_step) {
  const bool compare = closed_form_state_ == ClosedFormState::kUntried;
  const torch::Tensor generator_start = compare ? generator_.get_state() : torch::Tensor();
  const auto critic_loss = compute_critic_loss(batch);
  critic_flat_->zero_grad();
  critic_loss.backward();
  if (compare && !closed_form_agrees(*critic_flat_, "td3", "critic", [&] {
        // The same draws of target noise as the autograd pass took.
        const auto generator_now = generator_.get_state();
        generator_.set_state(generator_start);
        const auto noise = draw_target_noise(batch.observations.size(0));
        generator_.set_state(generator_now);
        closed_form_->critic_gradient(batch, actions_.to_unit(batch.actions), noise,
                                      config_.target_policy_noise, config_.target_noise_clip);
      })) {
    closed_form_state_ = ClosedFormState::kOff;
  }
  critic_optimizer_->step();
  stats_.critic_loss = critic_loss.item<double>();
  if (!actor_step) return;

  const auto actor_loss = compute_actor_loss(batch);
  actor_flat_->zero_grad();
  actor_loss.backward();  // also into the critics' gradients, zeroed before their next step
  if (closed_form_state_ == ClosedFormState::kUntried) {
    const bool agrees = closed_form_agrees(
        *actor_flat_, "td3", "actor", [&] { closed_form_->actor_gradient(batch.observations); });
    closed_form_state_ = agrees ? ClosedFormState::kOn : ClosedFormState::kOff;
  }
  actor_optimizer_->step();
  stats_.actor_loss = actor_loss.item<double>();
  torch::NoGradGuard no_grad;
  stats_.saturation =
      (actor_->forward(batch.observations).abs() > 0.99f).to(torch::kFloat32).mean().item<double>();
}

void Td3::update_in_closed_form(const ReplayBatch& batch, bool actor_step) {
  const auto noise = draw_target_noise(batch.observations.size(0));
  const auto critic =
      closed_form_->critic_gradient(batch, actions_.to_unit(batch.actions), noise,
                                    config_.target_policy_noise, config_.target_noise_clip);
  critic_optimizer_->step();
  stats_.critic_loss = critic.loss;
  stats_.mean_q = critic.mean_q;
  if (!actor_step) return;
  stats_.actor_loss = closed_form_->actor_gradient(batch.observations);
  actor_optimizer_->step();
  stats_.saturation = closed_form_->saturation(batch.observations);
}

void Td3::save_learner(const std::filesystem::path& folder, std::ostream& state) const {
  save_tensor_archive(folder / "networks.pt", {{"actor", actor_flat_->values()},
                                               {"actor_target", actor_target_flat_->values()},
                                               {"critic", critic_flat_->values()},
                                               {"critic_target", critic_target_flat_->values()},
                                               {"generator", generator_.get_state()},
                                               {"exploration_noise", noise_state_},
                                               {"perturbed_actor", perturbed_flat_->values()}});
  save_value(*actor_optimizer_, folder / "actor_optimizer.pt");
  save_value(*critic_optimizer_, folder / "critic_optimizer.pt");
  state << critic_updates_ << ' ' << static_cast<int>(closed_form_state_) << ' ';
  write_exact(state, parameter_sigma_);
  for (const double value :
       {stats_.critic_loss, stats_.actor_loss, stats_.mean_q, stats_.saturation}) {
    write_exact(state, value);
  }
}

void Td3::load_learner(const std::filesystem::path& folder, std::istream& state) {
  const auto file = folder / "networks.pt";
  const auto saved =
      load_tensor_archive(file, {"actor", "actor_target", "critic", "critic_target", "generator",
                                 "exploration_noise", "perturbed_actor"});
  restore_flat(*actor_flat_, saved[0], file, "actor");
  restore_flat(*actor_target_flat_, saved[1], file, "actor_target");
  restore_flat(*critic_flat_, saved[2], file, "critic");
  restore_flat(*critic_target_flat_, saved[3], file, "critic_target");
  generator_.set_state(saved[4]);
  if (!saved[5].sizes().equals(noise_state_.sizes())) {
    throw std::runtime_error(fmt::format(
        "{}: exploration_noise holds {} values, not one per env and action dimension ({})",
        file.string(), saved[5].numel(), noise_state_.numel()));
  }
  noise_state_.copy_(saved[5]);
  restore_flat(*perturbed_flat_, saved[6], file, "perturbed_actor");
  load_value(*actor_optimizer_, folder / "actor_optimizer.pt");
  load_value(*critic_optimizer_, folder / "critic_optimizer.pt");
  state >> critic_updates_;
  closed_form_state_ =
      read_closed_form_state(state, closed_form_.has_value(), (folder / "state.txt").string());
  parameter_sigma_ = read_exact(state);
  for (double* value :
       {&stats_.critic_loss, &stats_.actor_loss, &stats_.mean_q, &stats_.saturation}) {
    *value = read_exact(state);
  }
}

void Td3::export_policy(const std::filesystem::path& path) {
  const DeterministicActor network = actor();
  if (typeid(*network.ptr()) != typeid(DeterministicActorImpl)) {
    throw std::logic_error(
        "Td3::export_policy: make_actor() returned an actor of another type, which the "
        "built-in export cannot write out; override export_policy() for it");
  }
  save_tanh_policy(network->network(), actions_.box(), path);
}

}  // namespace rl
