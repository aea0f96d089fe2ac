#pragma once
// Generalized advantage estimation (Schulman et al., "High-Dimensional Continuous
// Control Using Generalized Advantage Estimation", ICLR 2016) over a rollout of
// T steps of N envs, stored step-major: element t * N + i is env i at step t.
//
// The caller gives, for every step, the value of the state it reached:
// next_values[t, i] = V(s_{t+1}) of env i's true next state, which on the step
// an episode ends is the final observation's value, not the next episode's
// first. Then
//   delta_t = r_t + gamma * (1 - terminated_t) * next_value_t - value_t
//   A_t     = delta_t + gamma * lambda * (1 - done_t) * A_{t+1},  A_T = 0
// so a time limit (truncated) still bootstraps from the state it stopped in,
// only a real terminal state does not, and no advantage flows across episodes.
// The last step's next value is the bootstrap of the unfinished episode.

#include <cstdint>
#include <vector>

namespace rl {

struct RolloutSignals {
  int steps = 0;  ///< T
  int envs = 0;   ///< N
  const float* rewards = nullptr;
  const float* values = nullptr;
  const float* next_values = nullptr;
  const std::uint8_t* terminated = nullptr;
  const std::uint8_t* truncated = nullptr;
};

/// Writes T * N advantages and returns (advantage + value, the value target).
void compute_gae(const RolloutSignals& rollout, double gamma, double lambda, float* advantages,
                 float* returns);

}  // namespace rl
