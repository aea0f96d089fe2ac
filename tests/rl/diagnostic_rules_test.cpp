// The diagnostic rules on made-up progress rows: each fires on the failure it
// names, with the step and the key to change, and stays quiet on a run that
// learns.
#include "rl/diagnostic_rules.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

namespace rl {
namespace {

/// Progress rows of named columns, fed to a set of rules.
class Rows {
 public:
  explicit Rows(std::vector<std::string> columns) : columns_(std::move(columns)) {}
  void add(std::int64_t steps, const std::map<std::string, double>& values, double best = NAN) {
    std::vector<double> row;
    for (const auto& column : columns_) {
      row.push_back(column == "env_steps" ? static_cast<double>(steps) : values.at(column));
    }
    rows_.push_back(row);
    best_.push_back(best);
  }
  Diagnostics run(DiagnosticRules rules, const RunOutcome& outcome = {}) const {
    Diagnostics out;
    for (std::size_t i = 0; i < rows_.size(); ++i) {
      const RunSample sample{&columns_, &rows_[i], best_[i]};
      for (auto& rule : rules) rule->observe(sample, out);
    }
    for (auto& rule : rules) rule->conclude(outcome, out);
    return out;
  }

 private:
  std::vector<std::string> columns_;
  std::vector<std::vector<double>> rows_;
  std::vector<double> best_;
};

const Warning* find(const Diagnostics& d, const std::string& code) {
  for (const auto& w : d.warnings()) {
    if (w.code == code) return &w;
  }
  return nullptr;
}
// A pointer into a temporary would dangle: name the Diagnostics first.
const Warning* find(Diagnostics&& d, const std::string& code) = delete;

bool warned(const Diagnostics& d, const std::string& code) { return find(d, code) != nullptr; }

const std::vector<std::string> kPolicyGradient{
    "env_steps",  "mean_return_100",    "entropy",   "approx_kl",   "clip_fraction",
    "value_loss", "explained_variance", "grad_norm", "grad_clipped"};

/// A run that used its whole budget short of its goal.
RunOutcome failed_run() {
  RunOutcome outcome;
  outcome.ended_at_budget = true;
  return outcome;
}

TEST(DiagnosticRules_Unit, EntropyThatCollapsesBeforeReturnsMoveIsNamed) {
  Rows rows(kPolicyGradient);
  for (int k = 0; k < 20; ++k) {
    rows.add(1000 * (k + 1), {{"mean_return_100", 20.0 - 0.2 * k},
                              {"entropy", 0.69 * std::pow(0.6, k)},
                              {"approx_kl", 0.01},
                              {"clip_fraction", 0.1},
                              {"value_loss", 10},
                              {"explained_variance", 0.5},
                              {"grad_norm", 5},
                              {"grad_clipped", 1}});
  }
  const auto d = rows.run(policy_gradient_rules({0.5}));
  const Warning* w = find(d, "entropy_collapsed");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->step, 6000);  // 0.69 * 0.6^5 = 0.054, the first below 0.069
  EXPECT_NE(w->message.find("learning_rate"), std::string::npos);
  EXPECT_NE(w->message.find("ent_coef"), std::string::npos);
  EXPECT_EQ(d.warnings().size(), 1u) << d.warnings().back().code;
}

TEST(DiagnosticRules_Unit, AHealthyPolicyGradientRunRaisesNothing) {
  Rows rows(kPolicyGradient);
  for (int k = 0; k < 40; ++k) {
    // Entropy falls as returns climb; KL and clipping stay moderate. The
    // explained variance turns negative once every episode earns the same
    // (PPO on CartPole at 500): no sign of a broken critic.
    rows.add(1000 * (k + 1), {{"mean_return_100", 20.0 + 12 * k},
                              {"entropy", 0.69 * std::pow(0.93, k)},
                              {"approx_kl", 0.02},
                              {"clip_fraction", 0.25},
                              {"value_loss", 50.0 / (1 + k)},
                              {"explained_variance", k < 20 ? 0.5 : -0.97},
                              {"grad_norm", 20},
                              {"grad_clipped", 1}});
  }
  // Clipped at every step (as the shipped configs are), by a factor of 40.
  EXPECT_TRUE(rows.run(policy_gradient_rules({0.5})).warnings().empty());
  // Also when it ran to its budget: its critic's loss came down.
  const auto to_budget = rows.run(policy_gradient_rules({0.5}), failed_run());
  EXPECT_TRUE(to_budget.warnings().empty()) << to_budget.warnings().front().code;
}

TEST(DiagnosticRules_Unit, UpdatesThatMoveThePolicyTooFarAndACriticThatDoesNotLearn) {
  Rows rows(kPolicyGradient);
  for (int k = 0; k < 20; ++k) {
    rows.add(500 * (k + 1), {{"mean_return_100", 20.0 + k % 3},
                             {"entropy", 0.6},
                             {"approx_kl", k >= 4 ? 0.3 : 0.01},
                             {"clip_fraction", k >= 4 ? 0.6 : 0.1},
                             {"value_loss", 2e6},
                             {"explained_variance", -0.5},
                             {"grad_norm", 3e4},
                             {"grad_clipped", 1}});
  }
  const auto d = rows.run(policy_gradient_rules({0.5}), failed_run());
  const Warning* big = find(d, "steps_too_big");
  ASSERT_NE(big, nullptr);
  EXPECT_EQ(big->step, 2500);
  EXPECT_NE(big->message.find("n_epochs"), std::string::npos);
  const Warning* critic = find(d, "critic_not_learning");
  ASSERT_NE(critic, nullptr);
  EXPECT_NE(critic->message.find("vf_coef"), std::string::npos);
  const Warning* scale = find(d, "returns_scale");
  ASSERT_NE(scale, nullptr);
  EXPECT_NE(scale->message.find("normalize_reward"), std::string::npos);
  const Warning* clipped = find(d, "gradients_always_clipped");
  ASSERT_NE(clipped, nullptr);
  EXPECT_EQ(clipped->step, 500);
  EXPECT_NE(clipped->message.find("max_grad_norm"), std::string::npos);
  // A run that reached its goal is not told about its critic or its clip.
  const auto solved = rows.run(policy_gradient_rules({0.5}));
  EXPECT_EQ(find(solved, "critic_not_learning"), nullptr);
  EXPECT_EQ(find(solved, "gradients_always_clipped"), nullptr);
}

TEST(DiagnosticRules_Unit, ACriticThatPredictsOnlyTheMeanIsNamed) {
  Rows rows(kPolicyGradient);
  for (int k = 0; k < 20; ++k) {
    // Returns climb a little, but the value function never fits them: its
    // explained variance hovers at 0 and its loss stays where it began.
    rows.add(1000 * (k + 1), {{"mean_return_100", 20.0 + 2 * k},
                              {"entropy", 0.6},
                              {"approx_kl", 0.01},
                              {"clip_fraction", 0.1},
                              {"value_loss", 300.0 + 5 * (k % 3)},
                              {"explained_variance", k % 2 ? 0.01 : -0.02},
                              {"grad_norm", 1},
                              {"grad_clipped", 1}});
  }
  const auto d = rows.run(policy_gradient_rules({0.5}), failed_run());
  const Warning* critic = find(d, "critic_not_learning");
  ASSERT_NE(critic, nullptr);
  EXPECT_EQ(critic->step, 11000);
  EXPECT_NE(critic->message.find("vf_coef"), std::string::npos);
  EXPECT_EQ(d.warnings().size(), 1u) << d.warnings().back().code;
}

const std::vector<std::string> kValueBased{"env_steps", "mean_return_100", "epsilon", "loss",
                                           "mean_q"};

ValueBasedSettings sound_settings() {
  ValueBasedSettings s;
  s.epsilon_floor = 0.02;
  s.buffer_size = 50000;
  s.learning_starts = 1000;
  s.batch_size = 128;
  s.target_update_interval = 250;
  s.train_freq = 2;
  s.episode_limit = 500;
  return s;
}

TEST(DiagnosticRules_Unit, QValuesAboveEveryReturnAndAGrowingLossAreNamed) {
  Rows rows(kValueBased);
  for (int k = 0; k < 20; ++k) {
    rows.add(1000 * (k + 1),
             {{"mean_return_100", 20},
              {"epsilon", 0.5},
              {"loss", std::pow(3.0, k)},
              {"mean_q", 10.0 * (k + 1)}},
             /*best=*/30);
  }
  const auto d = rows.run(value_based_rules(sound_settings()));
  const Warning* over = find(d, "q_overestimation");
  ASSERT_NE(over, nullptr);
  EXPECT_EQ(over->step, 9000);  // Q 70, 80, 90 > 60: the third row running
  EXPECT_NE(over->message.find("double_dqn"), std::string::npos);
  ASSERT_NE(find(d, "loss_growing"), nullptr);
  EXPECT_EQ(find(d, "loss_growing")->step, 16000);

  // A healthy run's loss may grow twentyfold as its Q-values climb to the
  // returns' scale (DQN on CartPole, measured).
  Rows healthy(kValueBased);
  for (int k = 0; k < 20; ++k) {
    healthy.add(1000 * (k + 1),
                {{"mean_return_100", 20.0 + 20 * k},
                 {"epsilon", std::max(0.02, 1.0 - 0.1 * k)},
                 {"loss", 0.5 + 0.5 * k},
                 {"mean_q", 5.0 * (k + 1)}},
                /*best=*/20.0 + 25 * k);
  }
  const auto fine = healthy.run(value_based_rules(sound_settings()));
  EXPECT_TRUE(fine.warnings().empty()) << fine.warnings().front().code;
}

TEST(DiagnosticRules_Unit, ExplorationThatEndsBeforeReturnsMoveIsNamed) {
  Rows rows(kValueBased);
  for (int k = 0; k < 10; ++k) {
    rows.add(100 * (k + 1),
             {{"mean_return_100", 20},
              {"epsilon", std::max(0.02, 1.0 - 0.3 * k)},
              {"loss", 1},
              {"mean_q", 5}},
             30);
  }
  const auto d = rows.run(value_based_rules(sound_settings()));
  const Warning* w = find(d, "exploration_ended_early");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->step, 500);
  EXPECT_NE(w->message.find("epsilon.duration"), std::string::npos);
}

