#pragma once
// multi_agent's compare: algorithms: the deep cooperative learners, each with
// one network shared by the agents (IQL, VDN, QMIX: agents/multi_agent/
// team_q.hpp; MAPPO, IPPO: agents/multi_agent/mappo.hpp) on any multi-agent
// env, Level-Based Foraging as EPyMARL benchmarks it first.

#include <filesystem>
#include <nlohmann/json.hpp>

#include "apps/common/app.hpp"
#include "apps/multi_agent/run_config.hpp"

namespace rl::app::multi_agent {

/// Trains each learner of config.algos for config.seeds seeds (seed, seed + 1,
/// ...), each a training run in run_dir/<algo>/seed-<k>/ (a resumed request
/// skips finished runs and resumes the one with a checkpoint), and returns
/// the comparison's summary; {"stopped": true} when stop-after stopped a run.
nlohmann::json compare_algorithms(const RunRequest& request, const RunConfig& config,
                                  const std::filesystem::path& run_dir, std::uint64_t seed);

}  // namespace rl::app::multi_agent
