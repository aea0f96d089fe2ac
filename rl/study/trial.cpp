#include "rl/study/trial.hpp"

#include <stdexcept>

namespace rl::study {

std::string to_string(TrialState state) {
  switch (state) {
    case TrialState::kRunning:
      return "RUNNING";
    case TrialState::kComplete:
      return "COMPLETE";
    case TrialState::kPruned:
      return "PRUNED";
    case TrialState::kFail:
      return "FAIL";
  }
  throw std::invalid_argument("to_string: not a TrialState");
}

TrialState trial_state_from_string(const std::string& text) {
  for (auto state :
       {TrialState::kRunning, TrialState::kComplete, TrialState::kPruned, TrialState::kFail}) {
    if (to_string(state) == text) return state;
  }
  throw std::invalid_argument("trial state '" + text +
                              "' is not one of RUNNING, COMPLETE, PRUNED, FAIL");
}

std::string to_string(Direction direction) {
  return direction == Direction::kMinimize ? "minimize" : "maximize";
}

Direction direction_from_string(const std::string& text) {
  if (text == "minimize") return Direction::kMinimize;
  if (text == "maximize") return Direction::kMaximize;
  throw std::invalid_argument("direction '" + text + "' is not minimize or maximize");
}

}  // namespace rl::study
