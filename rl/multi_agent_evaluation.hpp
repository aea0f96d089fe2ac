#pragma once
// Evaluating a team policy: one episode on each env of a MultiAgentVectorEnv
// at once (env i reset with seed + i), so that a shared network does one
// forward pass per step for every agent of every env. A return is the team's:
// the sum of its agents' rewards (EPyMARL's measure; with a reward every agent
// shares, n times that reward).

#include <cstdint>
#include <functional>
#include <vector>

#include "rl/evaluation.hpp"
#include "rl/multi_agent_vector_env.hpp"

namespace rl {

/// `act` maps every row's observation and action mask to its action
/// ((N * agents) of each). Envs whose episode ended keep stepping, uncounted,
/// until the last one ends.
using TeamAct = std::function<std::vector<int>(const MultiAgentEnv::Observations&,
                                               const MultiAgentEnv::ActionMasks&)>;
/// Sees the envs after the reset and after every step (to film an episode).
using TeamWatch = std::function<void(const MultiAgentVectorEnv&)>;
Evaluation evaluate_team_batched(MultiAgentVectorEnv& envs, std::uint64_t seed, const TeamAct& act,
                                 const TeamWatch& watch = {});

}  // namespace rl
