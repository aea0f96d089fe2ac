#include "agents/value_based/dqn.hpp"

#include <fmt/format.h>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <typeinfo>

#include "agents/learner_checkpoint.hpp"
#include "agents/torch_generator.hpp"
#include "agents/value_based/distributional.hpp"
#include "agents/value_based/q_policy_export.hpp"
#include "rl/config.hpp"
#include "rl/files.hpp"
#include "rl/serialize.hpp"
#include "rl/torch_files.hpp"

namespace rl {

void DqnConfig::validate() const {
  OffPolicyConfig::validate();
  auto fail = [](const std::string& message) { throw std::invalid_argument(message); };
  if (hidden.empty()) fail("hidden must list at least one layer width");
  for (int width : hidden) {
    if (width <= 0) fail(fmt::format("hidden widths must be positive, got {}", width));
  }
  validate_step_size(learning_rate, "learning_rate", /*counts_episodes=*/false);
  if (target_update_interval <= 0) {
    fail(fmt::format("target_update_interval must be positive, got {}", target_update_interval));
  }
  if (!(tau > 0 && tau <= 1)) fail(fmt::format("tau must be in (0, 1], got {}", tau));
  epsilon.validate("epsilon");
  if (!epsilon.is_constant() && epsilon.unit != "step") fail("epsilon.unit must be step for DQN");
  if (loss != "huber" && loss != "mse") fail("loss must be huber or mse, got " + loss);
  if (!(max_grad_norm >= 0)) fail(fmt::format("max_grad_norm must be >= 0, got {}", max_grad_norm));
  if (distributional != "none" && distributional != "c51" && distributional != "qr") {
    fail("distributional must be none, c51 or qr, got " + distributional);
  }
  if (distributional != "none" && loss != "huber") {
    fail("loss: " + loss + " is for distributional: none; " + distributional +
         " has its own loss (leave loss at huber)");
  }
  if (distributional == "c51" && atoms < 2)
    fail(fmt::format("c51 needs atoms >= 2, got {}", atoms));
  if (distributional == "qr" && atoms < 1) fail(fmt::format("qr needs atoms >= 1, got {}", atoms));
  if (distributional == "c51" && !(v_min < v_max)) {
    fail(fmt::format("c51 needs v_min < v_max, got {} and {}", v_min, v_max));
  }
  if (noisy && !(noisy_sigma > 0)) {
    fail(fmt::format("noisy_sigma must be positive, got {}", noisy_sigma));
  }
}

ValueDistribution DqnConfig::value_distribution() const {
  if (distributional == "c51") return ValueDistribution::kCategorical;
  if (distributional == "qr") return ValueDistribution::kQuantile;
  return ValueDistribution::kExpected;
}

void DqnConfig::bind(Config& config, const std::string& p) {
  config.bind(p + "hidden", &hidden, "Q-network ReLU layer widths, e.g. 64,64");
  config.bind(p + "dueling", &dueling, "dueling head");
  bind_schedule(config, p + "learning_rate", &learning_rate);
  OffPolicyConfig::bind(config, p);
  config.bind(p + "target_update_interval", &target_update_interval,
              "env steps between target updates");
  config.bind(p + "tau", &tau, "target update rate (1 = hard copy)");
  bind_schedule(config, p + "epsilon", &epsilon);
  config.bind_choice(p + "loss", &loss, {"huber", "mse"}, "TD loss");
  config.bind(p + "max_grad_norm", &max_grad_norm, "gradient clipping (0 = off)");
  config.bind(p + "double_dqn", &double_dqn, "Double DQN targets");
  config.bind_choice(p + "distributional", &distributional, {"none", "c51", "qr"},
                     "distributional head: none, c51 or qr (QR-DQN)");
  config.bind(p + "atoms", &atoms, "c51's atoms or qr's quantiles");
  config.bind(p + "v_min", &v_min, "c51's lowest return");
  config.bind(p + "v_max", &v_max, "c51's highest return");
  config.bind(p + "noisy", &noisy, "noisy layers (factorised Gaussian noise)");
  config.bind(p + "noisy_sigma", &noisy_sigma, "noisy layers' initial sigma0");
  config.bind(p + "closed_form_gradient", &closed_form_gradient,
              "the built-in network's gradient in closed form where exact (false: autograd)");
}

Dqn::Dqn(int observation_size, int num_actions, DqnConfig config, std::uint64_t seed)
    : OffPolicyAgent({observation_size}, ActionSpec::discrete(), (config.validate(), config), seed,
                     "dqn"),
      config_(std::move(config)),
      observation_size_(observation_size),
      num_actions_(num_actions),
      init_generator_(make_cpu_generator(derive_seed(seed, "dqn weights"))),
      noise_generator_(make_cpu_generator(derive_seed(seed, "dqn noise"))),
      distribution_(config_.value_distribution()),
      loss_(config_.loss == "huber" ? Loss::kHuber : Loss::kMse) {}

Dqn& Dqn::built() {
  if (optimizer_) return *this;  // the last thing built: a failed build is tried again
  with_generator(init_generator_, [&] {
    online_ = make_network();
    target_ = make_network();
  });
  online_flat_.emplace(*online_);
  target_flat_.emplace(*target_);
  if (online_flat_->size() != target_flat_->size()) {
    throw std::logic_error("Dqn: make_network() built networks of different sizes");
  }
  update_target_with(1.0);
  // The target is noisy too (with noise of its own): Rainbow's targets are.
  target_->train(config_.noisy);
  if (config_.closed_form_gradient && loss_is_builtin() &&
      DqnClosedForm::supports(online_, target_)) {
    closed_form_.emplace(online_, target_);
    closed_form_state_ = ClosedFormState::kUntried;
  }
  optimizer_ = std::make_unique<torch::optim::Adam>(
      std::vector<torch::Tensor>{online_flat_->values()},
      torch::optim::AdamOptions(config_.learning_rate.value(0, 0, 0.0)));
  return *this;
}

bool Dqn::loss_is_builtin() const { return typeid(*this) == typeid(Dqn); }

QNetwork Dqn::make_network() const {
  QNetworkOptions options{observation_size_, num_actions_, config_.hidden, config_.dueling};
  options.distribution = distribution_;
  if (distribution_ != ValueDistribution::kExpected) options.atoms = config_.atoms;
  options.v_min = config_.v_min;
  options.v_max = config_.v_max;
  if (config_.noisy) options.noisy_sigma = config_.noisy_sigma;
  return QNetwork(options);
}

void Dqn::prepare(const VectorEnv<int>& env) {
  if (std::get<Box>(env.single_observation_space()).size() != observation_size_ ||
      std::get<Discrete>(env.single_action_space()).n != num_actions_) {
    throw std::invalid_argument("Dqn: the env's spaces do not match the agent's");
  }
  built();
}

namespace {

std::vector<int> best_actions(const torch::Tensor& q_values) {
  const auto best = q_values.argmax(/*dim=*/1);
  const auto* data = best.data_ptr<std::int64_t>();
  return std::vector<int>(data, data + best.size(0));
}

/// Eval mode (a noisy layer's means) for one forward pass, train mode after.
class WithoutNoise {
 public:
  explicit WithoutNoise(torch::nn::Module& module) : module_(module) { module_.eval(); }
  ~WithoutNoise() { module_.train(); }
  WithoutNoise(const WithoutNoise&) = delete;
  WithoutNoise& operator=(const WithoutNoise&) = delete;

