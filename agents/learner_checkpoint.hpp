#pragma once
// The part of a checkpoint every gradient-trained agent here shares: all
// parameters (one flat tensor), the optimizer's state (Adam's or RMSprop's
// moments and step counts) and the agent's own sampling generator, so that a
// resumed run draws the same actions and minibatches as an uninterrupted one.

#include <torch/torch.h>

#include <filesystem>
#include <functional>
#include <ostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "rl/flat_parameters.hpp"

namespace rl {

/// Named tensors (networks' flat parameters, generator states) as one archive
/// file, and reading them back by name.
void save_tensor_archive(const std::filesystem::path& file,
                         const std::vector<std::pair<std::string, torch::Tensor>>& tensors);
std::vector<torch::Tensor> load_tensor_archive(const std::filesystem::path& file,
                                               const std::vector<std::string>& names);
/// Copies `values` (archive `file`'s entry `name`) into `parameters`; throws
/// naming both if the sizes differ (a checkpoint of another network).
void restore_flat(FlatParameters& parameters, const torch::Tensor& values,
                  const std::filesystem::path& file, const std::string& name);

/// Writes learner.pt and optimizer.pt into `dir`.
void save_learner_state(const std::filesystem::path& dir, const FlatParameters& parameters,
                        torch::optim::Optimizer& optimizer, const at::Generator& generator);

/// Reads them back; throws naming the file if the parameter count differs
/// (a checkpoint of another network).
void load_learner_state(const std::filesystem::path& dir, FlatParameters& parameters,
                        torch::optim::Optimizer& optimizer, at::Generator& generator);

/// A whole agent checkpoint, swapped in for `dir` atomically: the learner
/// state, state.txt written by `write_state` (the agent's counters and its
/// env), and the caller's files (`extra`, may be empty).
void write_agent_checkpoint(const std::filesystem::path& dir, const FlatParameters& parameters,
                            torch::optim::Optimizer& optimizer, const at::Generator& generator,
                            const std::function<void(std::ostream&)>& write_state,
                            const std::function<void(const std::filesystem::path&)>& extra);

/// Loads the learner state of write_agent_checkpoint's folder and returns its
/// state.txt for the agent to read.
std::istringstream read_agent_checkpoint(const std::filesystem::path& dir,
                                         FlatParameters& parameters,
                                         torch::optim::Optimizer& optimizer,
                                         at::Generator& generator);

}  // namespace rl
