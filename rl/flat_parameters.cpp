#include "rl/flat_parameters.hpp"

#include <stdexcept>
#include <string>

namespace rl {

FlatParameters::FlatParameters(torch::nn::Module& module) {
  auto parameters = module.parameters();
  if (parameters.empty())
    throw std::invalid_argument("FlatParameters: the module has no parameters");
  std::int64_t total = 0;
  for (const auto& p : parameters) {
    if (p.scalar_type() != torch::kFloat32) {
      throw std::invalid_argument("FlatParameters: every parameter must be float32");
    }
    total += p.numel();
  }
  torch::NoGradGuard no_grad;
  values_ = torch::empty({total}, torch::kFloat32);
  gradients_ = torch::zeros({total}, torch::kFloat32);
  std::int64_t offset = 0;
  for (auto& p : parameters) {
    const auto n = p.numel();
    auto value_view = values_.narrow(0, offset, n).view(p.sizes());
    value_view.copy_(p);
    p.set_data(value_view);
    // Backward accumulates in place into an existing gradient, so the module's
    // gradients land in the flat tensor.
    p.mutable_grad() = gradients_.narrow(0, offset, n).view(p.sizes());
    offset += n;
  }
  values_.requires_grad_(true);
  values_.mutable_grad() = gradients_;
}

void FlatParameters::restore(const torch::Tensor& snapshot) {
  if (!snapshot.defined() || snapshot.sizes() != values_.sizes()) {
    throw std::invalid_argument("FlatParameters::restore: the snapshot has " +
                                std::to_string(snapshot.defined() ? snapshot.numel() : 0) +
                                " values, the module " + std::to_string(values_.numel()));
  }
  torch::NoGradGuard no_grad;
  values_.copy_(snapshot);
}

double FlatParameters::clip_gradient_norm(double max_norm) {
  torch::NoGradGuard no_grad;
  const double norm = gradients_.norm().item<double>();
  if (max_norm > 0 && norm > max_norm) gradients_.mul_(max_norm / (norm + 1e-6));
  return norm;
}

}  // namespace rl
