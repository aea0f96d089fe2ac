// frozen_lake: exercise 1, tabular learning on FrozenLake.
//
// Trains a tabular agent (Q-learning by default) on the training run
// (rl/training_run.hpp), evaluates its greedy policy from the saved Q-table over
// many episodes, compares it with what dynamic programming on the env's model
// says is possible, and writes the app-contract files into the run folder:
// config.yaml, progress.csv, tensorboard/ (event files), summary.json,
// learning_curve.png, q_table.png, policy.png and q_table.csv (the
// saved policy; a request's eval_policy, `--eval-only --qtable FILE`, evaluates
// one again).

#include "apps/frozen_lake/run.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "agents/tabular/planning.hpp"
#include "agents/tabular/tabular_factory.hpp"
#include "agents/training/tabular_trainee.hpp"
#include "apps/common/app.hpp"
#include "apps/frozen_lake/diagnose.hpp"
#include "apps/frozen_lake/report.hpp"
#include "apps/frozen_lake/run_config.hpp"
#include "envs/registry.hpp"
#include "envs/toy_text/frozen_lake.hpp"
#include "rl/stats.hpp"
#include "rl/training_run.hpp"

namespace rl::app::frozen_lake {
namespace {

// What a Q-table can be measured against (see agents/tabular/planning.hpp).
struct References {
  double finite_horizon_optimum;   ///< best time-dependent policy within the limit
  StationaryReference stationary;  ///< best value-iteration policy within the limit
  double gamma1_success;           ///< value iteration's gamma = 1 policy within the limit
  int horizon;
};

References compute_references(const TabularModel& model, int horizon) {
  const auto gamma1 = value_iteration(model, {/*gamma=*/1.0});
  return {finite_horizon_optimum(model, horizon), best_stationary_policy(model, horizon),
          horizon_return(model, one_hot_policy(gamma1.policy, model.num_actions), horizon),
          horizon};
}

/// The tabular trainee with what FrozenLake's diagnostics watch for.
class LakeTrainee : public TabularTrainee {
 public:
  LakeTrainee(TabularAgent& agent, EnvMaker make_env, int episodes, IsSuccess is_success,
              const TabularConfig& config, double optimal_success)
      : TabularTrainee(agent, std::move(make_env), episodes, std::move(is_success)),
        watch_(config),
        optimal_success_(optimal_success) {}

  void advance() override {
    TabularTrainee::advance();
    watch_.after_episode(static_cast<int>(agent_.episodes_done()) - 1, agent_,
                         finished_episodes().front());
  }
  void diagnose(Diagnostics& diagnostics, const RunFacts& facts) const override {
    watch_.diagnose(diagnostics, !facts.trained, last_success_rate(),
                    trailing_mean(successes(), 100), optimal_success_, interval_td_errors(),
                    agent_);
  }
  const TrainingWatch& watch() const { return watch_; }

 private:
  TrainingWatch watch_;
  double optimal_success_;
};

}  // namespace

nlohmann::json run(const RunRequest& request) {
  if (!request.resume_dir.empty() || request.stop_after > 0) {
    throw std::invalid_argument("frozen_lake trains in well under a second: it has no --resume");
  }
  const CommonOptions& options = request.options;

  // 1. Configuration: the shipped default for the chosen env, a file, overrides.
  const Kwargs cli_kwargs = parse_kwargs(options.kw);
  FrozenLakeRunConfig config;
  Config binder("frozen_lake");
  config.bind(binder);
  load_run_config(
      binder, request,
      default_config_name(options.env.empty() ? "FrozenLake-v1" : options.env, cli_kwargs),
      shipped_configs(), config.env, config.env_kwargs);
  config.validate();
  if (request.dry_run)
    return dry_run_summary(binder, {"success_rate", "greedy_success_exact", "final_epsilon"});
  const RunFolder folder = open_run_dir(request, "frozen_lake", binder);
  const auto& run_dir = folder.path;

  // 2. Env, agent, and the references the model allows.
  TabularTrainee::EnvMaker make = [&] { return make_env<int, int>(config.env, config.env_kwargs); };
  const auto probe = make();
  const auto* lake = dynamic_cast<const FrozenLake*>(&probe->unwrapped());
  if (!lake) throw std::invalid_argument(config.env + " is not a FrozenLake env");
  const int horizon = probe->max_episode_steps().value_or(100);
  const References references = compute_references(*lake->model(), horizon);
  auto agent =
      make_tabular_agent(config.algorithm, lake->model()->num_states, FrozenLake::kNumActions,
                         config.agent, derive_seed(options.seed, "agent"));
  LakeTrainee trainee(
      *agent, make, config.episodes,
      [&](int final_state) { return lake->tile(final_state) == 'G'; }, config.agent,
      references.stationary.horizon_return);
  const std::string title =
      fmt::format("{} {} ({})", config.env,
                  lake->params().is_slippery ? "slippery" : "deterministic", config.algorithm);

  // 3. Train, evaluate the saved Q-table, report.
  RunSetup setup = run_setup(request, "frozen_lake", title, run_dir);
  setup.evaluation_kind = "greedy";
  setup.returns_plot = false;  // learning_curve.png plots the success rate
  double exact_success = 0;
  RunCallbacks callbacks = request.callbacks;
  callbacks.on_finish = [&, app_finish = request.callbacks.on_finish](nlohmann::json& summary,
                                                                      const RunHistory* history) {
    const auto& q = agent->q_table();  // the evaluated one
    exact_success = horizon_return(*lake->model(),
                                   greedy_policy(q, config.agent.tie_break == "random"), horizon);
    const auto seeded_title = fmt::format("{}, seed {}", title, options.seed);
    if (setup.plots) {
      if (history)
        plot_learning_curve(run_dir / "learning_curve.png", history->progress, seeded_title);
      plot_q_table(run_dir / "q_table.png", q, lake->rows(), lake->cols(), seeded_title);
      plot_policy(run_dir / "policy.png", lake->params().desc, q, seeded_title);
    }
    const auto& first_reward = trainee.watch().first_reward_episode();
    summary.update({
        {"env", config.env},
        {"env_kwargs", config.env_kwargs},
        {"algorithm", config.algorithm},
        {"success_rate", trainee.last_success_rate()},
        {"greedy_success_exact", exact_success},
        {"optimal_success_rate", references.stationary.horizon_return},
        {"optimal_gamma", references.stationary.gamma},
        {"value_iteration_gamma1_success_rate", references.gamma1_success},
        {"finite_horizon_optimum", references.finite_horizon_optimum},
        {"horizon", references.horizon},
        {"final_epsilon", agent->epsilon()},
        {"first_reward_episode", first_reward ? nlohmann::json(*first_reward) : nlohmann::json()},
    });
    if (app_finish) app_finish(summary, history);
  };
  TrainingRun training(setup, config.run, callbacks);
  const nlohmann::json summary = request.eval_policy.empty()
                                     ? training.train(trainee)
                                     : training.evaluate_only(trainee, request.eval_policy);
  if (!request.quiet) {
    std::printf("  greedy success rate    %.4f over %d episodes (exact for this Q-table: %.4f)\n",
                trainee.last_success_rate(), config.run.eval_episodes, exact_success);
    std::printf("  value-iteration policy %.4f within %d steps (gamma %g; gamma 1: %.4f)\n",
                references.stationary.horizon_return, horizon, references.stationary.gamma,
                references.gamma1_success);
    std::printf("  best time-dependent policy %.4f within %d steps\n",
                references.finite_horizon_optimum, horizon);
  }
  return summary;
}

}  // namespace rl::app::frozen_lake
