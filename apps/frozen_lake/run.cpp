// frozen_lake: exercise 1, tabular learning on FrozenLake.
//
// Trains a tabular agent (Q-learning by default), evaluates its greedy policy over
// many episodes, compares it with what dynamic programming on the env's model says
// is possible, and writes the app-contract files into the run folder:
// config.yaml, progress.csv, tensorboard/ (event files), summary.json,
// learning_curve.png, q_table.png, policy.png and q_table.csv (the saved policy;
// a request's eval_policy, `--eval-only --qtable FILE`, evaluates one again).

#include "apps/frozen_lake/run.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "agents/tabular/planning.hpp"
#include "agents/tabular/q_table_file.hpp"
#include "agents/tabular/tabular_evaluation.hpp"
#include "agents/tabular/tabular_factory.hpp"
#include "apps/common/app.hpp"
#include "apps/frozen_lake/diagnose.hpp"
#include "apps/frozen_lake/report.hpp"
#include "apps/frozen_lake/run_config.hpp"
#include "envs/registry.hpp"
#include "envs/toy_text/frozen_lake.hpp"
#include "rl/csv_log.hpp"
#include "rl/files.hpp"
#include "rl/progress.hpp"
#include "rl/stats.hpp"
#include "rl/tensorboard.hpp"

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

}  // namespace