 private:
  torch::nn::Module& module_;
};

}  // namespace

torch::Tensor Dqn::q_values(const torch::Tensor& observations) {
  torch::NoGradGuard no_grad;
  QNetwork& online = built().online_;
  if (!config_.noisy) return online->forward(observations);
  WithoutNoise means(*online);
  return online->forward(observations);
}

std::vector<int> Dqn::greedy(const torch::Tensor& observations) {
  return best_actions(q_values(observations));
}

std::vector<int> Dqn::explore(const torch::Tensor& observations) {
  const auto n = static_cast<int>(observations.size(0));
  const double eps = epsilon();
  std::vector<int> actions(static_cast<std::size_t>(n), -1);
  bool any_greedy = false;
  for (int& a : actions) {
    if (uniform01(rng_) < eps) {
      a = uniform_int(rng_, num_actions_);
    } else {
      any_greedy = true;
    }
  }
  if (any_greedy) {  // one forward pass for the whole batch, only when needed
    std::vector<int> best;
    if (config_.noisy) {
      torch::NoGradGuard no_grad;
      online_->reset_noise(noise_generator_);
      best = best_actions(online_->forward(observations));
    } else {
      best = greedy(observations);
    }
    for (int i = 0; i < n; ++i) {
      if (actions[static_cast<std::size_t>(i)] < 0)
        actions[static_cast<std::size_t>(i)] = best[static_cast<std::size_t>(i)];
    }
  }
  return actions;
}

void Dqn::after_updates() {
  if (env_steps() >= next_target_update_) {
    next_target_update_ = env_steps() + config_.target_update_interval;
    update_target();
  }
}

torch::Tensor Dqn::compute_loss(const ReplayBatch& batch) {
  if (distribution_ != ValueDistribution::kExpected) {
    const auto per_sample = distributional_loss(batch);
    if (!config_.prioritized) return per_sample.mean();
    last_td_errors_ = per_sample.detach();
    return (batch.weights * per_sample).mean();
  }
  torch::Tensor target;
  {
    torch::NoGradGuard no_grad;
    const auto next_target_q = target_->forward(batch.next_observations);
    torch::Tensor next_value;
    if (config_.double_dqn) {
      const auto next_actions = online_->forward(batch.next_observations).argmax(1, true);
      next_value = next_target_q.gather(1, next_actions).squeeze(1);
    } else {
      next_value = std::get<0>(next_target_q.max(1));
    }
    target = batch.rewards + batch.discounts * (1.0f - batch.terminated) * next_value;
  }
  const auto q_taken =
      online_->forward(batch.observations).gather(1, batch.actions.unsqueeze(1)).squeeze(1);
  last_mean_q_ = q_taken.mean().item<double>();
  if (!config_.prioritized) {  // the fused mean: fewer operations on the hot path
    return loss_ == Loss::kHuber ? torch::smooth_l1_loss(q_taken, target)
                                 : torch::mse_loss(q_taken, target);
  }
  last_td_errors_ = (target - q_taken).detach();
  const auto none = torch::Reduction::None;
  const auto elementwise = loss_ == Loss::kHuber ? torch::smooth_l1_loss(q_taken, target, none)
                                                 : torch::mse_loss(q_taken, target, none);
  return (batch.weights * elementwise).mean();
}

torch::Tensor Dqn::distributional_loss(const ReplayBatch& batch) {
  const auto rows = batch.actions.size(0);
  const auto atoms = static_cast<std::int64_t>(config_.atoms);
  const auto pick = [&](const torch::Tensor& outputs, const torch::Tensor& actions) {
    return outputs.gather(1, actions.view({rows, 1, 1}).expand({rows, 1, atoms})).squeeze(1);
  };
  // Double DQN's online pass over the next observations rides along with the
  // one that is trained, as one batch: half the operations of two passes.
  const auto online = online_->outputs(
      config_.double_dqn ? torch::cat({batch.observations, batch.next_observations})
                         : batch.observations);
  torch::Tensor target;
  {
    torch::NoGradGuard no_grad;
    const auto next_target = target_->outputs(batch.next_observations);
    const auto next_actions =
        config_.double_dqn
            ? online_->expected_values(online.detach().narrow(0, rows, rows)).argmax(1)
            : target_->expected_values(next_target).argmax(1);
    const auto next = pick(next_target, next_actions);  // [B, atoms]
    const auto continuations = batch.discounts * (1.0f - batch.terminated);
    if (distribution_ == ValueDistribution::kCategorical) {
      target = categorical_projection(torch::softmax(next, 1), batch.rewards, continuations,
                                      config_.v_min, config_.v_max);
    } else {
      target = batch.rewards.unsqueeze(1) + continuations.unsqueeze(1) * next;
    }
  }
  const auto taken = pick(online.narrow(0, 0, rows), batch.actions);
  last_mean_q_ = online_->expected_values(taken.detach().unsqueeze(1)).mean().item<double>();
  if (distribution_ == ValueDistribution::kCategorical) {
    return -(target * torch::log_softmax(taken, 1)).sum(1);
  }
  return quantile_huber_loss(taken, target, /*kappa=*/1.0);
}

double Dqn::update() {
  built();
  const double run_progress = progress();
  const double lr = config_.learning_rate.value(env_steps(), 0, run_progress);
  for (auto& group : optimizer_->param_groups()) {
    static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
  }
  const double beta = config_.prioritized_beta + (1.0 - config_.prioritized_beta) * run_progress;
  const ReplayBatch batch = replay().sample(config_.batch_size, beta);
  if (config_.noisy) {
    online_->reset_noise(noise_generator_);
    target_->reset_noise(noise_generator_);
  }
  if (closed_form_state_ == ClosedFormState::kOn) {
    gradient_in_closed_form(batch);
    online_flat_->clip_gradient_norm(config_.max_grad_norm);
  } else {
    gradient_by_autograd(batch);
    if (config_.max_grad_norm > 0)
      torch::nn::utils::clip_grad_norm_(online_->parameters(), config_.max_grad_norm);
  }
  optimizer_->step();
  if (config_.prioritized) replay().update_priorities(batch.indices, last_td_errors_);
  count_update();
  return last_loss_;
}

void Dqn::gradient_by_autograd(const ReplayBatch& batch) {
  const auto loss = compute_loss(batch);
  // Zeroed in place, not through the optimizer: the module's gradients are
  // views of the flat gradient, and an optimizer that unsets gradients
  // (LibTorch 2's zero_grad(set_to_none=true)) would cut them loose.
  online_flat_->zero_grad();
  loss.backward();
  last_loss_ = loss.item<double>();
  if (closed_form_state_ == ClosedFormState::kUntried) {
    const bool agrees =
        closed_form_agrees(*online_flat_, "dqn", "Q-network", [&] { closed_form_step(batch); });
    closed_form_state_ = agrees ? ClosedFormState::kOn : ClosedFormState::kOff;
  }
}

DqnClosedForm::Step Dqn::closed_form_step(const ReplayBatch& batch) {
  const auto loss =
      loss_ == Loss::kHuber ? DqnClosedForm::Loss::kHuber : DqnClosedForm::Loss::kSquared;
  return closed_form_->gradient(batch, config_.double_dqn, loss, config_.prioritized,
                                closed_form_td_errors_);
}

void Dqn::gradient_in_closed_form(const ReplayBatch& batch) {
  const auto step = closed_form_step(batch);
  last_loss_ = step.loss;
  last_mean_q_ = step.mean_q;
  if (config_.prioritized) last_td_errors_ = closed_form_td_errors_.clone();
}

void Dqn::save_learner(const std::filesystem::path& folder, std::ostream& state) const {
  {
    torch::serialize::OutputArchive networks;
    networks.write("online", online_flat_->values().detach());
    networks.write("target", target_flat_->values().detach());
    save_archive(networks, folder / "networks.pt");
  }
  save_value(*optimizer_, folder / "optimizer.pt");
  if (config_.noisy) {
    save_tensor_archive(folder / "noise.pt", {{"generator", noise_generator_.get_state()}});
  }
  state << next_target_update_ << ' ' << static_cast<int>(closed_form_state_) << ' ';
  write_exact(state, last_loss_);
  write_exact(state, last_mean_q_);
}

void Dqn::load_learner(const std::filesystem::path& folder, std::istream& state) {
  torch::serialize::InputArchive networks;
  load_archive(networks, folder / "networks.pt");
  torch::Tensor online, target;
  networks.read("online", online);
  networks.read("target", target);
  if (online.numel() != online_flat_->size()) {
    throw std::runtime_error(folder.string() + ": the checkpoint's network has " +
                             std::to_string(online.numel()) + " parameters, this config's " +
                             std::to_string(online_flat_->size()));
  }
  {
    torch::NoGradGuard no_grad;
    online_flat_->values().copy_(online);
    target_flat_->values().copy_(target);
  }
  load_value(*optimizer_, folder / "optimizer.pt");
  if (config_.noisy) {
    noise_generator_.set_state(load_tensor_archive(folder / "noise.pt", {"generator"})[0]);
  }
  state >> next_target_update_;
  closed_form_state_ =
      read_closed_form_state(state, closed_form_.has_value(), (folder / "state.txt").string());
  last_loss_ = read_exact(state);
  last_mean_q_ = read_exact(state);
}

void Dqn::export_policy(const std::filesystem::path& path) {
  const QNetwork network = online();
  if (typeid(*network.ptr()) != typeid(QNetworkImpl)) {
    throw std::logic_error(
        "Dqn::export_policy: make_network() returned a network of another type, which the "
        "built-in export cannot write out; override export_policy() for it");
  }
  save_q_policy(network, path);
}

void Dqn::update_target() { update_target_with(config_.tau); }

void Dqn::update_target_with(double tau) {
  torch::NoGradGuard no_grad;
  auto target = target_flat_->values();
  if (tau >= 1.0) {
    target.copy_(online_flat_->values());
  } else {
    target.lerp_(online_flat_->values(), tau);
  }
}

}  // namespace rl
