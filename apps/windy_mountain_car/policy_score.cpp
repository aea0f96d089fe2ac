#include "apps/windy_mountain_car/policy_score.hpp"

#include <fmt/format.h>

#include <cmath>

#include "envs/classic_control/mountain_car.hpp"
#include "rl/random.hpp"

namespace rl::app {

double PolicyScore::success_error() const {
  return episodes > 0 ? std::sqrt(success_rate * (1 - success_rate) / episodes) : 0.0;
}

nlohmann::json PolicyScore::to_json() const {
  return {{"policy", policy},
          {"episodes", episodes},
          {"success_rate", success_rate},
          {"mean_steps_to_goal", mean_steps_to_goal},
          {"mean_return", mean_return}};
}

PolicyScore score_policy(const std::string& policy, const Evaluation& evaluation) {
  PolicyScore score;
  score.policy = policy;
  score.episodes = static_cast<int>(evaluation.returns.size());
  int successes = 0;
  double steps = 0, total = 0;
  for (std::size_t e = 0; e < evaluation.returns.size(); ++e) {
    total += evaluation.returns[e];
    if (evaluation.terminated[e]) ++successes, steps += evaluation.lengths[e];
  }
  if (score.episodes > 0) {
    score.success_rate = static_cast<double>(successes) / score.episodes;
    score.mean_return = total / score.episodes;
  }
  score.mean_steps_to_goal = successes > 0 ? steps / successes : 0.0;
  return score;
}

namespace {

double two_errors(const PolicyScore& a, const PolicyScore& b) {
  return 2 * std::hypot(a.success_error(), b.success_error());
}

std::string describe(const PolicyScore& score) {
  if (score.success_rate == 0) return fmt::format("{} never reaches the goal", score.policy);
  return fmt::format("{} reaches the goal in {:.1f}% of episodes ({:.1f} steps on average)",
                     score.policy, 100 * score.success_rate, score.mean_steps_to_goal);
}

}  // namespace

bool at_least_as_good(const PolicyScore& learned, const PolicyScore& baseline) {
  return learned.success_rate >= baseline.success_rate - two_errors(learned, baseline);
}

std::string compare_in_words(const PolicyScore& learned, const PolicyScore& random,
                             const PolicyScore& heuristic) {
  const PolicyScore& best = heuristic.success_rate >= random.success_rate ? heuristic : random;
  std::string text = fmt::format("Over {} episodes each: {}; {}; {}.", learned.episodes,
                                 describe(random), describe(heuristic), describe(learned));
  const bool driver_irrelevant =
      std::abs(random.success_rate - heuristic.success_rate) <= two_errors(random, heuristic) &&
      random.success_rate > 0.5;
  if (driver_irrelevant) {
    text +=
        " Random actions do as well as pushing in the direction of motion: the wind, not the "
        "driver, moves the car, and no policy can matter much here.";
  } else if (heuristic.success_rate > random.success_rate) {
    text += " The driver matters: the heuristic clearly beats random actions.";
  }
  if (at_least_as_good(learned, best)) {
    const bool faster =
        learned.mean_steps_to_goal > 0 && learned.mean_steps_to_goal < best.mean_steps_to_goal;
    text += fmt::format(" The learned policy is at least as good as the best baseline ({}){}.",
                        best.policy, faster ? " and reaches the goal in fewer steps" : "");
  } else {
    text += fmt::format(
        " The learned policy falls short of the best baseline ({}, {:.1f}% vs "
        "{:.1f}%).",
        best.policy, 100 * learned.success_rate, 100 * best.success_rate);
  }
  return text;
}

Scores score_with_baselines(const Evaluation& learned, Env<Eigen::VectorXf, int>& env,
                            std::uint64_t eval_seed, std::uint64_t run_seed) {
  const int episodes = static_cast<int>(learned.returns.size());
  Rng random_actions(derive_seed(run_seed, "random_policy"));
  const int actions = std::get<Discrete>(env.action_space()).n;
  auto play = [&](const char* name, const std::function<int(const Eigen::VectorXf&)>& act) {
    return score_policy(name, evaluate<Eigen::VectorXf, int>(env, episodes, eval_seed, act));
  };
  return {
      score_policy("learned", learned),
      play("random", [&](const Eigen::VectorXf&) { return uniform_int(random_actions, actions); }),
      play("heuristic", [](const Eigen::VectorXf& obs) { return mountain_car_heuristic(obs); })};
}

void warn_against_baselines(Diagnostics& diagnostics, const Scores& scores) {
  if (scores.learned.success_rate == 0) {
    diagnostics.warn("never_reached_goal",
                     fmt::format("the learned policy never reached the goal in {} greedy "
                                 "episodes: train longer (episodes, or ppo.total_steps with "
                                 "algo=ppo), or check that the reward is not too sparse to learn "
                                 "from (reward=progress).",
                                 scores.learned.episodes));
  } else if (!at_least_as_good(scores.learned, scores.random) ||
             !at_least_as_good(scores.learned, scores.heuristic)) {
    diagnostics.warn(
        "below_baseline",
        fmt::format("the learned policy reaches the goal in {:.1f} % of episodes, "
                    "below a baseline by more than two standard errors ({}): train "
                    "longer, or try the other learner (algo).",
                    100 * scores.learned.success_rate,
                    compare_in_words(scores.learned, scores.random, scores.heuristic)));
  }
}

}  // namespace rl::app
