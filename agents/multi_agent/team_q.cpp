#include "agents/multi_agent/team_q.hpp"

#include <fmt/format.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "agents/learner_checkpoint.hpp"
#include "agents/multi_agent/team_policy.hpp"
#include "agents/torch_generator.hpp"
#include "rl/config.hpp"
#include "rl/files.hpp"
#include "rl/serialize.hpp"

namespace rl {

void TeamQConfig::bind(Config& config, const std::string& p) {
  config.bind_choice(p + "mixer", &mixer, {"iql", "vdn", "qmix"},
                     "how the agents' values are mixed: independent, summed, QMIX");
  config.bind(p + "hidden", &hidden, "widths of the shared agent network's ReLU layers");
  config.bind(p + "mixing_embed", &mixing_embed, "QMIX's mixing layer width");
  config.bind(p + "hypernet_hidden", &hypernet_hidden, "QMIX's hypernetworks' hidden width");
  config.bind(p + "learning_rate", &learning_rate, "Adam's step size");
  config.bind(p + "gamma", &gamma, "discount");
  config.bind(p + "batch_size", &batch_size, "joint transitions per update");
  config.bind(p + "buffer_size", &buffer_size, "replay capacity, joint transitions");
  config.bind(p + "total_steps", &total_steps, "joint env steps of training, over all envs");
  config.bind(p + "learning_starts", &learning_starts, "env steps before the first update");
  config.bind(p + "train_freq", &train_freq, "env steps between rounds of updates");
  config.bind(p + "gradient_steps", &gradient_steps, "updates per round");
  config.bind(p + "target_update_interval", &target_update_interval,
              "env steps between target updates");
  config.bind(p + "tau", &tau, "target <- tau online + (1 - tau) target; 1 = copy");
  bind_schedule(config, p + "epsilon", &epsilon);
  config.bind(p + "max_grad_norm", &max_grad_norm, "gradient-norm clip; 0 = off");
  config.bind(p + "double_q", &double_q, "next actions chosen online, valued by the target");
  config.bind(p + "scale_state", &scale_state,
              "the mixer's state mapped to [-1, 1] by the state space's bounds");
}

void TeamQConfig::validate() const {
  const auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument(what);
  };
  require(mixer == "iql" || mixer == "vdn" || mixer == "qmix",
          "mixer must be iql, vdn or qmix, got " + mixer);
  require(!hidden.empty(), "hidden needs at least one layer");
  for (int h : hidden) require(h >= 1, fmt::format("hidden widths must be >= 1, got {}", h));
  require(mixing_embed >= 1, "mixing_embed must be >= 1");
  require(hypernet_hidden >= 1, "hypernet_hidden must be >= 1");
  require(learning_rate > 0, "learning_rate must be > 0");
  require(gamma >= 0 && gamma <= 1, "gamma must be in [0, 1]");
  require(batch_size >= 1, "batch_size must be >= 1");
  require(buffer_size >= batch_size, "buffer_size must be at least batch_size");
  require(total_steps >= 1, "total_steps must be >= 1");
  require(learning_starts >= 0, "learning_starts must be >= 0");
  require(train_freq >= 1, "train_freq must be >= 1");
  require(gradient_steps >= 1, "gradient_steps must be >= 1");
  require(target_update_interval >= 1, "target_update_interval must be >= 1");
  require(tau > 0 && tau <= 1, "tau must be in (0, 1]");
  require(max_grad_norm >= 0, "max_grad_norm must be >= 0");
}

TeamQNetworksImpl::TeamQNetworksImpl(QNetwork agent_network, std::shared_ptr<MixerImpl> mix)
    : agent(register_module("agent", std::move(agent_network))),
      mixer(register_module("mixer", std::move(mix))) {}

namespace {

std::vector<int> replay_row_shape(int agents, int observation_size, int actions, int state_size) {
  return {agents * observation_size + state_size + agents * actions};
}

}  // namespace

TeamQ::TeamQ(int num_agents, int observation_size, int num_actions, int state_size,
             TeamQConfig config, std::uint64_t seed)
    : config_((config.validate(), std::move(config))),
      agents_(num_agents),
      observation_size_(observation_size),
      actions_(num_actions),
      state_size_(state_size),
      replay_(config_.buffer_size,
              replay_row_shape(num_agents, observation_size, num_actions, state_size),
              ActionSpec::multi_discrete(num_agents), derive_seed(seed, "team q replay")),
      rng_(derive_seed(seed, "team q exploration")),
      generator_(make_cpu_generator(derive_seed(seed, "team q weights"))) {
  if (num_agents < 1 || observation_size < 1 || num_actions < 1 || state_size < 1) {
    throw std::invalid_argument("TeamQ: agents, observation, action and state sizes must be >= 1");
  }
  row_.resize(static_cast<std::size_t>(replay_.observation_size()));
  next_row_.resize(row_.size());
}

