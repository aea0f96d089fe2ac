#pragma once
// DQN's gradient written out by hand for the built-in Q-network with one value
// per action (no dueling head, no distribution, no noisy layers: a ReLU MLP):
// the same numbers as autograd through Dqn::compute_loss() up to float
// rounding, without autograd's per-operation bookkeeping. Dqn uses it where it
// is exactly right (see DqnConfig::closed_form_gradient);
// tests/agents/value_based/dqn_closed_form_test.cpp checks the agreement and
// rl_bench's BM_DqnUpdate times both.
//
// Over a minibatch of B with weights w (all 1 without prioritized replay),
// delta_i = Q(s_i, a_i) - y_i and
//   y_i = r_i + discount_i (1 - terminated_i) Q'(s'_i, a*_i),
//   a*_i = argmax_a Q(s'_i, a) (Double DQN; else argmax_a Q'(s'_i, a)),
// the loss is mean_i(w_i l(delta_i)) with l Huber (0.5 d^2 within 1, |d| - 0.5
// beyond) or squared, so d loss / d Q(s_i, a_i) = w_i clamp(delta_i, -1, 1) / B
// or w_i 2 delta_i / B, and 0 for the actions not taken.

#include <torch/torch.h>

#include "agents/closed_form_mlp.hpp"
#include "agents/value_based/q_network.hpp"
#include "rl/replay_buffer.hpp"

namespace rl {

class DqnClosedForm {
 public:
  enum class Loss { kHuber, kSquared };

  /// The networks must be ones supports() takes, the online one with gradient
  /// tensors (FlatParameters gives them); throws std::invalid_argument
  /// otherwise. Their tensors are shared: optimizer and target steps are seen.
  DqnClosedForm(QNetwork online, QNetwork target);
  /// Whether both are the built-in QNetworkImpl with one value per action, no
  /// dueling head and no noisy layers.
  static bool supports(const QNetwork& online, const QNetwork& target);

  struct Step {
    double loss = 0;
    double mean_q = 0;  ///< of the batch's taken actions
  };
  /// Overwrites the online network's gradients with those of the loss on
  /// `batch`, its rows weighted by batch.weights if `weighted`; each row's
  /// TD error (y - Q) goes into `td_errors` [B].
  Step gradient(const ReplayBatch& batch, bool double_dqn, Loss loss, bool weighted,
                torch::Tensor& td_errors);

 private:
  ClosedFormMlp online_, target_;
  ClosedFormMlp::Pass pass_, next_online_pass_, next_target_pass_;
  torch::Tensor d_output_;
};

}  // namespace rl
