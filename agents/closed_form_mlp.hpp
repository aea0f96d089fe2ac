#pragma once
// A stack of linear layers run and differentiated without autograd: the
// forward pass keeps each layer's activated output, the backward pass is two
// matrix products per layer (one for the weights' gradient, one for the
// layer's input). Hidden layers are activated (ReLU or tanh), the last is
// linear.
//
// Why: with layers of a few hundred units and batches of a few hundred rows,
// autograd's cost is bookkeeping, not arithmetic. The closed-form gradients
// (agents/policy_gradient/fast_actor_critic.hpp, agents/actor_critic/
// sac_closed_form.hpp) run their networks through this and write the loss's
// derivative by hand.

#include <torch/torch.h>

#include <vector>

namespace rl {

class ClosedFormMlp {
 public:
  enum class Activation { kRelu, kTanh };

  /// One pass's buffers, kept between calls of the same batch size.
  struct Pass {
    std::vector<torch::Tensor> outputs;   ///< per layer, [B, width]; activated but the last
    std::vector<torch::Tensor> d_inputs;  ///< per layer: d loss / d its input
  };

  /// Wraps `layers` (their tensors are shared, so updates to them are seen).
  /// With `gradients`, each parameter must have a gradient tensor
  /// (FlatParameters gives them views of its flat gradient), which backward()
  /// overwrites.
  ClosedFormMlp(const std::vector<torch::nn::Linear>& layers, Activation activation,
                bool gradients);

  /// Runs the layers on x [B, inputs], keeping the activations in `pass`;
  /// returns the output [B, outputs].
  const torch::Tensor& forward(const torch::Tensor& x, Pass& pass) const;
  /// From d loss / d output [B, outputs] of the forward pass on x kept in
  /// `pass`: with `parameters`, overwrites the layers' gradients; with
  /// `input`, also returns d loss / d x [B, inputs] (else an undefined tensor).
  const torch::Tensor& backward(const torch::Tensor& x, Pass& pass, const torch::Tensor& d_output,
                                bool parameters, bool input);

  std::int64_t inputs() const { return layers_.front().weight.size(1); }
  std::int64_t outputs() const { return layers_.back().weight.size(0); }

 private:
  struct Layer {
    torch::Tensor weight, bias, weight_grad, bias_grad;
  };
  std::vector<Layer> layers_;
  Activation activation_;
  torch::Tensor none_;
};

/// `t` as a float32 [rows, cols] buffer, reallocated only when the shape changes.
void ensure_shape(torch::Tensor& t, std::int64_t rows, std::int64_t cols);

/// [left, right] side by side into `joined` (a critic's input: observations
/// and actions), reusing its buffer.
void join_columns(const torch::Tensor& left, const torch::Tensor& right, torch::Tensor& joined);

}  // namespace rl
