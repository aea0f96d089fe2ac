#include "envs/multi_agent/message_channel.hpp"

#include <fmt/format.h>

#include <istream>
#include <ostream>
#include <stdexcept>

namespace rl {
namespace {

const MultiAgentEnv& checked(const std::unique_ptr<MultiAgentEnv>& inner, int messages) {
  if (!inner) throw std::invalid_argument("MessageChannel: the wrapped env is null");
  if (messages < 2) {
    throw std::invalid_argument(
        fmt::format("MessageChannel: messages must be at least 2, got {}", messages));
  }
  return *inner;
}

/// `box` with `extra` more values in [-1, 1].
Box extended(const Box& box, int extra) {
  Eigen::VectorXf low(box.size() + extra), high(box.size() + extra);
  low << box.low, Eigen::VectorXf::Constant(extra, -1.0f);
  high << box.high, Eigen::VectorXf::Constant(extra, 1.0f);
  return Box(low, high);
}

}  // namespace

MessageChannel::MessageChannel(std::unique_ptr<MultiAgentEnv> inner, int messages)
    : MultiAgentEnv(checked(inner, messages).name(), inner->num_agents(),
                    extended(inner->observation_space(), inner->num_agents() - 1),
                    inner->action_space().n * messages,
                    extended(inner->state_space(), inner->num_agents())),
      inner_(std::move(inner)),
      messages_(messages),
      sent_(static_cast<std::size_t>(inner_->num_agents()), -1),
      inner_actions_(static_cast<std::size_t>(inner_->num_agents()), 0) {
  if (auto limit = inner_->episode_limit()) set_episode_limit(*limit);
}

float MessageChannel::encoded(int message) const {
  return message < 0 ? -1.0f : static_cast<float>(message) / static_cast<float>(messages_ - 1);
}

void MessageChannel::observe(Observations& out) const {
  const auto& inner_obs = inner_->observations();
  const auto inner_size = inner_obs.cols();
  for (int i = 0; i < num_agents(); ++i) {
    out.row(i).head(inner_size) = inner_obs.row(i);
    Eigen::Index k = inner_size;
    for (int j = 0; j < num_agents(); ++j) {
      if (j != i) out(i, k++) = encoded(sent_[static_cast<std::size_t>(j)]);
    }
  }
}

void MessageChannel::do_reset(std::optional<std::uint64_t> seed, Observations& out) {
  inner_->reset(seed);
  std::fill(sent_.begin(), sent_.end(), -1);
  observe(out);
}

bool MessageChannel::do_step(const std::vector<int>& actions, Observations& out,
                             Eigen::VectorXd& rewards) {
  const int n = inner_->action_space().n;
  for (std::size_t i = 0; i < actions.size(); ++i) {
    inner_actions_[i] = actions[i] % n;
    sent_[i] = actions[i] / n;
  }
  const auto status = inner_->step(inner_actions_);
  rewards = inner_->rewards();
  observe(out);
  return status.terminated;
}

RgbFrame MessageChannel::render() const { return inner_->render(); }

Eigen::VectorXf MessageChannel::global_state() const {
  const Eigen::VectorXf inner = inner_->global_state();
  Eigen::VectorXf state(inner.size() + num_agents());
  state.head(inner.size()) = inner;
  for (int i = 0; i < num_agents(); ++i)
    state[inner.size() + i] = encoded(sent_[static_cast<std::size_t>(i)]);
  return state;
}

MultiAgentEnv::ActionMasks MessageChannel::action_masks() const {
  const auto inner = inner_->action_masks();
  ActionMasks masks(num_agents(), action_space().n);
  const int n = inner_->action_space().n;
  for (int i = 0; i < num_agents(); ++i) {
    for (int a = 0; a < action_space().n; ++a) masks(i, a) = inner(i, a % n);
  }
  return masks;
}

void MessageChannel::save_state(std::ostream& out) const {
  out << "message_channel";
  for (int m : sent_) out << ' ' << m;
  out << '\n';
  inner_->save(out);
}

void MessageChannel::load_state(std::istream& in) {
  std::string tag;
  in >> tag;
  for (int& m : sent_) in >> m;
  if (!in || tag != "message_channel") {
    throw std::runtime_error(name() + ": malformed saved message channel");
  }
  inner_->load(in);
}

}  // namespace rl
