#pragma once
// How well a policy drives a Mountain Car: the share of episodes that reach the
// goal, how many steps those take, and the mean return; and a comparison of the
// learned policy with the random and heuristic baselines in plain words.

#include <nlohmann/json.hpp>
#include <string>

#include "rl/diagnostics.hpp"
#include "rl/evaluation.hpp"

namespace rl::app {

struct PolicyScore {
  std::string policy;  ///< learned | random | heuristic
  int episodes = 0;
  double success_rate = 0;        ///< share of episodes that reached the goal
  double mean_steps_to_goal = 0;  ///< over the episodes that reached it (0 if none)
  double mean_return = 0;

  /// The standard error of success_rate.
  double success_error() const;
  nlohmann::json to_json() const;
};

/// Scores an evaluation; an episode that terminated reached the goal.
PolicyScore score_policy(const std::string& policy, const Evaluation& evaluation);

/// What the three scores say, in a few sentences: whether the policy matters at
/// all under this wind, and how the learned policy compares with the best
/// baseline (differences within two standard errors count as a tie).
std::string compare_in_words(const PolicyScore& learned, const PolicyScore& random,
                             const PolicyScore& heuristic);

/// Whether `learned` is at least as good as `baseline`: its success rate is not
/// below by more than two standard errors.
bool at_least_as_good(const PolicyScore& learned, const PolicyScore& baseline);

/// The learned policy and the two baselines over the same evaluation episodes.
struct Scores {
  PolicyScore learned, random, heuristic;
};

/// Scores `learned` (played on episodes seeded from `eval_seed`) and plays
/// uniformly random actions (drawn from `run_seed`'s "random_policy" stream)
/// and the heuristic (push with the motion) on the same episodes of `env`.
Scores score_with_baselines(const Evaluation& learned, Env<Eigen::VectorXf, int>& env,
                            std::uint64_t eval_seed, std::uint64_t run_seed);

/// Warns when the learned policy never reached the goal, or is below a baseline.
void warn_against_baselines(Diagnostics& diagnostics, const Scores& scores);

}  // namespace rl::app