QNetwork TeamQ::make_agent_network() const {
  return QNetwork(QNetworkOptions{observation_size_ + agents_, actions_, config_.hidden, false});
}

std::shared_ptr<MixerImpl> TeamQ::make_mixer() const {
  return rl::make_mixer(config_.mixer, agents_, state_size_, config_.mixing_embed,
                        config_.hypernet_hidden);
}

void TeamQ::build() {
  if (optimizer_) return;  // the last thing built: a failed build is tried again
  with_generator(generator_, [&] {
    online_ = TeamQNetworks(make_agent_network(), make_mixer());
    target_ = TeamQNetworks(make_agent_network(), make_mixer());
  });
  online_flat_.emplace(*online_);
  target_flat_.emplace(*target_);
  if (online_flat_->size() != target_flat_->size()) {
    throw std::logic_error("TeamQ: the hooks built online and target networks of different sizes");
  }
  {
    torch::NoGradGuard no_grad;
    target_flat_->values().copy_(online_flat_->values());
  }
  optimizer_ =
      std::make_unique<torch::optim::Adam>(std::vector<torch::Tensor>{online_flat_->values()},
                                           torch::optim::AdamOptions(config_.learning_rate));
}

FlatParameters& TeamQ::parameters() {
  build();
  return *online_flat_;
}

std::vector<Metric> TeamQ::metrics() const {
  return {{"epsilon", "charts/epsilon", epsilon()},
          {"loss", "losses/td_loss", last_loss_},
          {"mean_q", "losses/q_values", last_mean_q_}};
}

double TeamQ::progress() const {
  return std::min(1.0, static_cast<double>(env_steps_) / static_cast<double>(config_.total_steps));
}

double TeamQ::epsilon() const { return config_.epsilon.value(env_steps_, 0, progress()); }

torch::Tensor TeamQ::with_ids(const torch::Tensor& observations) const {
  return with_agent_ids(observations, agents_);
}

torch::Tensor TeamQ::q_values(const torch::Tensor& observations) {
  build();
  torch::NoGradGuard no_grad;
  return online_->agent->forward(with_ids(observations));
}

std::vector<int> TeamQ::greedy(const MultiAgentEnv::Observations& observations,
                               const MultiAgentEnv::ActionMasks& masks) {
  return best_valid_actions(q_values(observation_tensor(observations)), masks);
}

std::vector<int> TeamQ::explore(const MultiAgentEnv::Observations& observations,
                                const MultiAgentEnv::ActionMasks& masks) {
  std::vector<int> actions = greedy(observations, masks);
  const double eps = epsilon();
  std::vector<int> valid;
  for (std::size_t r = 0; r < actions.size(); ++r) {
    if (uniform01(rng_) >= eps) continue;
    valid.clear();
    for (int a = 0; a < actions_; ++a) {
      if (masks(static_cast<Eigen::Index>(r), a)) valid.push_back(a);
    }
    if (!valid.empty()) {
      actions[r] =
          valid[static_cast<std::size_t>(uniform_int(rng_, static_cast<int>(valid.size())))];
    }
  }
  return actions;
}

void TeamQ::begin(MultiAgentVectorEnv& envs, std::uint64_t seed) {
  if (envs.mode() != AutoReset::kSameStep) {
    throw std::invalid_argument("TeamQ: the training envs must reset in the same step (kSameStep)");
  }
  if (envs.num_agents() != agents_ || envs.env(0).observation_space().size() != observation_size_ ||
      envs.env(0).action_space().n != actions_ || envs.env(0).state_space().size() != state_size_) {
    throw std::invalid_argument(fmt::format(
        "TeamQ: the envs have {} agents, observations of {}, {} actions and states of {}; the "
        "agent was made for {}, {}, {} and {}",
        envs.num_agents(), envs.env(0).observation_space().size(), envs.env(0).action_space().n,
        envs.env(0).state_space().size(), agents_, observation_size_, actions_, state_size_));
  }
  build();
  const Box& space = envs.env(0).state_space();
  state_middle_ = torch::zeros({state_size_});
  state_half_range_ = torch::ones({state_size_});
  for (int k = 0; k < state_size_; ++k) {
    const float low = space.low[k], high = space.high[k];
    if (config_.scale_state && std::isfinite(low) && std::isfinite(high) && high > low) {
      state_middle_[k] = (low + high) / 2;
      state_half_range_[k] = (high - low) / 2;
    }
  }
  envs.reset(seed);
  begun_ = true;
}

