#pragma once
// Rules that watch a training run's progress rows for the common failures of
// each family of agents, and say in plain words what they saw (with the
// number and the env step), why it matters, and which config key to change.
// The training run (rl/training_run.hpp) feeds every rule each progress row
// as it is written, and asks each for its conclusions once training ends; a
// trainee brings its family's rules (Trainee::diagnostic_rules()).
//
//   auto rules = policy_gradient_rules();
//   for (const RunSample& sample : rows) for (auto& rule : rules) rule->observe(sample, out);
//   for (auto& rule : rules) rule->conclude(outcome, out);
//
// A rule speaks once (Diagnostics keeps the first warning of each code), and
// only on evidence: thresholds sit far from what the shipped tuned configs
// show, since a false alarm teaches a learner to ignore the warnings.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rl/diagnostics.hpp"

namespace rl {

/// One progress row as the rules see it: the columns of progress.csv by
/// name, and the best training episode so far.
struct RunSample {
  const std::vector<std::string>* columns = nullptr;
  const std::vector<double>* row = nullptr;
  /// The largest return of a training episode ended by this row's step (NaN: none yet).
  double best_return = 0;

  std::int64_t env_steps() const;
  /// The column's value; NaN if the row has no such column.
  double get(const std::string& column) const;
};

/// How the run ended, for the rules' conclusions.
struct RunOutcome {
  std::int64_t env_steps = 0;
  double eval_mean_return = 0;
  double train_recent_mean = 0;  ///< the last 20 training episodes
  bool ended_at_budget = false;  ///< used its whole budget: no check passed, no stop rule
};

class DiagnosticRule {
 public:
  virtual ~DiagnosticRule() = default;
  /// Each progress row, in order.
  virtual void observe(const RunSample& /*sample*/, Diagnostics& /*out*/) {}
  /// Once, after training.
  virtual void conclude(const RunOutcome& /*outcome*/, Diagnostics& /*out*/) {}
};

using DiagnosticRules = std::vector<std::unique_ptr<DiagnosticRule>>;

/// What the policy-gradient rules know of the agent's settings.
struct PolicyGradientSettings {
  double max_grad_norm = 0;  ///< the gradient clip (0: off)
};

/// PPO, A2C and REINFORCE, from the columns entropy, approx_kl, clip_fraction,
/// value_loss, explained_variance, grad_norm and grad_clipped (each rule skips
/// a column that is absent or NaN):
///   entropy_collapsed   entropy below a tenth of its start while the training
///                       mean had not moved from its start;
///   steps_too_big       approximate KL above 0.05 or clip fraction above 0.35
///                       in at least half of ten or more updates;
///   critic_not_learning explained variance below 0.05 over the last half of
///                       the run with a value loss that did not come down, or
///                       the value loss 1000 times its early level;
///   returns_scale       the value loss's median above 1e5 (returns of a huge scale);
///   gradients_always_clipped  every optimizer step clipped in 90 % of updates
///                       or more, by a median norm over 1000 times max_grad_norm.
/// The critic and gradient rules speak only of a run that used its whole
/// budget short of its goal (RunOutcome::ended_at_budget).
DiagnosticRules policy_gradient_rules(const PolicyGradientSettings& settings = {});

/// What the value-based rules know of the agent's settings.
struct ValueBasedSettings {
  double epsilon_floor = 0.05;  ///< where exploration ends
  /// False when something else explores (noisy layers): no epsilon rules then.
  bool epsilon_explores = true;
  std::int64_t buffer_size = 0;
  std::int64_t learning_starts = 0;
  int batch_size = 0;
  std::int64_t target_update_interval = 0;
  double tau = 1;
  int train_freq = 1;
  std::int64_t episode_limit = 0;  ///< the env's time limit (0: none known)
};

/// DQN and its family, from the columns epsilon, loss and mean_q and the
/// settings:
///   q_overestimation    mean Q above twice the best return any training
///                       episode earned, three rows running, or above twice
///                       the training mean over the run's last rows;
///   loss_growing        the TD loss's median over the last quarter of the
///                       run 1000 times the least of its first three values;
///   exploration_ended_early  epsilon at its floor while the training mean
///                       had not moved from its start;
///   exploration_left_high    the greedy evaluation far above training while
///                       epsilon ends above 0.1 at the end of the budget
///                       (these two only where epsilon_explores);
///   replay_too_small, learning_starts_too_early, target_every_update:
///                       settings that undo replay or the target network.
DiagnosticRules value_based_rules(const ValueBasedSettings& settings);

/// SAC and TD3, from the columns ent_coef (SAC), mean_q and saturation:
///   temperature_collapsed  alpha below 1e-4 while the training mean had not
///                       moved from its start;
///   temperature_exploded   alpha above 100;
///   critic_diverging    |mean Q| over ten times the largest return seen (and
///                       over 100), three rows running;
///   actions_saturated   over 90 % of the action components at the bounds over
///                       the last half of a run that used its whole budget.
DiagnosticRules actor_critic_rules();

/// Every run, judged against a target (the greedy checks' solved_return, or
/// the stop rule's mean):
///   no_progress         training returns flat (within two standard errors,
///                       or by less than 2 % of the target's size)
///                       over the last 30 % of the run's steps, below the target;
///   budget_far_from_target  the whole budget used, the final training mean
///                       more than 10 % of the target's size below it, with
///                       what to change first (the other warnings, if any).
/// `returns` and `end_steps` are the training episodes, filled as the run goes.
DiagnosticRules run_rules(double target, const std::vector<double>* returns,
                          const std::vector<double>* end_steps);

}  // namespace rl