TEST(DiagnosticRules_Unit, TrainingThatStillExploresAtTheEndOfItsBudgetIsNamed) {
  Rows rows(kValueBased);
  for (int k = 0; k < 10; ++k) {
    rows.add(1000 * (k + 1),
             {{"mean_return_100", 20.0 + 10 * k},
              {"epsilon", std::max(0.6, 1.0 - 0.1 * k)},
              {"loss", 1},
              {"mean_q", 40}},
             120);
  }
  RunOutcome outcome{10000, /*eval_mean_return=*/300, /*train_recent_mean=*/110, true};
  const Diagnostics at_budget = rows.run(value_based_rules(sound_settings()), outcome);
  const Warning* w = find(at_budget, "exploration_left_high");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->step, 10000);
  EXPECT_NE(w->message.find("epsilon.end"), std::string::npos);
  // Stopped early (solved), a run ends mid-schedule by design.
  outcome.ended_at_budget = false;
  EXPECT_FALSE(
      warned(rows.run(value_based_rules(sound_settings()), outcome), "exploration_left_high"));
}

TEST(DiagnosticRules_Unit, SettingsThatUndoReplayAndTheTargetNetworkAreNamed) {
  ValueBasedSettings broken = sound_settings();
  broken.buffer_size = 100;
  broken.learning_starts = 10;
  broken.target_update_interval = 1;
  const auto d = Rows(kValueBased).run(value_based_rules(broken));
  ASSERT_NE(find(d, "replay_too_small"), nullptr);
  EXPECT_NE(find(d, "replay_too_small")->message.find("buffer_size"), std::string::npos);
  ASSERT_NE(find(d, "learning_starts_too_early"), nullptr);
  ASSERT_NE(find(d, "target_every_update"), nullptr);
  EXPECT_TRUE(Rows(kValueBased).run(value_based_rules(sound_settings())).warnings().empty());
}

