#include "agents/multi_agent/team_value_learner.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "agents/learner_checkpoint.hpp"
#include "agents/torch_generator.hpp"
#include "rl/config.hpp"
#include "rl/serialize.hpp"
#include "rl/torch_files.hpp"

namespace rl {

std::shared_ptr<MixerImpl> TeamValueLearner::make_mixer() const {
  return rl::make_mixer(config_.mixer, agents_, state_size_, config_.mixing_embed,
                        config_.hypernet_hidden);
}

void TeamQConfig::bind(Config& config, const std::string& p) {
  config.bind_choice(p + "mixer", &mixer, {"iql", "vdn", "qmix"},
                     "how the agents' values are mixed: independent, summed, QMIX");
  config.bind_choice(p + "agent", &agent, {"mlp", "gru"},
                     "the shared agent network: feed-forward, or with a GRU's memory");
  config.bind(p + "rnn_hidden", &rnn_hidden, "gru: the ReLU layer's and the GRU's width");
  config.bind(p + "sequence_length", &sequence_length,
              "gru: steps per replayed sequence (an episode, or a piece of a longer one)");
  config.bind(p + "batch_sequences", &batch_sequences, "gru: sequences per update");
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
  config.bind(p + "evaluation_epsilon", &evaluation_epsilon,
              "checks and the policy's evaluation act epsilon-greedily with it; 0 = greedy");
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
  require(agent == "mlp" || agent == "gru", "agent must be mlp or gru, got " + agent);
  require(rnn_hidden >= 1, "rnn_hidden must be >= 1");
  require(sequence_length >= 1, "sequence_length must be >= 1");
  require(batch_sequences >= 1, "batch_sequences must be >= 1");
  require(!hidden.empty(), "hidden needs at least one layer");
  for (int h : hidden) require(h >= 1, fmt::format("hidden widths must be >= 1, got {}", h));
  require(mixing_embed >= 1, "mixing_embed must be >= 1");
  require(hypernet_hidden >= 1, "hypernet_hidden must be >= 1");
  require(learning_rate > 0, "learning_rate must be > 0");
  require(gamma >= 0 && gamma <= 1, "gamma must be in [0, 1]");
  require(batch_size >= 1, "batch_size must be >= 1");
  require(agent != "mlp" || buffer_size >= batch_size, "buffer_size must be at least batch_size");
  require(agent != "gru" || buffer_size >= sequence_length,
          "buffer_size must hold at least one sequence (sequence_length)");
  require(total_steps >= 1, "total_steps must be >= 1");
  require(learning_starts >= 0, "learning_starts must be >= 0");
  require(train_freq >= 1, "train_freq must be >= 1");
  require(gradient_steps >= 1, "gradient_steps must be >= 1");
  require(target_update_interval >= 1, "target_update_interval must be >= 1");
  require(tau > 0 && tau <= 1, "tau must be in (0, 1]");
  require(max_grad_norm >= 0, "max_grad_norm must be >= 0");
  require(evaluation_epsilon >= 0 && evaluation_epsilon <= 1,
          "evaluation_epsilon must be in [0, 1]");
}

TeamValueLearner::TeamValueLearner(int num_agents, int observation_size, int num_actions,
                                   int state_size, TeamQConfig config, std::uint64_t seed,
                                   std::string name, const std::string& agent)
    : config_((config.validate(), std::move(config))),
      name_(std::move(name)),
      agents_(num_agents),
      observation_size_(observation_size),
      actions_(num_actions),
      state_size_(state_size),
      rng_(derive_seed(seed, "team q exploration")),
      generator_(make_cpu_generator(derive_seed(seed, "team q weights"))) {
  if (num_agents < 1 || observation_size < 1 || num_actions < 1 || state_size < 1) {
    throw std::invalid_argument(name_ +
                                ": agents, observation, action and state sizes must be >= 1");
  }
  if (config_.agent != agent) {
    throw std::invalid_argument(fmt::format(
        "{} trains the agent network '{}'; agent: {} is the other learner's ({})", name_, agent,
        config_.agent, config_.agent == "gru" ? "RecurrentTeamQ" : "TeamQ"));
  }
}

void TeamValueLearner::adopt_networks(torch::nn::Module& online, torch::nn::Module& target) {
  online_flat_.emplace(online);
  target_flat_.emplace(target);
  if (online_flat_->size() != target_flat_->size()) {
    throw std::logic_error(name_ +
                           ": the hooks built online and target networks of different sizes");
  }
  update_target_parameters(*target_flat_, *online_flat_, 1.0);
  optimizer_ =
      std::make_unique<torch::optim::Adam>(std::vector<torch::Tensor>{online_flat_->values()},
                                           torch::optim::AdamOptions(config_.learning_rate));
}

FlatParameters& TeamValueLearner::parameters() {
  build();
  return *online_flat_;
}

std::vector<Metric> TeamValueLearner::metrics() const {
  return {{"epsilon", "charts/epsilon", epsilon()},
          {"loss", "losses/td_loss", last_loss_},
          {"mean_q", "losses/q_values", last_mean_q_}};
}

double TeamValueLearner::progress() const {
  return std::min(1.0, static_cast<double>(env_steps_) / static_cast<double>(config_.total_steps));
}

double TeamValueLearner::epsilon() const {
  return config_.epsilon.value(env_steps_, 0, progress());
}

void TeamValueLearner::prepare(const MultiAgentVectorEnv& envs) {
  check_team_envs(envs, agents_, observation_size_, actions_, state_size_, name_);
  build();
  state_scaling_ = StateScaling(envs.env(0).state_space(), config_.scale_state);
}

double TeamValueLearner::descend(const torch::Tensor& loss) {
  online_flat_->zero_grad();
  loss.backward();
  if (config_.max_grad_norm > 0) online_flat_->clip_gradient_norm(config_.max_grad_norm);
  optimizer_->step();
  ++updates_;
  return loss.item<double>();
}

void TeamValueLearner::after_step(const MultiAgentVectorEnv& envs,
                                  const std::function<double()>& update) {
  env_steps_ += envs.num_envs();
  clock_.tick(
      env_steps_, config_.learning_starts, config_.train_freq, config_.target_update_interval,
      [&] {
        for (int g = 0; g < config_.gradient_steps; ++g) last_loss_ = update();
      },
      [&] { update_target_parameters(*target_flat_, *online_flat_, config_.tau); });
}

void TeamValueLearner::write_checkpoint(
    const std::filesystem::path& dir, const std::string& tag, const MultiAgentVectorEnv& envs,
    const std::function<void(const std::filesystem::path&)>& files) {
  if (!begun_) throw std::logic_error(name_ + ": nothing to checkpoint before begin()");
  write_agent_checkpoint(
      dir, *online_flat_, *optimizer_, generator_,
      [&](std::ostream& state) {
        state << tag << ' ' << config_.mixer << ' ' << env_steps_ << ' ' << updates_ << ' '
              << clock_.next_train << ' ' << clock_.next_target_update << ' ';
        write_exact(state, last_loss_);
        write_exact(state, last_mean_q_);
        state << rng_ << '\n';
        envs.save(state);
      },
      [&](const std::filesystem::path& folder) {
        torch::serialize::OutputArchive target;
        target.write("target", target_flat_->values().detach());
        save_archive(target, folder / "target.pt");
        files(folder);
      });
}

void TeamValueLearner::read_checkpoint(const std::filesystem::path& dir, const std::string& tag,
                                       MultiAgentVectorEnv& envs) {
  std::istringstream state = read_agent_checkpoint(dir, *online_flat_, *optimizer_, generator_);
  std::string saved_tag, mixer;
  state >> saved_tag >> mixer >> env_steps_ >> updates_ >> clock_.next_train >>
      clock_.next_target_update;
  if (!state || saved_tag != tag || mixer != config_.mixer) {
    throw std::runtime_error(
        fmt::format("{}/state.txt is not a checkpoint of a {} {} team, or is malformed",
                    dir.string(), name_, config_.mixer));
  }
  last_loss_ = read_exact(state);
  last_mean_q_ = read_exact(state);
  state >> rng_;
  if (!state) throw std::runtime_error(dir.string() + "/state.txt is malformed");
  envs.load(state);
  torch::serialize::InputArchive archive;
  load_archive(archive, dir / "target.pt");
  torch::Tensor target;
  archive.read("target", target);
  if (target.numel() != target_flat_->size()) {
    throw std::runtime_error((dir / "target.pt").string() + ": a target of another network");
  }
  torch::NoGradGuard no_grad;
  target_flat_->values().copy_(target);
}

}  // namespace rl