torch::Tensor TeamQ::mixer_states(const torch::Tensor& states) const {
  if (!config_.scale_state) return states;
  return (states - state_middle_) / state_half_range_;
}

namespace {

/// Writes one replay row: the team's observations, its state and its masks.
void write_row(float* row, const float* observations, int observation_floats, const float* state,
               int state_size, const std::uint8_t* masks, int mask_count) {
  std::copy(observations, observations + observation_floats, row);
  std::copy(state, state + state_size, row + observation_floats);
  float* mask_out = row + observation_floats + state_size;
  for (int k = 0; k < mask_count; ++k) mask_out[k] = masks[k] ? 1.0f : 0.0f;
}

}  // namespace

void TeamQ::store(const MultiAgentEnv::Observations& observations,
                  const MultiAgentVectorEnv::States& states,
                  const MultiAgentEnv::ActionMasks& masks, const std::vector<int>& actions,
                  const MultiAgentVectorEnv& envs) {
  const auto next_masks = envs.action_masks();
  const int observation_floats = agents_ * observation_size_;
  const int mask_count = agents_ * actions_;
  for (int e = 0; e < envs.num_envs(); ++e) {
    const Eigen::Index first = static_cast<Eigen::Index>(e) * agents_;
    write_row(row_.data(), observations.row(first).data(), observation_floats, states.row(e).data(),
              state_size_, masks.row(first).data(), mask_count);
    // An env that ended was reset in this step: its last state is kept aside.
    const bool done = envs.done(e);
    const auto& next_observations = done ? envs.final_observations() : envs.observations();
    const auto& next_states = done ? envs.final_states() : envs.states();
    const auto& next_valid = done ? envs.final_action_masks() : next_masks;
    write_row(next_row_.data(), next_observations.row(first).data(), observation_floats,
              next_states.row(e).data(), state_size_, next_valid.row(first).data(), mask_count);
    const int* joint = actions.data() + first;
    replay_.add(row_.data(), joint, static_cast<float>(envs.rewards().row(e).sum()),
                next_row_.data(), envs.terminated(e), envs.truncated(e),
                static_cast<float>(config_.gamma));
  }
}

void TeamQ::advance(MultiAgentVectorEnv& envs) {
  if (!begun_) throw std::logic_error("TeamQ: advance() before begin()");
  const auto masks = envs.action_masks();
  const std::vector<int> actions = explore(envs.observations(), masks);
  observations_ = envs.observations();  // the step overwrites the envs' own
  states_ = envs.states();
  envs.step(actions);
  finished_ = envs.finished_episodes();
  store(observations_, states_, masks, actions, envs);
  env_steps_ += envs.num_envs();
  if (env_steps_ >= config_.learning_starts) {
    while (next_train_ <= env_steps_) {
      for (int g = 0; g < config_.gradient_steps; ++g) last_loss_ = update();
      next_train_ += config_.train_freq;
    }
    if (env_steps_ >= next_target_update_) {
      next_target_update_ = env_steps_ + config_.target_update_interval;
      update_target();
    }
  } else {
    next_train_ = env_steps_ + config_.train_freq;
  }
}