const std::vector<std::string> kActorCritic{"env_steps", "mean_return_100", "ent_coef", "mean_q",
                                            "saturation"};

TEST(DiagnosticRules_Unit, ATemperatureThatCollapsesOrExplodesIsNamed) {
  Rows collapsing(kActorCritic);
  for (int k = 0; k < 10; ++k) {
    collapsing.add(1000 * (k + 1),
                   {{"mean_return_100", -1400.0 + k},
                    {"ent_coef", std::pow(0.2, k)},
                    {"mean_q", -50},
                    {"saturation", 0.3}},
                   -1200);
  }
  const auto d = collapsing.run(actor_critic_rules());
  const Warning* w = find(d, "temperature_collapsed");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->step, 7000);  // 0.2^6 = 6.4e-5, the first below 1e-4
  EXPECT_NE(w->message.find("target_entropy_per_dim"), std::string::npos);

  Rows exploding(kActorCritic);
  for (int k = 0; k < 10; ++k) {
    exploding.add(1000 * (k + 1),
                  {{"mean_return_100", -1400.0},
                   {"ent_coef", std::pow(2.0, 2 * k)},
                   {"mean_q", -50},
                   {"saturation", 0.3}},
                  -1200);
  }
  const Diagnostics exploded = exploding.run(actor_critic_rules());
  const Warning* up = find(exploded, "temperature_exploded");
  ASSERT_NE(up, nullptr);
  EXPECT_EQ(up->step, 5000);  // 2^8 = 256
}

