#pragma once
// The full transition model of a finite env, as Gymnasium's `env.P`: for every state
// and action, the list of possible outcomes with their probabilities.

#include <vector>

namespace rl {

/// One possible outcome of taking an action in a state.
struct Outcome {
  double probability;
  int next_state;
  double reward;
  bool terminated;
};

/// P[state][action] -> outcomes, plus the distribution of the first state.
/// Outcomes are listed as the env draws them (duplicates are kept, as in
/// Gymnasium's tables), so sampling from this list is sampling from the env.
struct TabularModel {
  int num_states = 0;
  int num_actions = 0;
  std::vector<std::vector<std::vector<Outcome>>> transitions;
  std::vector<double> initial_distribution;

  const std::vector<Outcome>& outcomes(int state, int action) const {
    return transitions[state][action];
  }
};

}  // namespace rl
