#include "apps/frozen_lake/diagnose.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace rl::app {

void TrainingWatch::after_episode(int episode, const TabularAgent& agent,
                                  const EpisodeRecord& record) {
  if (!first_reward_episode_ && record.episode_return != 0.0) first_reward_episode_ = episode;
  const auto& eps = config_.epsilon;
  const bool decreasing = eps.start > eps.end && eps.kind != "constant";
  if (!floor_episode_ && decreasing && agent.epsilon() <= eps.end + 1e-12) {
    floor_episode_ = episode;
    floor_steps_ = agent.steps_done();
  }
}

void TrainingWatch::diagnose(Diagnostics& d, bool eval_only, double eval_success,
                             double train_success_100, double optimal_success,
                             const std::vector<double>& interval_td_errors,
                             const TabularAgent& agent) const {
  const bool never_rewarded = !first_reward_episode_;
  if (!eval_only && floor_episode_ &&
      (never_rewarded || *first_reward_episode_ > *floor_episode_)) {
    std::string message = fmt::format(
        "exploration reached its floor (epsilon {}) during episode {} (by step {}), before any "
        "non-zero reward was seen ({}). From then on the agent acts greedily {:.0f}% of the time "
        "on Q-values that are still all zero",
        config_.epsilon.end, *floor_episode_ + 1, floor_steps_,
        never_rewarded ? "no reward in the whole run"
                       : fmt::format("first reward in episode {}", *first_reward_episode_ + 1),
        100 * (1 - config_.epsilon.end));
    if (config_.tie_break == "first") {
      message +=
          ", and with tie_break=first the greedy action of an all-zero row is always "
          "action 0 (Left on FrozenLake), so it walks into the wall";
    }
    message +=
        ". Try epsilon.unit=episode (decay per episode, not per step), a slower "
        "epsilon.decay, or tie_break=random.";
    d.warn("exploration_floor_before_reward", message);
  }
  if (!eval_only && (agent.q_table().array() == config_.initial_q).all()) {
    d.warn("q_table_unchanged",
           "the Q-table never changed from its initial values: the agent learned nothing. With "
           "rewards only at the goal, it must reach the goal at least once while exploring.");
  } else if (interval_td_errors.size() >= 4) {
    // Stalled: the last quarter of the run moved no Q-value, yet the policy is short of optimal.
    const std::size_t tail = interval_td_errors.size() / 4;
    const bool still = std::all_of(interval_td_errors.end() - static_cast<long>(tail),
                                   interval_td_errors.end(), [](double e) { return e < 1e-12; });
    if (still && eval_success < optimal_success - 0.02) {
      d.warn("q_values_stalled",
             fmt::format("Q-values stopped changing over the last quarter of training while the "
                         "greedy policy succeeds {:.3f}, below the {:.3f} possible: learning has "
                         "stalled and more episodes alone will not help; more exploration will.",
                         eval_success, optimal_success));
    }
  }
  if (!eval_only && eval_success < train_success_100 - 0.15) {
    d.warn("evaluation_below_training",
           fmt::format("greedy evaluation succeeds {:.3f}, far below the {:.3f} of the last 100 "
                       "training episodes: the greedy policy is not what training found. Check "
                       "the tie rule (tie_break) and whether exploration was still high.",
                       eval_success, train_success_100));
  }
  if (eval_success < optimal_success - 0.05) {
    d.warn("below_optimum",
           fmt::format("greedy success {:.3f} is more than 0.05 below the value-iteration policy's "
                       "{:.3f}. Try more episodes, gamma closer to 1, a decaying alpha, or slower "
                       "epsilon decay.",
                       eval_success, optimal_success));
  }
}

}  // namespace rl::app
