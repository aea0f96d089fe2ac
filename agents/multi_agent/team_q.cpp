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
    : TeamValueLearner(num_agents, observation_size, num_actions, state_size, std::move(config),
                       seed, "TeamQ", "mlp"),
      replay_(config_.buffer_size,
              replay_row_shape(num_agents, observation_size, num_actions, state_size),
              ActionSpec::multi_discrete(num_agents), derive_seed(seed, "team q replay")) {
  row_.resize(static_cast<std::size_t>(replay_.observation_size()));
  next_row_.resize(row_.size());
}

QNetwork TeamQ::make_agent_network() const {
  return QNetwork(QNetworkOptions{observation_size_ + agents_, actions_, config_.hidden, false});
}

void TeamQ::build() {
  if (optimizer_) return;  // the last thing built: a failed build is tried again
  with_generator(generator_, [&] {
    online_ = TeamQNetworks(make_agent_network(), make_mixer());
    target_ = TeamQNetworks(make_agent_network(), make_mixer());
  });
  adopt_networks(*online_, *target_);
}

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
  explore_among_valid(actions, masks, epsilon(), rng_);
  return actions;
}

void TeamQ::begin(MultiAgentVectorEnv& envs, std::uint64_t seed) {
  prepare(envs);
  envs.reset(seed);
  begun_ = true;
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
  after_step(envs, [&] { return update(); });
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
    const auto next_inputs = with_ids(observations_of(batch.next_observations));
    const auto target_q = target_->agent->forward(next_inputs).view({b, agents_, actions_});
    const auto online_next = config_.double_q
                                 ? online_->agent->forward(next_inputs).view({b, agents_, actions_})
                                 : torch::Tensor();
    target =
        mixed_td_target(*target_->mixer, target_q, online_next, masks_of(batch.next_observations),
                        mixer_states(states_of(batch.next_observations)), batch.rewards,
                        batch.discounts * (1.0f - batch.terminated));
  }
  last_mean_q_ = mixed.detach().mean().item<double>();
  return torch::mse_loss(mixed, target);
}

double TeamQ::update() { return descend(compute_loss(replay_.sample(config_.batch_size))); }

void TeamQ::export_policy(const std::filesystem::path& path) {
  build();
  save_team_policy(online_->agent, agents_, path);
}

void TeamQ::save_checkpoint(const std::filesystem::path& dir, const MultiAgentVectorEnv& envs,
                            const std::function<void(const std::filesystem::path&)>& extra) {
  write_checkpoint(dir, "team_q", envs, [&](const std::filesystem::path& folder) {
    replay_.save(folder / "replay.pt");
    if (extra) extra(folder);
  });
}

void TeamQ::load_checkpoint(const std::filesystem::path& dir, MultiAgentVectorEnv& envs) {
  begin(envs, 0);  // checks the envs and builds the learner; both are overwritten below
  read_checkpoint(dir, "team_q", envs);
  replay_.load(dir / "replay.pt");
}

}  // namespace rl