torch::Tensor TeamQ::compute_loss(const ReplayBatch& batch) {
  const auto b = batch.observations.size(0);
  const int observation_floats = agents_ * observation_size_;
  // A replay row: every agent's observation, the state, every agent's mask.
  const auto observations_of = [&](const torch::Tensor& rows) {
    return rows.narrow(1, 0, observation_floats).reshape({b * agents_, observation_size_});
  };
  const auto states_of = [&](const torch::Tensor& rows) {
    return rows.narrow(1, observation_floats, state_size_);
  };
  const auto masks_of = [&](const torch::Tensor& rows) {
    return rows.narrow(1, observation_floats + state_size_, agents_ * actions_)
        .reshape({b, agents_, actions_});
  };
  const auto observations = observations_of(batch.observations);
  const auto states = states_of(batch.observations);
  const auto q = online_->agent->forward(with_ids(observations)).view({b, agents_, actions_});
  const auto chosen = q.gather(2, batch.actions.unsqueeze(2)).squeeze(2);
  const auto mixed = online_->mixer->forward(chosen, mixer_states(states));
  torch::Tensor target;
  {
    torch::NoGradGuard no_grad;
    const auto next_observations = observations_of(batch.next_observations);
    const auto next_states = states_of(batch.next_observations);
    const auto next_masks = masks_of(batch.next_observations);
    const auto invalid = next_masks.eq(0);
    const auto next_inputs = with_ids(next_observations);
    const auto target_q = target_->agent->forward(next_inputs)
                              .view({b, agents_, actions_})
                              .masked_fill(invalid, -1e9);
    torch::Tensor next_values;
    if (config_.double_q) {
      const auto online_next = online_->agent->forward(next_inputs)
                                   .view({b, agents_, actions_})
                                   .masked_fill(invalid, -1e9);
      next_values = target_q.gather(2, online_next.argmax(2, true)).squeeze(2);
    } else {
      next_values = std::get<0>(target_q.max(2));
    }
    const auto next_mixed = target_->mixer->forward(next_values, mixer_states(next_states));
    target = batch.rewards.unsqueeze(1) +
             (batch.discounts * (1.0f - batch.terminated)).unsqueeze(1) * next_mixed;
  }
  last_mean_q_ = mixed.detach().mean().item<double>();
  return torch::mse_loss(mixed, target);
}

double TeamQ::update() {
  const auto batch = replay_.sample(config_.batch_size);
  const auto loss = compute_loss(batch);
  online_flat_->zero_grad();
  loss.backward();
  if (config_.max_grad_norm > 0) online_flat_->clip_gradient_norm(config_.max_grad_norm);
  optimizer_->step();
  ++updates_;
  return loss.item<double>();
}

void TeamQ::update_target() {
  torch::NoGradGuard no_grad;
  auto target = target_flat_->values();
  if (config_.tau >= 1.0) {
    target.copy_(online_flat_->values());
  } else {
    target.lerp_(online_flat_->values(), config_.tau);
  }
}

void TeamQ::export_policy(const std::filesystem::path& path) {
  build();
  save_team_policy(online_->agent, agents_, path);
}

void TeamQ::save_checkpoint(const std::filesystem::path& dir, const MultiAgentVectorEnv& envs,
                            const std::function<void(const std::filesystem::path&)>& extra) {
  if (!begun_) throw std::logic_error("TeamQ: nothing to checkpoint before begin()");
  write_agent_checkpoint(
      dir, *online_flat_, *optimizer_, generator_,
      [&](std::ostream& state) {
        state << "team_q " << config_.mixer << ' ' << env_steps_ << ' ' << updates_ << ' '
              << next_train_ << ' ' << next_target_update_ << ' ';
        write_exact(state, last_loss_);
        write_exact(state, last_mean_q_);
        state << rng_ << '\n';
        envs.save(state);
      },
      [&](const std::filesystem::path& folder) {
        replay_.save(folder / "replay.pt");
        torch::serialize::OutputArchive target;
        target.write("target", target_flat_->values().detach());
        target.save_to((folder / "target.pt").string());
        if (extra) extra(folder);
      });
}

void TeamQ::load_checkpoint(const std::filesystem::path& dir, MultiAgentVectorEnv& envs) {
  begin(envs, 0);  // checks the envs and builds the learner; both are overwritten below
  std::istringstream state = read_agent_checkpoint(dir, *online_flat_, *optimizer_, generator_);
  std::string tag, mixer;
  state >> tag >> mixer >> env_steps_ >> updates_ >> next_train_ >> next_target_update_;
  if (!state || tag != "team_q" || mixer != config_.mixer) {
    throw std::runtime_error(
        fmt::format("{}/state.txt is not a checkpoint of a {} team, or is "
                    "malformed",
                    dir.string(), config_.mixer));
  }
  last_loss_ = read_exact(state);
  last_mean_q_ = read_exact(state);
  state >> rng_;
  if (!state) throw std::runtime_error(dir.string() + "/state.txt is malformed");
  envs.load(state);
  replay_.load(dir / "replay.pt");
  torch::serialize::InputArchive archive;
  archive.load_from((dir / "target.pt").string());
  torch::Tensor target;
  archive.read("target", target);
  if (target.numel() != target_flat_->size()) {
    throw std::runtime_error((dir / "target.pt").string() + ": a target of another network");
  }
  torch::NoGradGuard no_grad;
  target_flat_->values().copy_(target);
}

}  // namespace rl
