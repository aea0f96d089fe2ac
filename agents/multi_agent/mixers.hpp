#pragma once
// How a cooperative team's value learners combine the agents' values of their
// chosen actions, Q_i(o_i, a_i), into what the TD target trains:
//   IndependentMixer  nothing is mixed: [B, n] -> [B, n], each agent's value
//                     learns the team reward on its own (independent learners)
//   VdnMixer          Q_tot = sum_i Q_i: [B, n] -> [B, 1] (Sunehag et al.,
//                     "Value-Decomposition Networks For Cooperative
//                     Multi-Agent Learning", AAMAS 2018)
//   QmixMixer         Q_tot = f_s(Q_1, ..., Q_n), monotonic in every Q_i: a
//                     one-hidden-layer mix whose weights come from
//                     hypernetworks over the global state s, made non-negative
//                     by absolute values, an ELU hidden layer and a state
//                     value V(s) as the last bias (Rashid et al., "QMIX:
//                     Monotonic Value Function Factorisation for Deep
//                     Multi-Agent Reinforcement Learning", ICML 2018)
// Monotonicity is what lets each agent act greedily on its own Q_i and still
// maximise Q_tot.

#include <torch/torch.h>

#include <memory>
#include <string>

namespace rl {

class MixerImpl : public torch::nn::Module {
 public:
  /// [B, n] chosen agents' values and [B, state] global states -> [B, k]
  /// (k = n for independent learners, 1 for a mixed team value).
  virtual torch::Tensor forward(const torch::Tensor& agent_values, const torch::Tensor& states) = 0;
};

class IndependentMixerImpl : public MixerImpl {
 public:
  torch::Tensor forward(const torch::Tensor& agent_values, const torch::Tensor&) override {
    return agent_values;
  }
};

class VdnMixerImpl : public MixerImpl {
 public:
  torch::Tensor forward(const torch::Tensor& agent_values, const torch::Tensor&) override {
    return agent_values.sum(1, /*keepdim=*/true);
  }
};

class QmixMixerImpl : public MixerImpl {
 public:
  /// `embed` hidden units of the mix; hypernetworks of `hypernet_hidden` ReLU
  /// units make the weights (EPyMARL's defaults: 32 and 64).
  QmixMixerImpl(int num_agents, int state_size, int embed = 32, int hypernet_hidden = 64);
  torch::Tensor forward(const torch::Tensor& agent_values, const torch::Tensor& states) override;

 private:
  int agents_, embed_;
  torch::nn::Sequential hyper_w1_{nullptr}, hyper_w2_{nullptr}, value_{nullptr};
  torch::nn::Linear hyper_b1_{nullptr};
};

/// The mixer called `name` ("iql", "vdn" or "qmix"); throws
/// std::invalid_argument for another name.
std::shared_ptr<MixerImpl> make_mixer(const std::string& name, int num_agents, int state_size,
                                      int embed, int hypernet_hidden);

}  // namespace rl
