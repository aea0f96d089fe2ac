#pragma once
// Dynamic programming on a known model (rl::TabularModel): the ground truth the
// tabular learners are measured against.
//
// With an episode limit H, two references matter:
// - finite_horizon_optimum: the best any policy can do in H steps, allowed to
//   depend on the time left (backward induction over H stages);
// - the H-step return of a good *stationary* policy, which is all a Q-table can
//   express: value iteration's greedy policy, scored exactly with horizon_return.
//   With gamma = 1 that policy maximises the chance of reaching the goal
//   *eventually*, which can be slow: on slippery FrozenLake8x8 it is certain to
//   arrive, but within 200 steps only 77% of the time. A slightly smaller gamma
//   trades certainty for speed and does better within the limit (89%), so
//   best_stationary_policy scores value iteration's policy over a range of
//   discounts and keeps the best.

#include <Eigen/Core>
#include <vector>

#include "rl/tabular_model.hpp"

namespace rl {

struct ValueIterationResult {
  Eigen::VectorXd values;   ///< V(s)
  Eigen::MatrixXd q;        ///< Q(s, a)
  std::vector<int> policy;  ///< a greedy action per state
  int iterations = 0;
  bool converged = false;
};

struct ValueIterationOptions {
  double gamma = 1.0;        ///< discount; 1 is fine for episodic tasks whose rewards end
  double tolerance = 1e-12;  ///< stop when no value moves more than this
  int max_iterations = 1000000;
  /// Actions whose Q is within `tie_tolerance` of the best count as tied...
  double tie_tolerance = 1e-9;
  /// ...and ties go to the action that is best under this smaller discount, which
  /// prefers reaching the reward sooner. With gamma = 1, walking into a wall is
  /// often exactly as good as walking toward the goal; this rule walks.
  double tie_break_gamma = 0.99;
};

/// Bellman optimality iteration; the policy breaks ties as the options say.
ValueIterationResult value_iteration(const TabularModel& model,
                                     const ValueIterationOptions& options = {});

/// Value iteration's greedy policy at the discount (from `gammas`) whose policy
/// scores best within `horizon` steps.
struct StationaryReference {
  double gamma;
  std::vector<int> policy;
  double horizon_return;
};
StationaryReference best_stationary_policy(const TabularModel& model, int horizon,
                                           const std::vector<double>& gammas = {
                                               1.0, 0.99999, 0.9999, 0.999, 0.998, 0.995, 0.99,
                                               0.98, 0.95, 0.9});

/// Expected H-step return from the initial distribution of the best
/// time-dependent policy.
double finite_horizon_optimum(const TabularModel& model, int horizon);

/// Expected H-step return, from the initial distribution, of the stationary
/// policy `policy` (policy(s, a) = probability of a in s; rows sum to 1).
double horizon_return(const TabularModel& model, const Eigen::MatrixXd& policy, int horizon);

/// The deterministic policy `actions` as a probability matrix.
Eigen::MatrixXd one_hot_policy(const std::vector<int>& actions, int num_actions);

/// The greedy policy of a Q-table, with exactly equal maxima sharing the
/// probability (what random tie-breaking does on average).
Eigen::MatrixXd greedy_policy(const Eigen::MatrixXd& q, bool random_ties);

}  // namespace rl
