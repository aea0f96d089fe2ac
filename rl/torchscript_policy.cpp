#include "rl/torchscript_policy.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <stdexcept>

#include "rl/torch_files.hpp"

namespace rl {

TorchScriptPolicy::TorchScriptPolicy(const std::filesystem::path& path, int observation_size,
                                     int num_actions, int probe_rows)
    : path_(path), num_actions_(num_actions) {
  module_ = load_module(path);
  module_.eval();
  has_memory_ = module_.find_method("initial_memory").has_value();
  const auto probe = torch::zeros({probe_rows, observation_size});
  torch::Tensor output;
  try {
    torch::NoGradGuard no_grad;
    if (has_memory_) {
      torch::Tensor memory = initial_memory(probe_rows);
      output = split_memory(module_.forward({probe, memory}), probe_rows, memory, "forward()");
    } else {
      output = module_.forward({probe}).toTensor();
    }
  } catch (const std::exception& error) {
    const std::string what = error.what();
    throw std::runtime_error(
        fmt::format("{}: forward() does not accept observations of shape [B, {}]: {}",
                    path.string(), observation_size, what.substr(0, what.find('\n'))));
  }
  to_actions(output, probe.size(0));
}

std::vector<int> TorchScriptPolicy::act(const torch::Tensor& observations) {
  torch::NoGradGuard no_grad;
  return to_actions(module_.forward({observations}).toTensor(), observations.size(0));
}

std::vector<int> TorchScriptPolicy::act(const torch::Tensor& observations,
                                        const torch::Tensor& masks) {
  torch::NoGradGuard no_grad;
  torch::Tensor output;
  try {
    output = module_.forward({observations, masks}).toTensor();
  } catch (const std::exception& error) {
    const std::string what = error.what();
    throw std::runtime_error(
        fmt::format("{}: forward() does not accept observations and action masks: {}",
                    path_.string(), what.substr(0, what.find('\n'))));
  }
  return to_actions(output, observations.size(0));
}

torch::Tensor TorchScriptPolicy::scores(const torch::Tensor& observations) {
  const auto method = module_.find_method("scores");
  if (!method) throw std::runtime_error(path_.string() + ": the module has no scores() method");
  torch::NoGradGuard no_grad;
  torch::Tensor output;
  try {
    output = (*method)({observations}).toTensor();
  } catch (const std::exception& error) {
    const std::string what = error.what();
    throw std::runtime_error(fmt::format("{}: scores() does not accept observations: {}",
                                         path_.string(), what.substr(0, what.find('\n'))));
  }
  return checked_scores(output, observations.size(0));
}

torch::Tensor TorchScriptPolicy::checked_scores(const torch::Tensor& output,
                                                std::int64_t rows) const {
  if (output.dim() != 2 || output.size(0) != rows || output.size(1) != num_actions_ ||
      !output.is_floating_point()) {
    throw std::runtime_error(fmt::format(
        "{}: scores() must return [{}, {}] floats, returned shape [{}] of type {}", path_.string(),
        rows, num_actions_, fmt::join(output.sizes(), ", "), std::string(output.dtype().name())));
  }
  return output.to(torch::kFloat32).contiguous();
}

torch::Tensor TorchScriptPolicy::split_memory(const c10::IValue& output, std::int64_t rows,
                                              torch::Tensor& memory, const char* what) const {
  if (!output.isTuple() || output.toTupleRef().elements().size() != 2 ||
      !output.toTupleRef().elements()[0].isTensor() ||
      !output.toTupleRef().elements()[1].isTensor()) {
    throw std::runtime_error(fmt::format(
        "{}: {} of a policy with memory must return (result, memory)", path_.string(), what));
  }
  const auto next = output.toTupleRef().elements()[1].toTensor();
  if (next.dim() < 1 || next.size(0) != rows) {
    throw std::runtime_error(fmt::format("{}: {} returned memory for [{}] rows, not {}",
                                         path_.string(), what, fmt::join(next.sizes(), ", "),
                                         rows));
  }
  memory = next;
  return output.toTupleRef().elements()[0].toTensor();
}

torch::Tensor TorchScriptPolicy::initial_memory(int rows) {
  if (!has_memory_) return {};
  torch::NoGradGuard no_grad;
  const auto output = module_.get_method("initial_memory")({rows});
  if (!output.isTensor() || output.toTensor().dim() < 1 || output.toTensor().size(0) != rows) {
    throw std::runtime_error(fmt::format("{}: initial_memory({}) must return a tensor of {} rows",
                                         path_.string(), rows, rows));
  }
  return output.toTensor();
}

std::vector<int> TorchScriptPolicy::act(const torch::Tensor& observations,
                                        const torch::Tensor& masks, torch::Tensor& memory) {
  if (!has_memory_) return act(observations, masks);
  torch::NoGradGuard no_grad;
  const auto rows = observations.size(0);
  return to_actions(
      split_memory(module_.forward({observations, memory, masks}), rows, memory, "forward()"),
      rows);
}

torch::Tensor TorchScriptPolicy::scores(const torch::Tensor& observations, torch::Tensor& memory) {
  if (!has_memory_) return scores(observations);
  const auto method = module_.find_method("scores");
  if (!method) throw std::runtime_error(path_.string() + ": the module has no scores() method");
  torch::NoGradGuard no_grad;
  const auto rows = observations.size(0);
  return checked_scores(split_memory((*method)({observations, memory}), rows, memory, "scores()"),
                        rows);
}

std::vector<int> TorchScriptPolicy::to_actions(const torch::Tensor& output,
                                               std::int64_t batch) const {
  if (output.dim() != 1 || output.size(0) != batch || output.is_floating_point()) {
    throw std::runtime_error(
        fmt::format("{}: forward() must return one integer action per observation ([{}] integers), "
                    "returned shape [{}] of type {}",
                    path_.string(), batch, fmt::join(output.sizes(), ", "),
                    std::string(output.dtype().name())));
  }
  const auto actions = output.to(torch::kInt64).contiguous();
  std::vector<int> result(static_cast<std::size_t>(batch));
  for (std::int64_t i = 0; i < batch; ++i) {
    const auto a = actions.data_ptr<std::int64_t>()[i];
    if (a < 0 || a >= num_actions_) {
      throw std::runtime_error(fmt::format("{}: forward() returned action {}, outside [0, {})",
                                           path_.string(), a, num_actions_));
    }
    result[static_cast<std::size_t>(i)] = static_cast<int>(a);
  }
  return result;
}

}  // namespace rl
