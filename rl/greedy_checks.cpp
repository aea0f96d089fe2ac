#include "rl/greedy_checks.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <numeric>
#include <stdexcept>

#include "rl/config.hpp"
#include "rl/random.hpp"

namespace rl {

void GreedyCheckConfig::bind(Config& config, const std::string& prefix) {
  config.bind(prefix + "episodes", &episodes,
              "greedy episodes per check during training (0 = no checks)");
  config.bind(prefix + "solved_return", &solved_return,
              "a check passes, and training stops, when its episodes reach this");
  config.bind(prefix + "min_gap", &min_gap, "env steps from one check to the next, at least");
  config.bind(prefix + "trigger_window", &trigger_window,
              "training episodes whose mean must reach solved_return - trigger_margin to "
              "trigger a check");
  config.bind(prefix + "trigger_margin", &trigger_margin,
              "how far below solved_return training returns still trigger a check");
  config.bind_choice(prefix + "criterion", &criterion, {"every", "mean"},
                     "every episode, or their mean, must reach solved_return");
  config.bind(prefix + "every", &every,
              "a check every this many episodes or env steps (the run's unit), in place of "
              "the trigger (0 = off)");
  config.bind_choice(prefix + "rank", &rank, {"return", "goal"},
                     "the best check: highest mean return, or most episodes that reached the "
                     "goal (terminated), then return");
  config.bind(prefix + "stop_when_solved", &stop_when_solved,
              "stop training at the first check that passes");
}

void GreedyCheckConfig::validate() const {
  if (episodes < 0) throw std::invalid_argument("check.episodes must be >= 0");
  if (min_gap < 0) throw std::invalid_argument("check.min_gap must be >= 0");
  if (trigger_window < 1) throw std::invalid_argument("check.trigger_window must be >= 1");
  if (!(trigger_margin >= 0)) throw std::invalid_argument("check.trigger_margin must be >= 0");
  if (criterion != "every" && criterion != "mean") {
    throw std::invalid_argument("check.criterion must be every or mean");
  }
  if (every < 0) throw std::invalid_argument("check.every must be >= 0");
  if (rank != "return" && rank != "goal") {
    throw std::invalid_argument("check.rank must be return or goal");
  }
}

bool GreedyChecks::due(double training_return, std::int64_t env_steps) const {
  if (!enabled() || config_.every > 0 || stops_training() ||
      training_return < config_.solved_return - config_.trigger_margin) {
    return false;
  }
  return last_step_ < 0 || env_steps - last_step_ >= config_.min_gap;
}

std::uint64_t GreedyChecks::next_seed(std::uint64_t run_seed) const {
  return derive_seed(run_seed, "greedy_check") +
         static_cast<std::uint64_t>(count_) * static_cast<std::uint64_t>(config_.episodes);
}

bool GreedyChecks::record(const Evaluation& check, std::int64_t env_steps, double train_seconds) {
  if (check.returns.empty()) throw std::invalid_argument("GreedyChecks: a check without episodes");
  const double mean = std::accumulate(check.returns.begin(), check.returns.end(), 0.0) /
                      static_cast<double>(check.returns.size());
  const double worst = *std::min_element(check.returns.begin(), check.returns.end());
  ++count_;
  last_step_ = env_steps;
  if (!solved_ && (config_.criterion == "mean" ? mean : worst) >= config_.solved_return) {
    solved_ = true;
    solved_step_ = env_steps;
    solved_seconds_ = train_seconds;
  }
  const double goal_share =
      static_cast<double>(std::count(check.terminated.begin(), check.terminated.end(), 1)) /
      static_cast<double>(std::max<std::size_t>(check.terminated.size(), 1));
  bool best = best_step_ < 0;
  if (!best && config_.rank == "goal" && goal_share != best_goal_share_) {
    best = goal_share > best_goal_share_;
  } else if (!best) {
    best = mean >= best_mean_;
  }
  if (best) {
    best_mean_ = mean;
    best_goal_share_ = goal_share;
    best_step_ = env_steps;
  }
  return best;
}

nlohmann::json GreedyChecks::to_json() const {
  return {{"count", count_},
          {"last_step", last_step_},
          {"best_mean", best_mean_},
          {"best_goal_share", best_goal_share_},
          {"best_step", best_step_},
          {"solved", solved_},
          {"solved_step", solved_step_},
          {"solved_seconds", solved_seconds_}};
}

void GreedyChecks::load_json(const nlohmann::json& state) {
  count_ = state.at("count").get<int>();
  last_step_ = state.at("last_step").get<std::int64_t>();
  best_mean_ = state.at("best_mean").get<double>();
  best_goal_share_ = state.value("best_goal_share", 0.0);  // absent before check.rank
  best_step_ = state.at("best_step").get<std::int64_t>();
  solved_ = state.at("solved").get<bool>();
  solved_step_ = state.at("solved_step").get<std::int64_t>();
  solved_seconds_ = state.value("solved_seconds", -1.0);  // absent in older checkpoints
}

}  // namespace rl
