#include "agents/closed_form_mlp.hpp"

#include <stdexcept>

#include "agents/policy_gradient/fast_tanh.hpp"

namespace rl {

void ensure_shape(torch::Tensor& t, std::int64_t rows, std::int64_t cols) {
  if (!t.defined() || t.size(0) != rows || t.size(1) != cols) {
    t = torch::empty({rows, cols}, torch::kFloat32);
  }
}

ClosedFormMlp::ClosedFormMlp(const std::vector<torch::nn::Linear>& layers, Activation activation,
                             bool gradients)
    : activation_(activation) {
  if (layers.empty()) throw std::invalid_argument("ClosedFormMlp: no layers");
  for (const auto& linear : layers) {
    Layer layer{linear->weight, linear->bias, linear->weight.grad(), linear->bias.grad()};
    if (!layer.bias.defined()) throw std::invalid_argument("ClosedFormMlp: a layer has no bias");
    if (gradients && (!layer.weight_grad.defined() || !layer.bias_grad.defined())) {
      throw std::invalid_argument(
          "ClosedFormMlp: the network's parameters have no gradient tensors (wrap it in "
          "FlatParameters first)");
    }
    layers_.push_back(layer);
  }
}

const torch::Tensor& ClosedFormMlp::forward(const torch::Tensor& x, Pass& pass) const {
  const auto rows = x.size(0);
  pass.outputs.resize(layers_.size());
  const torch::Tensor* input = &x;
  for (std::size_t k = 0; k < layers_.size(); ++k) {
    const Layer& layer = layers_[k];
    torch::Tensor& output = pass.outputs[k];
    ensure_shape(output, rows, layer.weight.size(0));
    at::addmm_out(output, layer.bias, *input, layer.weight.t());
    if (k + 1 < layers_.size()) {
      if (activation_ == Activation::kTanh) {
        tanh_in_place(output.data_ptr<float>(), output.numel());
      } else {
        output.relu_();
      }
    }
    input = &output;
  }
  return pass.outputs.back();
}

const torch::Tensor& ClosedFormMlp::backward(const torch::Tensor& x, Pass& pass,
                                             const torch::Tensor& d_output, bool parameters,
                                             bool input) {
  if (parameters && !layers_.front().weight_grad.defined()) {
    throw std::logic_error("ClosedFormMlp: built without gradients");
  }
  pass.d_inputs.resize(layers_.size());
  const torch::Tensor* d_out = &d_output;
  for (std::size_t k = layers_.size(); k-- > 0;) {
    Layer& layer = layers_[k];
    const torch::Tensor& layer_input = k == 0 ? x : pass.outputs[k - 1];
    if (parameters) {
      at::mm_out(layer.weight_grad, d_out->t(), layer_input);
      at::sum_out(layer.bias_grad, *d_out, {0});
    }
    if (k == 0 && !input) break;
    torch::Tensor& d_in = pass.d_inputs[k];
    ensure_shape(d_in, layer_input.size(0), layer_input.size(1));
    at::mm_out(d_in, *d_out, layer.weight);
    if (k == 0) break;
    // Through the activation, from its output: tanh' = 1 - tanh^2; relu' = [out > 0].
    float* d = d_in.data_ptr<float>();
    const float* out = layer_input.data_ptr<float>();
    const auto n = d_in.numel();
    if (activation_ == Activation::kTanh) {
      for (std::int64_t j = 0; j < n; ++j) d[j] *= 1.0f - out[j] * out[j];
    } else {
      for (std::int64_t j = 0; j < n; ++j) d[j] = out[j] > 0.0f ? d[j] : 0.0f;
    }
    d_out = &d_in;
  }
  return input ? pass.d_inputs.front() : none_;
}

void join_columns(const torch::Tensor& left, const torch::Tensor& right, torch::Tensor& joined) {
  ensure_shape(joined, left.size(0), left.size(1) + right.size(1));
  at::cat_out(joined, {left, right}, /*dim=*/1);
}

}  // namespace rl
