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

#include "rl/flat_parameters.hpp"

namespace rl {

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
