// The matrix products of one gradient step through a fully connected network,
// and nothing else: the arithmetic limit a whole step is measured against.
// A step is `forward_passes` forward passes of `rows` rows (each layer one
// addmm), then one backward pass: every layer's weight gradient, and every
// layer's input gradient but the first's (nobody needs d loss / d observation).
// Biases, activations and the optimizer are left out on purpose: they are the
// overhead the bound leaves room for.
#pragma once

#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include <cstdint>
#include <utility>
#include <vector>

#include "agents/torch_runtime.hpp"

namespace rl::bench {

class MlpGemms {
 public:
  /// `widths` are the layer sizes from the input to the output, e.g. {4, 128, 128, 2}.
  MlpGemms(std::vector<std::int64_t> widths, std::int64_t rows, int forward_passes)
      : widths_(std::move(widths)), rows_(rows), forward_passes_(forward_passes) {
    activations_.push_back(torch::randn({rows_, widths_[0]}));
    for (std::size_t k = 0; k + 1 < widths_.size(); ++k) {
      weights_.push_back(torch::randn({widths_[k + 1], widths_[k]}));
      biases_.push_back(torch::randn({widths_[k + 1]}));
      activations_.push_back(torch::empty({rows_, widths_[k + 1]}));
      weight_grads_.push_back(torch::empty({widths_[k + 1], widths_[k]}));
      input_grads_.push_back(torch::empty({rows_, widths_[k]}));
    }
  }

  /// One step's products.
  void run() {
    for (int pass = 0; pass < forward_passes_; ++pass) {
      for (std::size_t k = 0; k < weights_.size(); ++k) {
        at::addmm_out(activations_[k + 1], biases_[k], activations_[k], weights_[k].t());
      }
    }
    for (std::size_t k = weights_.size(); k-- > 0;) {
      const auto& d_out = activations_[k + 1];  // stands in for d loss / d output
      at::mm_out(weight_grads_[k], d_out.t(), activations_[k]);
      if (k > 0) at::mm_out(input_grads_[k], d_out, weights_[k]);
    }
    benchmark::DoNotOptimize(weight_grads_[0].data_ptr<float>());
  }

  /// The floating-point operations of one run(): 2 m n k per product.
  double flops() const {
    double total = 0;
    for (std::size_t k = 0; k + 1 < widths_.size(); ++k) {
      const double layer = 2.0 * static_cast<double>(rows_ * widths_[k] * widths_[k + 1]);
      total += forward_passes_ * layer + layer;  // the forward passes and the weight gradient
      if (k > 0) total += layer;                 // the input gradient
    }
    return total;
  }

 private:
  std::vector<std::int64_t> widths_;
  std::int64_t rows_;
  int forward_passes_;
  std::vector<torch::Tensor> weights_, biases_, activations_, weight_grads_, input_grads_;
};

/// Times `networks` stepped together, reporting their MFLOP per step and the FLOP rate.
inline void time_gemms(benchmark::State& state, std::vector<MlpGemms>& networks) {
  set_torch_threads(1);
  for (auto _ : state) {
    for (auto& network : networks) network.run();
  }
  double flops = 0;
  for (const auto& network : networks) flops += network.flops();
  state.counters["MFLOP"] = flops / 1e6;
  state.counters["GFLOP/s"] =
      benchmark::Counter(flops * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace rl::bench