nlohmann::json run(const RunRequest& request) {
  if (!request.resume_dir.empty() || request.stop_after > 0) {
    throw std::invalid_argument("frozen_lake trains in well under a second: it has no --resume");
  }
  const CommonOptions& options = request.options;
  const bool eval_only = !request.eval_policy.empty();

  // 1. Configuration: the shipped default for the chosen env, a file, overrides.
  const Kwargs cli_kwargs = parse_kwargs(options.kw);
  const std::string cli_env = options.env.empty() ? "FrozenLake-v1" : options.env;
  FrozenLakeRunConfig config;
  Config binder("frozen_lake");
  config.bind(binder);
  load_config(binder, options.config, default_config_name(cli_env, cli_kwargs), options.sets,
              shipped_configs());
  if (!options.env.empty()) config.env = options.env;
  for (const auto& [key, value] : cli_kwargs) config.env_kwargs[key] = value;
  config.validate();
  const auto run_dir = prepare_run_dir(options.out, "frozen_lake");
  write_file_atomically(run_dir / "config.yaml", binder.to_yaml());

  // 2. Env, agent, and the references the model allows.
  auto env = make_env<int, int>(config.env, config.env_kwargs);
  auto eval_env = make_env<int, int>(config.env, config.env_kwargs);
  const auto* lake = dynamic_cast<const FrozenLake*>(&env->unwrapped());
  if (!lake) throw std::invalid_argument(config.env + " is not a FrozenLake env");
  const int horizon = env->max_episode_steps().value_or(100);
  const References references = compute_references(*lake->model(), horizon);
  auto agent =
      make_tabular_agent(config.algorithm, lake->model()->num_states, FrozenLake::kNumActions,
                         config.agent, derive_seed(options.seed, "agent"));
  const std::string title = fmt::format("{} {} ({}), seed {}", config.env,
                                        lake->params().is_slippery ? "slippery" : "deterministic",
                                        config.algorithm, options.seed);

  // 3. Training: one visible loop over episodes.
  TrainingWatch watch(config.agent);
  CsvLog progress(run_dir / "progress.csv",
                  {"episode", "env_steps", "epsilon", "alpha", "success_rate", "success_rate_100",
                   "mean_return_100", "mean_length", "max_td_error", "seconds"});
  TensorBoardWriter tensorboard(run_dir / "tensorboard");
  std::vector<double> successes, returns;
  double train_seconds = 0.0;
  if (eval_only) {
    agent->set_q_table(load_q_table(request.eval_policy));
  } else {
    std::optional<ProgressLine> line;
    if (!request.quiet) line.emplace("frozen_lake", config.episodes, "episodes");
    const auto start = std::chrono::steady_clock::now();
    double interval_success = 0.0, interval_length = 0.0;
    for (int episode = 0; episode < config.episodes; ++episode) {
      const auto record = agent->train_episode(
          *env, episode == 0 ? std::optional(derive_seed(options.seed, "env")) : std::nullopt);
      const bool reached_goal = record.terminated && lake->tile(lake->state()[0]) == 'G';
      successes.push_back(reached_goal ? 1.0 : 0.0);
      returns.push_back(record.episode_return);
      watch.after_episode(episode, *agent, record);
      interval_success += successes.back();
      interval_length += record.length;
      if ((episode + 1) % config.log_every == 0 || episode + 1 == config.episodes) {
        const int in_interval = (episode % config.log_every) + 1;
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const double recent = trailing_mean(successes, 100);
        progress.add_row({double(episode + 1), double(agent->steps_done()), agent->epsilon(),
                          agent->alpha(), interval_success / in_interval, recent,
                          trailing_mean(returns, 100), interval_length / in_interval,
                          watch.take_interval_td_error(*agent), seconds});
        const auto steps = agent->steps_done();
        tensorboard.add_scalar("charts/episodic_return", trailing_mean(returns, 100), steps);
        tensorboard.add_scalar("charts/success_rate", recent, steps);
        tensorboard.add_scalar("charts/epsilon", agent->epsilon(), steps);
        tensorboard.add_scalar("charts/SPS", seconds > 0 ? steps / seconds : 0.0, steps);
        tensorboard.add_scalar("losses/max_td_error", progress.rows().back()[8], steps);
        interval_success = interval_length = 0.0;
        if (line) line->update(episode + 1, agent->steps_done(), recent);
      }
    }
    train_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (line) line->finish(config.episodes, agent->steps_done(), trailing_mean(successes, 100));
    progress.flush();
    tensorboard.flush();
  }

  // 4. Greedy evaluation, in an env of its own.
  const auto evaluation = evaluate_greedy(
      *agent, *eval_env, config.eval_episodes, derive_seed(options.seed, "evaluation"),
      [&](int final_state) { return lake->tile(final_state) == 'G'; });
  const MeanStd eval_return = mean_std(evaluation.returns);
  const double exact_success = horizon_return(
      *lake->model(), greedy_policy(agent->q_table(), config.agent.tie_break == "random"), horizon);

  // 5. What looks wrong, in plain words.
  Diagnostics diagnostics =
      watch.diagnose(eval_only, evaluation.success_rate(), trailing_mean(successes, 100),
                     references.stationary.horizon_return, *agent);

  // 6. Saved policy, plots, summary.
  save_q_table(run_dir / "q_table.csv", agent->q_table());
  if (!eval_only) plot_learning_curve(run_dir / "learning_curve.png", progress, title);
  plot_q_table(run_dir / "q_table.png", agent->q_table(), lake->rows(), lake->cols(), title);
  plot_policy(run_dir / "policy.png", lake->params().desc, agent->q_table(), title);

  nlohmann::json summary{
      {"app", "frozen_lake"},
      {"env", config.env},
      {"env_kwargs", config.env_kwargs},
      {"algorithm", config.algorithm},
      {"seed", options.seed},
      {"eval_only", eval_only},
      {"eval_mean_return", eval_return.mean},
      {"eval_std_return", eval_return.std},
      {"eval_episodes", config.eval_episodes},
      {"success_rate", evaluation.success_rate()},
      {"greedy_success_exact", exact_success},
      {"optimal_success_rate", references.stationary.horizon_return},
      {"optimal_gamma", references.stationary.gamma},
      {"value_iteration_gamma1_success_rate", references.gamma1_success},
      {"finite_horizon_optimum", references.finite_horizon_optimum},
      {"horizon", references.horizon},
      {"episodes", eval_only ? 0 : config.episodes},
      {"env_steps", agent->steps_done()},
      {"train_seconds", train_seconds},
      {"steps_per_s", train_seconds > 0 ? agent->steps_done() / train_seconds : 0.0},
      {"threads", 1},
      {"final_epsilon", agent->epsilon()},
      {"first_reward_episode", watch.first_reward_episode()
                                   ? nlohmann::json(*watch.first_reward_episode())
                                   : nlohmann::json(nullptr)},
      {"warnings", diagnostics.to_json()},
  };
  if (request.callbacks.on_finish) request.callbacks.on_finish(summary, nullptr);
  write_json_file(run_dir / "summary.json", summary);
  if (request.quiet) return summary;

  std::printf("%s\n", title.c_str());
  std::printf("  greedy success rate   %.4f over %d episodes (exact for this Q-table: %.4f)\n",
              evaluation.success_rate(), config.eval_episodes, exact_success);
  std::printf("  value-iteration policy %.4f within %d steps (gamma %g; gamma 1: %.4f)\n",
              references.stationary.horizon_return, horizon, references.stationary.gamma,
              references.gamma1_success);
  std::printf("  best time-dependent policy %.4f within %d steps\n",
              references.finite_horizon_optimum, horizon);
  if (!eval_only) {
    std::printf("  trained %d episodes, %lld env steps in %.3f s\n", config.episodes,
                static_cast<long long>(agent->steps_done()), train_seconds);
  }
  std::printf("  results in %s\n", run_dir.c_str());
  diagnostics.print("frozen_lake");
  return summary;
}

}  // namespace rl::app::frozen_lake
