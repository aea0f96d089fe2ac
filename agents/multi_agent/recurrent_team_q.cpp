#include "agents/multi_agent/recurrent_team_q.hpp"

#include <fmt/format.h>

#include <sstream>
#include <stdexcept>

#include "agents/learner_checkpoint.hpp"
#include "agents/torch_generator.hpp"
#include "rl/serialize.hpp"
#include "rl/torch_files.hpp"

namespace rl {

RecurrentTeamQNetworksImpl::RecurrentTeamQNetworksImpl(RecurrentAgentNetwork agent_network,
                                                       std::shared_ptr<MixerImpl> mix)
    : agent(register_module("agent", std::move(agent_network))),
      mixer(register_module("mixer", std::move(mix))) {}

RecurrentTeamQ::RecurrentTeamQ(int num_agents, int observation_size, int num_actions,
                               int state_size, TeamQConfig config, std::uint64_t seed)
    : TeamValueLearner(num_agents, observation_size, num_actions, state_size, std::move(config),
                       seed, "RecurrentTeamQ", "gru"),
      replay_seed_(derive_seed(seed, "team q replay")) {
  const auto row =
      static_cast<std::size_t>(agents_ * observation_size_ + state_size_ + agents_ * actions_);
  next_row_.resize(row);
  continuation_.resize(row);
}

RecurrentAgentNetwork RecurrentTeamQ::make_agent_network() const {
  return RecurrentAgentNetwork(
      RecurrentAgentNetworkOptions{observation_size_ + agents_, actions_, config_.rnn_hidden});
}

void RecurrentTeamQ::build() {
  if (optimizer_) return;  // the last thing built: a failed build is tried again
  with_generator(generator_, [&] {
    online_ = RecurrentTeamQNetworks(make_agent_network(), make_mixer());
    target_ = RecurrentTeamQNetworks(make_agent_network(), make_mixer());
  });
  adopt_networks(*online_, *target_);
}

torch::Tensor RecurrentTeamQ::initial_memory(int rows) {
  build();  // the width is the network's, which a hook may choose
  return torch::zeros({rows, online_->agent->options().hidden});
}

torch::Tensor RecurrentTeamQ::scores(const MultiAgentEnv::Observations& observations,
                                     torch::Tensor& memory) {
  build();
  torch::NoGradGuard no_grad;
  auto [values, next] =
      online_->agent->step(with_agent_ids(observation_tensor(observations), agents_), memory);
  memory = next;
  return values;
}

std::vector<int> RecurrentTeamQ::explore(const torch::Tensor& values,
                                         const MultiAgentEnv::ActionMasks& masks) {
  std::vector<int> actions = best_valid_actions(values, masks);
  explore_among_valid(actions, masks, epsilon(), rng_);
  return actions;
}

void RecurrentTeamQ::write_row(std::vector<float>& row, int e,
                               const MultiAgentEnv::Observations& observations,
                               const MultiAgentVectorEnv::States& states,
                               const MultiAgentEnv::ActionMasks& masks) const {
  const Eigen::Index first = static_cast<Eigen::Index>(e) * agents_;
  const int observation_floats = agents_ * observation_size_;
  const float* obs = observations.row(first).data();
  std::copy(obs, obs + observation_floats, row.begin());
  const float* state = states.row(e).data();
  std::copy(state, state + state_size_, row.begin() + observation_floats);
  const std::uint8_t* valid = masks.row(first).data();
  float* mask_out = row.data() + observation_floats + state_size_;
  for (int k = 0; k < agents_ * actions_; ++k) mask_out[k] = valid[k] ? 1.0f : 0.0f;
}

void RecurrentTeamQ::begin(MultiAgentVectorEnv& envs, std::uint64_t seed) {
  prepare(envs);
  const std::int64_t sequences = config_.buffer_size / config_.sequence_length;
  if (sequences <= envs.num_envs()) {
    throw std::invalid_argument(fmt::format(
        "RecurrentTeamQ: buffer_size {} holds {} sequences of {} steps, not more than one being "
        "filled per env ({})",
        config_.buffer_size, sequences, config_.sequence_length, envs.num_envs()));
  }
  replay_.emplace(sequences, config_.sequence_length, envs.num_envs(),
                  static_cast<int>(next_row_.size()), agents_, replay_seed_);
  envs.reset(seed);
  memory_ = initial_memory(envs.num_envs() * agents_);
  for (int e = 0; e < envs.num_envs(); ++e) {
    write_row(next_row_, e, envs.observations(), envs.states(), envs.action_masks());
    replay_->start(e, next_row_.data());
  }
  begun_ = true;
}

void RecurrentTeamQ::record(const std::vector<int>& actions, const MultiAgentVectorEnv& envs) {
  const auto masks = envs.action_masks();
  for (int e = 0; e < envs.num_envs(); ++e) {
    // An env that ended was reset in this step: its last moment is kept aside.
    const bool done = envs.done(e);
    if (done) {
      write_row(next_row_, e, envs.final_observations(), envs.final_states(),
                envs.final_action_masks());
      write_row(continuation_, e, envs.observations(), envs.states(), masks);
      memory_.narrow(0, static_cast<std::int64_t>(e) * agents_, agents_).zero_();
    } else {
      write_row(next_row_, e, envs.observations(), envs.states(), masks);
    }
    replay_->add(e, actions.data() + static_cast<std::size_t>(e) * agents_,
                 static_cast<float>(envs.rewards().row(e).sum()), next_row_.data(),
                 envs.terminated(e), done, done ? continuation_.data() : next_row_.data());
  }
}

void RecurrentTeamQ::advance(MultiAgentVectorEnv& envs) {
  if (!begun_) throw std::logic_error("RecurrentTeamQ: advance() before begin()");
  const auto masks = envs.action_masks();
  const std::vector<int> actions = explore(scores(envs.observations(), memory_), masks);
  envs.step(actions);
  finished_ = envs.finished_episodes();
  record(actions, envs);
  after_step(envs, [&] { return update(); });
}

torch::Tensor RecurrentTeamQ::compute_loss(const SequenceBatch& batch) {
  const auto steps = batch.actions.size(0), b = batch.actions.size(1);
  const auto rows = batch.rows.size(0);  // steps + 1
  const auto n = steps * b;
  const int observation_floats = agents_ * observation_size_;
  const auto observations =
      batch.rows.narrow(2, 0, observation_floats).reshape({rows, b * agents_, observation_size_});
  const auto ids = torch::eye(agents_).repeat({b, 1}).expand({rows, b * agents_, agents_});
  const auto inputs = torch::cat({observations, ids}, 2);
  const auto states = mixer_states(batch.rows.narrow(2, observation_floats, state_size_));
  const auto masks = batch.rows.narrow(2, observation_floats + state_size_, agents_ * actions_)
                         .reshape({rows, b, agents_, actions_});
  const auto empty = initial_memory(static_cast<int>(b * agents_));
  const auto q =
      std::get<0>(online_->agent->forward(inputs, empty)).view({rows, b, agents_, actions_});
  const auto chosen =
      q.narrow(0, 0, steps).gather(3, batch.actions.unsqueeze(3)).squeeze(3).reshape({n, agents_});
  const auto mixed =
      online_->mixer->forward(chosen, states.narrow(0, 0, steps).reshape({n, state_size_}));
  const auto filled = batch.filled.reshape({n, 1});
  torch::Tensor target;
  {
    torch::NoGradGuard no_grad;
    const auto later = [&](const torch::Tensor& values) {
      return values.narrow(0, 1, steps).reshape({n, agents_, actions_});
    };
    const auto target_q =
        std::get<0>(target_->agent->forward(inputs, empty)).view({rows, b, agents_, actions_});
    target = mixed_td_target(
        *target_->mixer, later(target_q), config_.double_q ? later(q.detach()) : torch::Tensor(),
        later(masks), states.narrow(0, 1, steps).reshape({n, state_size_}),
        batch.rewards.reshape({n}),
        static_cast<float>(config_.gamma) * (1.0f - batch.terminated.reshape({n})));
    // Padding has no valid next action: its target is set aside, not trained.
    target = torch::where(filled > 0, target, torch::zeros_like(target));
  }
  const auto count = filled.sum() * mixed.size(1);
  last_mean_q_ = ((mixed.detach() * filled).sum() / count).item<double>();
  return ((mixed - target) * filled).pow(2).sum() / count;
}

double RecurrentTeamQ::update() {
  // Before the first sequence is complete there is nothing to learn from.
  if (replay_->size() == 0) return last_loss_;
  return descend(compute_loss(replay_->sample(config_.batch_sequences)));
}

void RecurrentTeamQ::export_policy(const std::filesystem::path& path) {
  build();
  save_team_policy(online_->agent, agents_, path);
}

void RecurrentTeamQ::save_checkpoint(
    const std::filesystem::path& dir, const MultiAgentVectorEnv& envs,
    const std::function<void(const std::filesystem::path&)>& extra) {
  write_checkpoint(dir, "recurrent_team_q", envs, [&](const std::filesystem::path& folder) {
    replay_->save(folder / "replay.pt");
    torch::serialize::OutputArchive memory;
    memory.write("memory", memory_);
    save_archive(memory, folder / "memory.pt");
    if (extra) extra(folder);
  });
}

void RecurrentTeamQ::load_checkpoint(const std::filesystem::path& dir, MultiAgentVectorEnv& envs) {
  begin(envs, 0);  // checks the envs and builds the learner; both are overwritten below
  read_checkpoint(dir, "recurrent_team_q", envs);
  replay_->load(dir / "replay.pt");
  torch::serialize::InputArchive archive;
  load_archive(archive, dir / "memory.pt");
  torch::Tensor memory;
  archive.read("memory", memory);
  if (memory.sizes() != memory_.sizes()) {
    throw std::runtime_error((dir / "memory.pt").string() + ": the memory of another team");
  }
  memory_ = memory.contiguous();
}

}  // namespace rl
