#pragma once
// One trial of a study as plain data: its parameters, what it reported on the way
// (intermediate values by step, for pruners) and how it ended. Samplers and
// pruners read a study's history as a std::vector<Trial>; storing it is someone
// else's job.

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "rl/study/search_space.hpp"

namespace rl::study {

/// Optuna's TrialState, without WAITING.
enum class TrialState {
  kRunning,   ///< started, not finished
  kComplete,  ///< finished with a value
  kPruned,    ///< stopped early by a pruner; its intermediate values stand for it
  kFail,      ///< crashed or returned no usable value; samplers ignore it
};

/// "RUNNING", "COMPLETE", "PRUNED", "FAIL".
std::string to_string(TrialState state);
/// The inverse of to_string(TrialState); throws std::invalid_argument for other text.
TrialState trial_state_from_string(const std::string& text);

/// Whether the study looks for the smallest or the largest value.
enum class Direction { kMinimize, kMaximize };

/// "minimize", "maximize".
std::string to_string(Direction direction);
/// The inverse of to_string(Direction); throws std::invalid_argument for other text.
Direction direction_from_string(const std::string& text);

/// Whether `a` is a better value than `b` in `direction` (strictly).
inline bool is_better(double a, double b, Direction direction) {
  return direction == Direction::kMinimize ? a < b : a > b;
}

struct Trial {
  int number = 0;  ///< 0, 1, 2, ... in the order trials started
  TrialState state = TrialState::kRunning;
  Params params;  ///< the sampled value of each parameter
  /// Values reported during training (e.g. evaluation return), by step.
  std::map<std::int64_t, double> intermediate_values;
  /// The objective, once complete.
  std::optional<double> value;

  /// The latest step with an intermediate value, if any.
  std::optional<std::int64_t> last_step() const {
    if (intermediate_values.empty()) return std::nullopt;
    return intermediate_values.rbegin()->first;
  }
};

}  // namespace rl::study
