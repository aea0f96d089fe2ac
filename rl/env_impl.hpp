#pragma once
// Template definitions for rl/env.hpp; include that header, not this one.

#include <cmath>
#include <stdexcept>
#include <string>

namespace rl {

template <class Obs, class Act>
void Env<Obs, Act>::check_action(const Act& action) const {
  if constexpr (std::is_same_v<Act, int>) {
    const auto* space = std::get_if<Discrete>(&action_space());
    if (space == nullptr) throw mismatched_action_space("int (Discrete)");
    if (!space->contains(action)) {
      throw std::invalid_argument(name() + ": action " + std::to_string(action) + " is outside " +
                                  describe(action_space()));
    }
  } else if constexpr (std::is_same_v<Act, Eigen::VectorXi>) {
    const auto* space = std::get_if<MultiDiscrete>(&action_space());
    if (space == nullptr) throw mismatched_action_space("Eigen::VectorXi (MultiDiscrete)");
    if (!space->contains(action)) {
      std::string values;
      for (Eigen::Index i = 0; i < action.size(); ++i) {
        values += (i == 0 ? "" : " ") + std::to_string(action[i]);
      }
      throw std::invalid_argument(name() + ": action [" + values + "] is outside " +
                                  describe(action_space()));
    }
  } else {
    const auto* space = std::get_if<Box>(&action_space());
    if (space == nullptr) throw mismatched_action_space("Eigen::VectorXf (Box)");
    if (action.size() != space->size()) {
      throw std::invalid_argument(name() + ": action has " + std::to_string(action.size()) +
                                  " elements, the action space " + describe(action_space()) +
                                  " has " + std::to_string(space->size()));
    }
    if (!action.allFinite()) throw std::invalid_argument(name() + ": action is not finite");
  }
}

template <class Obs, class Act>
std::logic_error Env<Obs, Act>::mismatched_action_space(const std::string& type) const {
  return std::logic_error(name() + ": actions are " + type + " but the action space is " +
                          describe(action_space()));
}

template <class Obs, class Act>
Obs Env<Obs, Act>::blank_observation() const {
  if constexpr (std::is_same_v<Obs, int>) {
    return 0;
  } else {
    return Eigen::VectorXf::Zero(std::get<Box>(observation_space()).size());
  }
}

template <class Obs, class Act>
Eigen::VectorXf Env<Obs, Act>::flat(const Obs& obs) {
  if constexpr (std::is_same_v<Obs, int>) {
    return Eigen::VectorXf::Constant(1, static_cast<float>(obs));
  } else {
    return obs;
  }
}

template <class Obs, class Act>
Act Env<Obs, Act>::typed_action(const Eigen::VectorXf& action) const {
  if constexpr (std::is_same_v<Act, int>) {
    if (action.size() != 1 || action[0] != std::round(action[0])) {
      throw std::invalid_argument(name() + ": a discrete action must be one integer");
    }
    return static_cast<int>(action[0]);
  } else if constexpr (std::is_same_v<Act, Eigen::VectorXi>) {
    for (Eigen::Index i = 0; i < action.size(); ++i) {
      // Finite and integral, and small enough for an int (checked before the cast).
      if (!(action[i] == std::round(action[i]) && std::abs(action[i]) < 1e9f)) {
        throw std::invalid_argument(name() + ": element " + std::to_string(i) +
                                    " of a multi-discrete action is not an integer");
      }
    }
    return action.cast<int>();
  } else {
    return action;
  }
}

}  // namespace rl
