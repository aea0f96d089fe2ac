#include "rl/diagnostic_rules.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace rl {

std::int64_t RunSample::env_steps() const {
  return static_cast<std::int64_t>(std::llround(get("env_steps")));
}

double RunSample::get(const std::string& column) const {
  const auto found = std::find(columns->begin(), columns->end(), column);
  if (found == columns->end()) return std::numeric_limits<double>::quiet_NaN();
  return (*row)[static_cast<std::size_t>(found - columns->begin())];
}

namespace {

double median(std::vector<double> values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

/// The finite values of one column over the rows, with their steps.
struct ColumnHistory {
  std::vector<double> values;
  std::vector<std::int64_t> steps;
  void add(const RunSample& sample, const std::string& column) {
    const double value = sample.get(column);
    if (!std::isfinite(value)) return;
    values.push_back(value);
    steps.push_back(sample.env_steps());
  }
  /// The values from fraction `from` to fraction `to` of the rows.
  std::vector<double> slice(double from, double to) const {
    const auto n = static_cast<double>(values.size());
    return {values.begin() + static_cast<std::ptrdiff_t>(from * n),
            values.begin() + static_cast<std::ptrdiff_t>(to * n)};
  }
};

/// Whether the training mean is still where it started: within a tenth of
/// its size (at least 1) of its first value.
struct StartingMean {
  double first = std::numeric_limits<double>::quiet_NaN();
  void see(double mean) {
    if (std::isnan(first) && std::isfinite(mean)) first = mean;
  }
  bool unmoved(double mean) const {
    return std::isfinite(first) && std::isfinite(mean) &&
           mean <= first + 0.1 * std::max(1.0, std::abs(first));
  }
};

// --- policy gradients ---------------------------------------------------------

class EntropyCollapsed : public DiagnosticRule {
 public:
  void observe(const RunSample& sample, Diagnostics& out) override {
    const double entropy = sample.get("entropy"), mean = sample.get("mean_return_100");
    start_.see(mean);
    if (!std::isfinite(entropy)) return;
    if (std::isnan(first_)) first_ = entropy;
    if (first_ > 0 && entropy < 0.1 * first_ && start_.unmoved(mean)) {
      out.warn(
          "entropy_collapsed",
          fmt::format(
              "the policy's entropy fell to {:.3g} at step {}, below a tenth of its "
              "first logged value ({:.3g}), while the training mean ({:.1f}) had not moved from "
              "{:.1f}: the policy became nearly deterministic before it learned, "
              "and will explore no more. Lower learning_rate, or raise ent_coef.",
              entropy, sample.env_steps(), first_, mean, start_.first),
          sample.env_steps());
    }
  }

 private:
  double first_ = std::numeric_limits<double>::quiet_NaN();
  StartingMean start_;
};

class StepsTooBig : public DiagnosticRule {
 public:
  void observe(const RunSample& sample, Diagnostics& out) override {
    const double kl = sample.get("approx_kl"), clipped = sample.get("clip_fraction");
    if (!std::isfinite(kl) && !std::isfinite(clipped)) return;
    ++updates_;
    if ((std::isfinite(kl) && kl > 0.05) || (std::isfinite(clipped) && clipped > 0.35)) {
      if (big_ == 0) first_kl_ = kl, first_clipped_ = clipped, first_step_ = sample.env_steps();
      ++big_;
    }
    if (updates_ >= 10 && 2 * big_ >= updates_) {
      out.warn("steps_too_big",
               fmt::format("each update moves the policy far from the one that collected its "
                           "data: approximate KL {:.3f} and clip fraction {:.2f} at step {}, and "
                           "as far in {} of {} updates since (PPO works with a KL near "
                           "0.01-0.02 and a clip fraction under 0.2-0.3). Lower learning_rate "
                           "or n_epochs, or tighten clip_range.",
                           first_kl_, first_clipped_, first_step_, big_, updates_),
               first_step_);
    }
  }

 private:
  int updates_ = 0, big_ = 0;
  double first_kl_ = 0, first_clipped_ = 0;
  std::int64_t first_step_ = 0;
};

class CriticNotLearning : public DiagnosticRule {
 public:
  void observe(const RunSample& sample, Diagnostics&) override {
    explained_.add(sample, "explained_variance");
    value_loss_.add(sample, "value_loss");
  }
  void conclude(const RunOutcome& outcome, Diagnostics& out) override {
    if (value_loss_.values.size() >= 10) {
      const double typical = median(value_loss_.values);
      if (typical > 1e5) {
        out.warn("returns_scale",
                 fmt::format("the value loss's median is {:.3g}: returns of this scale make "
                             "the critic's gradients swamp the policy's. Set normalize_reward: "
                             "true, or scale the reward down (reward_scale).",
                             typical),
                 value_loss_.steps.front());
      }
    }
    // A critic is only suspect in a run that failed. Once a policy earns the
    // same return every episode, the returns' variance is near zero and the
    // explained variance says nothing (PPO on CartPole at 500 shows -1), and
    // a value loss grows with the returns' scale as they climb.
    if (!outcome.ended_at_budget || value_loss_.values.size() < 10) return;
    const double early = median(value_loss_.slice(0.0, 0.25));
    const double late = median(value_loss_.slice(0.75, 1.0));
    if (explained_.values.size() >= 10) {
      const double explained = median(explained_.slice(0.5, 1.0));
      const std::int64_t from = explained_.steps[explained_.values.size() / 2];
      // A critic that learns nothing predicts about the returns' mean: an
      // explained variance near 0, and a loss that does not come down.
      if (explained < 0.05 && late >= 0.5 * early) {
        out.warn("critic_not_learning",
                 fmt::format("the value function explained almost none of the returns' variance "
                             "over the last half of the run (median explained variance {:.2f}, "
                             "from step {}), and its loss did not come down ({:.3g} in the first "
                             "quarter, {:.3g} in the last): the critic is not learning, so the "
                             "advantages are noise. Check vf_coef, the reward's scale "
                             "(normalize_reward) and learning_rate.",
                             explained, from, early, late),
                 from);
      }
    }
    if (early > 0 && late > 1000 * early) {
      const std::size_t at = value_loss_.values.size() * 3 / 4;
      out.warn("critic_not_learning",
               fmt::format("the value loss grew from {:.3g} to {:.3g} (median of the first "
                           "and the last quarter of the run, from step {}): the critic is "
                           "diverging. Lower learning_rate or vf_coef, or normalise the "
                           "reward (normalize_reward).",
                           early, late, value_loss_.steps[at]),
               value_loss_.steps[at]);
    }
  }

 private:
  ColumnHistory explained_, value_loss_;
};

class GradientsAlwaysClipped : public DiagnosticRule {
 public:
  explicit GradientsAlwaysClipped(double max_grad_norm) : max_grad_norm_(max_grad_norm) {}
  void observe(const RunSample& sample, Diagnostics&) override {
    clipped_.add(sample, "grad_clipped");
    norms_.add(sample, "grad_norm");
  }
  void conclude(const RunOutcome& outcome, Diagnostics& out) override {
    // The shipped configs clip nearly every step too (PPO and A2C at 0.5
    // see norms of 5-30, REINFORCE on LunarLander about 110), which Adam's
    // per-parameter scaling makes harmless; a clip a thousand times below
    // the norm, in a run that did not get there, is another matter (PPO on
    // CartPole with rewards times 1000 ends at 84 clipped, at 370 unclipped).
    if (!outcome.ended_at_budget || max_grad_norm_ <= 0 || clipped_.values.size() < 10) return;
    const auto always = static_cast<std::size_t>(std::count_if(
        clipped_.values.begin(), clipped_.values.end(), [](double f) { return f >= 0.99; }));
    const double typical = median(norms_.values);
    if (10 * always < 9 * clipped_.values.size() || !(typical > 1000 * max_grad_norm_)) return;
    out.warn("gradients_always_clipped",
             fmt::format("the gradient's norm was above max_grad_norm ({:.3g}) at every optimizer "
                         "step of {} of {} updates, with a median of {:.3g}, {:.0f} times the "
                         "clip: the clip sets the size of every step, and as the actor's and the "
                         "critic's gradients are clipped together, the larger (usually the "
                         "critic's, on returns of a large scale) leaves the other next to "
                         "nothing. Scale the reward down (normalize_reward: true, or "
                         "reward_scale), or raise max_grad_norm to the gradients' scale.",
                         max_grad_norm_, always, clipped_.values.size(), typical,
                         typical / max_grad_norm_),
             clipped_.steps.front());
  }

 private:
  double max_grad_norm_;
  ColumnHistory clipped_, norms_;
};

// --- value-based ----------------------------------------------------------------

class QOverestimation : public DiagnosticRule {
 public:
  void observe(const RunSample& sample, Diagnostics& out) override {
    const double q = sample.get("mean_q"), best = sample.best_return;
    // A positive best return bounds the Q-values of rewards that are
    // positive; only then is "twice the best" a clear overestimate.
    const bool over = std::isfinite(q) && std::isfinite(best) && best > 0 && q > 2 * best;
    running_ = over ? running_ + 1 : 0;
    if (running_ >= 3) {
      out.warn("q_overestimation",
               fmt::format("the mean Q-value is {:.1f} at step {}, {:.1f} times the best return "
                           "any training episode has earned ({:.1f}): the Q-values overestimate, "
                           "bootstrapping on their own errors. Use double_dqn: true, a longer "
                           "target_update_interval, or a lower learning_rate.",
                           q, sample.env_steps(), q / best, best),
               sample.env_steps());
    }
    // Against the returns training earns: a Q-value is a discounted return,
    // so far above what the episodes average, at the end of a run whose
    // behaviour is nearly its greedy policy, it is overestimated.
    const double mean = sample.get("mean_return_100");
    const bool above_mean = std::isfinite(q) && std::isfinite(mean) && std::isfinite(best) &&
                            best > 0 && q > 2 * std::max(1.0, mean);
    if (above_mean && above_mean_rows_++ == 0) above_mean_since_ = sample.env_steps();
    if (!above_mean) above_mean_rows_ = 0;
    last_q_ = q, last_mean_ = mean;
  }
  void conclude(const RunOutcome&, Diagnostics& out) override {
    if (above_mean_rows_ < 3) return;
    out.warn(
        "q_overestimation",
        fmt::format("the mean Q-value ends at {:.1f}, {:.1f} times the {:.1f} the training "
                    "episodes average, and has been over twice their average since step "
                    "{}: the Q-values promise returns the agent never earns. Lower "
                    "learning_rate, use double_dqn: true, or a longer "
                    "target_update_interval.",
                    last_q_, last_q_ / std::max(1.0, last_mean_), last_mean_, above_mean_since_),
        above_mean_since_);
  }

 private:
  int running_ = 0;
  int above_mean_rows_ = 0;
  std::int64_t above_mean_since_ = 0;
  double last_q_ = 0, last_mean_ = 0;
};

class LossGrowing : public DiagnosticRule {
 public:
  void observe(const RunSample& sample, Diagnostics&) override {
    const double loss = sample.get("loss");
    if (std::isfinite(loss) && loss > 0) loss_.add(sample, "loss");
  }
  void conclude(const RunOutcome&, Diagnostics& out) override {
    if (loss_.values.size() < 8) return;
    // Against the first updates' loss: a healthy run's loss may grow as its
    // Q-values climb to the returns' scale (DQN on CartPole: up to 20 times,
    // measured), a diverging one's grows by orders of magnitude.
    const double first = *std::min_element(loss_.values.begin(), loss_.values.begin() + 3);
    const double last = median(loss_.slice(0.75, 1.0));
    if (first > 0 && last > 1000 * first) {
      const std::size_t at = loss_.values.size() * 3 / 4;
      out.warn("loss_growing",
               fmt::format("the TD loss grew from {:.3g} (its first updates) to {:.3g} (median "
                           "of the last quarter of the run, from step {}): the Q-values are not "
                           "settling. Lower learning_rate, or raise target_update_interval.",
                           first, last, loss_.steps[at]),
               loss_.steps[at]);
    }
  }

 private:
  ColumnHistory loss_;
};

class ExplorationEndedEarly : public DiagnosticRule {
 public:
  explicit ExplorationEndedEarly(double floor) : floor_(floor) {}
  void observe(const RunSample& sample, Diagnostics& out) override {
    const double epsilon = sample.get("epsilon"), mean = sample.get("mean_return_100");
    start_.see(mean);
    if (!std::isfinite(epsilon)) return;
    last_epsilon_ = epsilon;
    if (looked_ || epsilon > floor_ + 1e-9) return;
    looked_ = true;  // the first row at the floor decides
    if (start_.unmoved(mean)) {
      out.warn("exploration_ended_early",
               fmt::format("epsilon reached its floor ({:.3g}) at step {} while the training "
                           "mean ({:.1f}) had not moved from {:.1f}: the agent stopped exploring "
                           "before it found anything worth exploiting. Lengthen the epsilon "
                           "schedule (epsilon.duration, or a slower epsilon.decay) or raise "
                           "epsilon.end.",
                           epsilon, sample.env_steps(), mean, start_.first),
               sample.env_steps());
    }
  }
  void conclude(const RunOutcome& outcome, Diagnostics& out) override {
    const double eval = outcome.eval_mean_return, train = outcome.train_recent_mean;
    // Only at the budget's end: a run stopped early (solved) ends mid-schedule.
    if (outcome.ended_at_budget && std::isfinite(last_epsilon_) && last_epsilon_ > 0.1 &&
        eval > train + 0.5 * std::max(1.0, std::abs(eval))) {
      out.warn("exploration_left_high",
               fmt::format("the greedy evaluation averages {:.1f}, far above the {:.1f} of the "
                           "last training episodes, and epsilon ends at {:.2f}: training "
                           "still acts at random too often to show what the agent knows. "
                           "Lower epsilon.end, or reach it sooner.",
                           eval, train, last_epsilon_),
               outcome.env_steps);
    }
  }

 private:
  double floor_;
  bool looked_ = false;
  double last_epsilon_ = std::numeric_limits<double>::quiet_NaN();
  StartingMean start_;
};

/// Settings that undo what replay and the target network are for.
class ValueBasedSettingsRule : public DiagnosticRule {
 public:
  explicit ValueBasedSettingsRule(ValueBasedSettings settings) : s_(settings) {}
  void conclude(const RunOutcome&, Diagnostics& out) override {
    if (s_.episode_limit > 0 && s_.buffer_size < 5 * s_.episode_limit) {
      out.warn("replay_too_small",
               fmt::format("buffer_size {} holds fewer transitions than five episodes of up to "
                           "{} steps: minibatches come from the last few episodes, correlated, "
                           "and older experience is forgotten. Raise buffer_size (to {} or "
                           "more).",
                           s_.buffer_size, s_.episode_limit, 20 * s_.episode_limit));
    }
    if (s_.learning_starts < s_.batch_size) {
      out.warn("learning_starts_too_early",
               fmt::format("learning_starts {} is below batch_size {}: the first updates "
                           "sample the same few transitions over and over. Raise "
                           "learning_starts (to 10 batches or more).",
                           s_.learning_starts, s_.batch_size));
    }
    if (s_.tau >= 1 && s_.target_update_interval <= s_.train_freq) {
      out.warn("target_every_update",
               fmt::format("target_update_interval {} copies the target network at every "
                           "update (train_freq {}), so the target is the online network and the "
                           "targets move with each step. Raise target_update_interval (hundreds "
                           "of steps) or use a soft update (tau 0.005).",
                           s_.target_update_interval, s_.train_freq));
    }
  }

 private:
  ValueBasedSettings s_;
};

// --- actor-critic (SAC, TD3) --------------------------------------------------------

class TemperatureRule : public DiagnosticRule {
 public:
  void observe(const RunSample& sample, Diagnostics& out) override {
    const double alpha = sample.get("ent_coef"), mean = sample.get("mean_return_100");
    start_.see(mean);
    if (!std::isfinite(alpha)) return;
    if (alpha < 1e-4 && start_.unmoved(mean)) {
      out.warn("temperature_collapsed",
               fmt::format("the entropy temperature alpha fell to {:.3g} at step {} while the "
                           "training mean ({:.1f}) had not moved from {:.1f}: the entropy "
                           "bonus is gone and the policy stops exploring before it learned. "
                           "Raise target_entropy_per_dim (toward 0), or fix ent_coef with "
                           "learn_ent_coef: false.",
                           alpha, sample.env_steps(), mean, start_.first),
               sample.env_steps());
    }
    if (alpha > 100) {
      out.warn("temperature_exploded",
               fmt::format("the entropy temperature alpha rose to {:.3g} at step {}: the entropy "
                           "bonus outweighs every reward, and the policy learns only to be "
                           "random. Lower target_entropy_per_dim (the default -1 gives -|A|), "
                           "or lower learning_rate.",
                           alpha, sample.env_steps()),
               sample.env_steps());
    }
  }

 private:
  StartingMean start_;
};

class CriticDiverging : public DiagnosticRule {
 public:
  void observe(const RunSample& sample, Diagnostics& out) override {
    const double q = sample.get("mean_q"), mean = sample.get("mean_return_100");
    if (std::isfinite(sample.best_return))
      largest_ = std::max(largest_, std::abs(sample.best_return));
    if (std::isfinite(mean)) largest_ = std::max(largest_, std::abs(mean));
    // A Q-value is a discounted return: ten times the largest return seen
    // (and at least 100) is beyond what any policy here earns.
    const double bound = 10 * std::max(10.0, largest_);
    running_ = std::isfinite(q) && std::abs(q) > bound ? running_ + 1 : 0;
    if (running_ >= 3) {
      out.warn("critic_diverging",
               fmt::format("the critics' mean Q-value is {:.3g} at step {}, over ten times the "
                           "largest return seen ({:.1f}): the critics are diverging, "
                           "bootstrapping on their own errors. Lower learning_rate or tau, or "
                           "scale the reward down.",
                           q, sample.env_steps(), largest_),
               sample.env_steps());
    }
  }

 private:
  double largest_ = 0;
  int running_ = 0;
};

class ActionsSaturated : public DiagnosticRule {
 public:
  void observe(const RunSample& sample, Diagnostics&) override {
    saturation_.add(sample, "saturation");
  }
  void conclude(const RunOutcome& outcome, Diagnostics& out) override {
    // Only of a run that failed: a solved Pendulum swings at full torque too.
    if (!outcome.ended_at_budget || saturation_.values.size() < 10) return;
    const double late = median(saturation_.slice(0.5, 1.0));
    if (late <= 0.9) return;
    const std::int64_t from = saturation_.steps[saturation_.values.size() / 2];
    out.warn("actions_saturated",
             fmt::format("over the last half of the run (from step {}) {:.0f} % of the "
                         "actor's action components sat at the Box's bounds: the tanh is "
                         "saturated, its gradient vanishes, and the policy acts bang-bang. "
                         "Lower learning_rate, or check that the rewards do not simply pay "
                         "for the largest action (scale the reward down).",
                         from, 100 * late),
             from);
  }

 private:
  ColumnHistory saturation_;
};

// --- every run --------------------------------------------------------------------

class AgainstTarget : public DiagnosticRule {
 public:
  AgainstTarget(double target, const std::vector<double>* returns,
                const std::vector<double>* end_steps)
      : target_(target), returns_(returns), end_steps_(end_steps) {}

  void conclude(const RunOutcome& outcome, Diagnostics& out) override {
    if (!std::isfinite(target_) || returns_->empty()) return;
    const double margin = 0.1 * std::max(1.0, std::abs(target_));
    // What the run got to: its last training episodes, or the policy it
    // ships (a greedy policy often does better than its exploring self).
    const double reached = std::max(outcome.train_recent_mean, outcome.eval_mean_return);
    if (reached >= target_ - margin) return;
    const std::int64_t stretch_start = outcome.env_steps - outcome.env_steps * 3 / 10;
    std::vector<double> stretch;
    for (std::size_t i = 0; i < returns_->size(); ++i) {
      if ((*end_steps_)[i] >= static_cast<double>(stretch_start)) stretch.push_back((*returns_)[i]);
    }
    if (outcome.ended_at_budget && stretch.size() >= 20) {
      const std::size_t half = stretch.size() / 2;
      const auto [m1, v1] = mean_var(stretch, 0, half);
      const auto [m2, v2] = mean_var(stretch, half, stretch.size());
      const double error = std::sqrt(v1 / static_cast<double>(half) +
                                     v2 / static_cast<double>(stretch.size() - half));
      // Flat: a change within two standard errors (noise), or one below 2 %
      // of the target's size (at that pace the budget would have to grow many
      // times over).
      if (std::abs(m2 - m1) <= std::max(2 * error, 0.02 * std::abs(target_))) {
        out.warn("no_progress",
                 fmt::format("the training return was flat over the last 30 % of the run (from "
                             "step {}: {:.1f}, then {:.1f}, a change within the noise or under 2 % "
                             "of the target) and "
                             "below the target {:.1f}: more of the same will not get there. "
                             "Change the settings first (see the other warnings), not "
                             "total_steps.",
                             stretch_start, m1, m2, target_),
                 stretch_start);
      }
    }
    if (outcome.ended_at_budget) {
      std::vector<std::string> others;
      bool flat = false;
      for (const Warning& w : out.warnings()) {
        if (w.code == "no_progress") {
          flat = true;
        } else {
          others.push_back(w.code);
        }
      }
      std::string advice;
      if (!others.empty()) {
        advice =
            fmt::format("Start with what the warnings above say ({}).", fmt::join(others, ", "));
      } else if (flat) {
        advice =
            "Nothing else looks broken, but the returns had stopped moving (no_progress): "
            "change learning_rate first, then the network (hidden), before total_steps.";
      } else {
        advice =
            "Nothing above looks broken and the returns were still moving: try a longer "
            "run (total_steps) first, then learning_rate.";
      }
      out.warn("budget_far_from_target",
               fmt::format("the run used its whole budget ({} env steps) and its last training "
                           "episodes average {:.1f} (its policy {:.1f}), far from the target "
                           "{:.1f}. {}",
                           outcome.env_steps, outcome.train_recent_mean, outcome.eval_mean_return,
                           target_, advice),
               outcome.env_steps);
    }
  }

 private:
  static std::pair<double, double> mean_var(const std::vector<double>& v, std::size_t from,
                                            std::size_t to) {
    double sum = 0, squares = 0;
    for (std::size_t i = from; i < to; ++i) sum += v[i], squares += v[i] * v[i];
    const double n = static_cast<double>(to - from), mean = sum / n;
    return {mean, n > 1 ? std::max(0.0, (squares - n * mean * mean) / (n - 1)) : 0.0};
  }

  double target_;
  const std::vector<double>* returns_;
  const std::vector<double>* end_steps_;
};

}  // namespace

DiagnosticRules policy_gradient_rules(const PolicyGradientSettings& settings) {
  DiagnosticRules rules;
  rules.push_back(std::make_unique<EntropyCollapsed>());
  rules.push_back(std::make_unique<StepsTooBig>());
  rules.push_back(std::make_unique<CriticNotLearning>());
  rules.push_back(std::make_unique<GradientsAlwaysClipped>(settings.max_grad_norm));
  return rules;
}

DiagnosticRules value_based_rules(const ValueBasedSettings& settings) {
  DiagnosticRules rules;
  rules.push_back(std::make_unique<QOverestimation>());
  rules.push_back(std::make_unique<LossGrowing>());
  if (settings.epsilon_explores) {
    rules.push_back(std::make_unique<ExplorationEndedEarly>(settings.epsilon_floor));
  }
  rules.push_back(std::make_unique<ValueBasedSettingsRule>(settings));
  return rules;
}

DiagnosticRules actor_critic_rules() {
  DiagnosticRules rules;
  rules.push_back(std::make_unique<TemperatureRule>());
  rules.push_back(std::make_unique<CriticDiverging>());
  rules.push_back(std::make_unique<ActionsSaturated>());
  return rules;
}

DiagnosticRules run_rules(double target, const std::vector<double>* returns,
                          const std::vector<double>* end_steps) {
  DiagnosticRules rules;
  rules.push_back(std::make_unique<AgainstTarget>(target, returns, end_steps));
  return rules;
}

}  // namespace rl