TEST(DiagnosticRules_Unit, DivergingCriticsAndSaturatedActionsAreNamed) {
  Rows rows(kActorCritic);
  for (int k = 0; k < 20; ++k) {
    rows.add(1000 * (k + 1),
             {{"mean_return_100", -1200.0},
              {"ent_coef", 0.1},
              {"mean_q", -100.0 * std::pow(2.0, k)},
              {"saturation", k < 10 ? 0.5 : 0.97}},
             -900);
  }
  const auto d = rows.run(actor_critic_rules(), failed_run());
  const Warning* diverging = find(d, "critic_diverging");
  ASSERT_NE(diverging, nullptr);
  // |Q| above 12,000 from k = 7 (12,800): the third such row is k = 9.
  EXPECT_EQ(diverging->step, 10000);
  const Warning* saturated = find(d, "actions_saturated");
  ASSERT_NE(saturated, nullptr);
  EXPECT_EQ(saturated->step, 11000);
  // A run that reached its goal is not told about saturated actions: a
  // solved Pendulum swings at full torque.
  EXPECT_FALSE(warned(rows.run(actor_critic_rules()), "actions_saturated"));
}

TEST(DiagnosticRules_Unit, AHealthySacRunRaisesNothing) {
  Rows rows(kActorCritic);
  for (int k = 0; k < 20; ++k) {
    // Pendulum-v1 as SAC solves it (seed 0, measured): alpha 0.4 -> 0.1,
    // Q-values of a few hundred below zero, often at full torque.
    rows.add(500 * (k + 1),
             {{"mean_return_100", -1400.0 + 60 * k},
              {"ent_coef", 0.4 * std::pow(0.93, k)},
              {"mean_q", -300.0 + 10 * k},
              {"saturation", 0.6}},
             -1000.0 + 40 * k);
  }
  EXPECT_TRUE(rows.run(actor_critic_rules(), failed_run()).warnings().empty());
}

TEST(DiagnosticRules_Unit, AFlatRunFarFromItsTargetSaysWhatToChangeFirst) {
  std::vector<double> returns, end_steps;
  for (int e = 0; e < 200; ++e) {
    returns.push_back(20 + (e % 7));  // flat, with noise
    end_steps.push_back(100.0 * (e + 1));
  }
  Diagnostics d;
  d.warn("entropy_collapsed", "an earlier warning", 500);
  auto rules = run_rules(475, &returns, &end_steps);
  for (auto& rule : rules) rule->conclude({20000, 24, 23, true}, d);
  const Warning* flat = find(d, "no_progress");
  ASSERT_NE(flat, nullptr);
  EXPECT_EQ(flat->step, 14000);
  const Warning* far = find(d, "budget_far_from_target");
  ASSERT_NE(far, nullptr);
  EXPECT_NE(far->message.find("entropy_collapsed"), std::string::npos);

  // Flat with nothing else wrong: change the settings, not the budget.
  Diagnostics alone;
  auto again = run_rules(475, &returns, &end_steps);
  for (auto& rule : again) rule->conclude({20000, 24, 23, true}, alone);
  ASSERT_NE(find(alone, "budget_far_from_target"), nullptr);
  EXPECT_NE(find(alone, "budget_far_from_target")->message.find("change learning_rate first"),
            std::string::npos);

  // A run that climbs to its target says neither.
  for (int e = 0; e < 200; ++e) returns[static_cast<std::size_t>(e)] = 2.5 * e;
  Diagnostics climbing;
  auto fresh = run_rules(475, &returns, &end_steps);
  for (auto& rule : fresh) rule->conclude({20000, 500, 490, true}, climbing);
  EXPECT_TRUE(climbing.warnings().empty());
}

TEST(DiagnosticRules_Unit, WarningsCarryTheirStepAndReachAListenerOnce) {
  Diagnostics d;
  std::vector<std::string> heard;
  d.on_warning([&](const Warning& w) { heard.push_back(w.code); });
  d.warn("a", "first", 10);
  d.warn("a", "again", 20);
  d.warn("b", "whole run");
  EXPECT_EQ(heard, (std::vector<std::string>{"a", "b"}));
  const auto json = d.to_json();
  EXPECT_EQ(json[0]["step"], 10);
  EXPECT_TRUE(json[1]["step"].is_null());
  EXPECT_EQ(json[0]["message"], "first");
}

}  // namespace
}  // namespace rl
