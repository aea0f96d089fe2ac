#pragma once
// The part of a checkpoint every gradient-trained agent here shares: all
// parameters (one flat tensor), the optimizer's state (Adam's or RMSprop's
// moments and step counts) and the agent's own sampling generator, so that a
// resumed run draws the same actions and minibatches as an uninterrupted one.

#include <torch/torch.h>

#include <filesystem>

#include "rl/flat_parameters.hpp"

namespace rl {

/// Writes learner.pt and optimizer.pt into `dir`.
void save_learner_state(const std::filesystem::path& dir, const FlatParameters& parameters,
                        torch::optim::Optimizer& optimizer, const at::Generator& generator);

/// Reads them back; throws naming the file if the parameter count differs
/// (a checkpoint of another network).
void load_learner_state(const std::filesystem::path& dir, FlatParameters& parameters,
                        torch::optim::Optimizer& optimizer, at::Generator& generator);

}  // namespace rl
