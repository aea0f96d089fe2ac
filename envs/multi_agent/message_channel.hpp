#pragma once
// A message channel for any multi-agent env: with each action an agent also
// emits one of `messages` discrete messages, and the others observe it at the
// next step. Nothing tells the agents what a message means; they learn it.
//
// Actions: the inner env's n actions times `messages`: action a plays the
// inner action a mod n and sends the message a / n. Observations: the inner
// one, then the last message of every other agent (in index order) as
// m / (messages - 1), or -1 before any was sent. The global state adds
// every agent's last message the same way.

#include <memory>

#include "rl/multi_agent_env.hpp"

namespace rl {

class MessageChannel final : public MultiAgentEnv {
 public:
  MessageChannel(std::unique_ptr<MultiAgentEnv> inner, int messages);

  MultiAgentEnv& inner() { return *inner_; }
  const MultiAgentEnv& inner() const { return *inner_; }
  int messages() const { return messages_; }
  /// The message each agent sent last (-1: none yet).
  const std::vector<int>& last_messages() const { return sent_; }

  /// The inner env's picture.
  RgbFrame render() const override;
  int render_fps() const override { return inner_->render_fps(); }
  Eigen::VectorXf global_state() const override;
  ActionMasks action_masks() const override;

 protected:
  void do_reset(std::optional<std::uint64_t> seed, Observations& out) override;
  bool do_step(const std::vector<int>& actions, Observations& out,
               Eigen::VectorXd& rewards) override;
  void save_state(std::ostream& out) const override;
  void load_state(std::istream& in) override;

 private:
  void observe(Observations& out) const;
  float encoded(int message) const;

  std::unique_ptr<MultiAgentEnv> inner_;
  int messages_;
  std::vector<int> sent_;
  std::vector<int> inner_actions_;
};

}  // namespace rl
