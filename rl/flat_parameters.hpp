#pragma once
// One contiguous tensor behind all of a module's parameters, and another behind
// their gradients. Small networks are bound by per-operation overhead, not
// arithmetic: torch::optim::Adam over a 3-layer MLP runs ~60 small operations per
// step (a dozen per parameter tensor), gradient clipping another ~15. Over one
// flat tensor the same Adam step and clipping are a dozen operations in all, with
// identical arithmetic. The module's parameters stay ordinary leaf tensors that
// are views into the flat one, so forward, backward and saving are unchanged.

#include <torch/torch.h>

namespace rl {

class FlatParameters {
 public:
  /// Re-seats every parameter of `module` (and its gradient) into flat storage,
  /// keeping the current values. Give `values()` to the optimizer.
  explicit FlatParameters(torch::nn::Module& module);

  /// All parameters, [total] float32; its grad() is gradients().
  const torch::Tensor& values() const { return values_; }
  const torch::Tensor& gradients() const { return gradients_; }
  std::int64_t size() const { return values_.numel(); }
  /// Zeroes the gradients in place (backward then accumulates into them).
  void zero_grad() { gradients_.zero_(); }
  /// A copy of all parameter values, and putting such a copy back (keeping the
  /// best policy seen during training); restore() throws if the sizes differ.
  torch::Tensor snapshot() const { return values_.detach().clone(); }
  void restore(const torch::Tensor& snapshot);
  /// Scales the gradients down so that their global L2 norm is at most
  /// `max_norm` (torch::nn::utils::clip_grad_norm_'s rule; 0 leaves them as
  /// they are); returns the norm before clipping.
  double clip_gradient_norm(double max_norm);

 private:
  torch::Tensor values_;
  torch::Tensor gradients_;
};

}  // namespace rl
