// cartpole_dqn: exercise 2, the DQN family on CartPole ("keep the pole up for 500
// steps").
//
// Trains DQN on a vector of CartPoles, evaluates the greedy policy over 100
// episodes, and writes into the run folder: config.yaml, progress.csv,
// tensorboard/, returns.png (episode returns, raw and moving average), loss.png,
// policy.pt (TorchScript: forward(obs[B,4]) -> actions[B], and q_values) and
// summary.json. `--eval-only --policy FILE` evaluates any TorchScript policy with
// that signature, ours or one scripted in Python.

#include <fmt/format.h>
#include <torch/torch.h>

#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "agents/value_based/dqn.hpp"
#include "agents/value_based/q_policy_export.hpp"
#include "agents/torch_runtime.hpp"
#include "apps/common/app.hpp"
#include "apps/common/run_record.hpp"
#include "envs/registry.hpp"
#include "rl/csv_log.hpp"
#include "rl/diagnostics.hpp"
#include "rl/evaluation.hpp"
#include "rl/files.hpp"
#include "rl/greedy_checks.hpp"
#include "rl/plot.hpp"
#include "rl/progress.hpp"
#include "rl/stats.hpp"
#include "rl/tensorboard.hpp"
#include "rl/torchscript_policy.hpp"

namespace rl::app {
namespace {

struct CartPoleRunConfig {
  std::string env = "CartPole-v1";
  Kwargs env_kwargs;
  int num_envs = 4;         ///< CartPoles stepped together
  DqnConfig agent;          ///< every DQN hyperparameter
  int eval_episodes = 100;  ///< greedy evaluation episodes
  int threads = 1;          ///< LibTorch threads
  int log_every = 1000;     ///< env steps per progress.csv row
  /// Greedy checks during training (off unless check.episodes > 0): training
  /// stops at the first check whose every episode reaches check.solved_return,
  /// and otherwise ships the best-checked network. DQN's late updates can undo a
  /// solved policy; the checks keep it.
  GreedyCheckConfig check;
  /// Env steps between checkpoints into <out>/checkpoint (0 = none); `--resume`
  /// continues from the last one and ends exactly where an uninterrupted run would.
  int checkpoint_every = 10000;

  void bind(Config& binder) {
    binder.bind("env", &env, "environment ID");
    binder.bind("env_kwargs", &env_kwargs, "environment keywords");
    binder.bind("num_envs", &num_envs, "envs stepped together");
    agent.bind(binder);
    binder.bind("eval_episodes", &eval_episodes, "greedy evaluation episodes");
    binder.bind("threads", &threads, "LibTorch threads");
    binder.bind("log_every", &log_every, "env steps per progress.csv row");
    check.bind(binder);
    binder.bind("checkpoint_every", &checkpoint_every, "env steps between checkpoints (0 = none)");
  }
  void validate() const {
    if (num_envs < 1) throw std::invalid_argument("num_envs must be at least 1");
    if (eval_episodes < 1) throw std::invalid_argument("eval_episodes must be at least 1");
    if (log_every < 1) throw std::invalid_argument("log_every must be at least 1");
    check.validate();
    if (checkpoint_every < 0) throw std::invalid_argument("checkpoint_every must be >= 0");
    agent.validate();
  }
};

void watch_for_trouble(Diagnostics& d, const Dqn& agent, double eval_mean, double train_recent,
                       double max_return) {
  if (!std::isfinite(agent.last_loss()) || !std::isfinite(agent.last_mean_q())) {
    d.warn("nan",
           "the loss or the Q-values became NaN or infinite: lower learning_rate, or "
           "clip gradients harder (max_grad_norm).");
  }
  const double q_bound = max_return > 0 ? 2.0 * max_return : 0.0;
  if (q_bound > 0 && std::abs(agent.last_mean_q()) > q_bound) {
    d.warn("q_divergence", fmt::format("mean Q of the last minibatch is {:.1f}, above the largest "
                                       "possible discounted return ({:.1f}): the Q-values are "
                                       "diverging. Lower learning_rate or update the target less "
                                       "often.",
                                       agent.last_mean_q(), max_return));
  }
  if (eval_mean < 0.5 * train_recent) {
    d.warn("evaluation_below_training",
           fmt::format("greedy evaluation averages {:.1f}, far below the {:.1f} of the last "
                       "training episodes: the final network is worse than what training "
                       "achieved. Anneal the learning rate (learning_rate_end) or train longer.",
                       eval_mean, train_recent));
  }
}

int run(int argc, char** argv) {
  CLI::App cli{"cartpole_dqn: DQN (Double, dueling, n-step) on CartPole"};
  CommonOptions options;
  add_common_options(cli, options, /*with_env=*/true);
  bool eval_only = false;
  std::string policy_file;
  cli.add_flag("--eval-only", eval_only, "evaluate a TorchScript policy instead of training");
  cli.add_option("--policy", policy_file, "TorchScript policy to evaluate (with --eval-only)");
  std::string resume_dir;
  std::int64_t stop_after = 0;
  cli.add_option("--resume", resume_dir,
                 "continue the killed run in this folder from its last checkpoint");
  cli.add_option("--stop-after", stop_after,
                 "stop after this many env steps as if killed (to try --resume)");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    return cli.exit(error);
  }
  if (eval_only && policy_file.empty())
    throw std::invalid_argument("--eval-only needs --policy FILE");

  // 1. Configuration: a resumed run reads back the config it ran with.
  CartPoleRunConfig config;
  Config binder("cartpole_dqn");
  config.bind(binder);
  const bool resuming = !resume_dir.empty();
  if (resuming) {
    if (!options.config.empty() || !options.sets.empty() || !options.out.empty() ||
        !options.env.empty()) {
      throw std::invalid_argument(
          "--resume takes the run's own config; drop --config, --set, --env and --out");
    }
    binder.load_file(std::filesystem::path(resume_dir) / "config.yaml");
  } else {
    load_config(binder, options.config, "tuned", options.sets);
    if (!options.env.empty()) config.env = options.env;
    for (const auto& [key, value] : parse_kwargs(options.kw)) config.env_kwargs[key] = value;
  }
  config.validate();
  set_torch_threads(config.threads);
  const auto run_dir = prepare_run_dir(resuming ? resume_dir : options.out, "cartpole_dqn");
  if (!resuming) write_file_atomically(run_dir / "config.yaml", binder.to_yaml());

  // 2. Envs and agent.
  auto env =
      make_vector_env<int>(config.env, config.env_kwargs, config.num_envs, AutoReset::kSameStep);
  auto eval_env = make_env<Eigen::VectorXf, int>(config.env, config.env_kwargs);
  const int obs_size = env.observation_size();
  const int num_actions = discrete_size(env.single_action_space(), config.env + " actions");
  Dqn agent(obs_size, num_actions, config.agent, options.seed);
  const double max_return = eval_env->max_episode_steps().value_or(500);

  // 3. Training: one visible loop over vector steps.
  CsvLog progress(run_dir / "progress.csv", {"env_steps", "episodes", "epsilon", "mean_return_100",
                                             "loss", "mean_q", "updates", "seconds"});
  TensorBoardWriter tensorboard(run_dir / "tensorboard");
  std::vector<double> episode_returns, episode_end_steps;
  double train_seconds = 0.0;
  std::int64_t next_log = config.log_every;
  GreedyChecks checks(config.check);
  torch::Tensor best_parameters;  // the online network at the best check
  std::optional<VectorEnv<int>> check_env;
  if (checks.enabled()) {
    check_env.emplace(make_vector_env<int>(config.env, config.env_kwargs, config.check.episodes,
                                           AutoReset::kNextStep));
  }
  // Plays a greedy check with the current network; keeps it if it is the best.
  auto run_check = [&] {
    const auto check = evaluate_batched<int>(
        *check_env, checks.next_seed(options.seed), [&](const VectorEnv<int>::Observations& obs) {
          return agent.greedy(
              torch::from_blob(const_cast<float*>(obs.data()), {obs.rows(), obs.cols()}));
        });
    if (checks.record(check, agent.env_steps())) best_parameters = agent.parameters_snapshot();
  };
  // The app's own part of a checkpoint, beside the agent's.
  auto save_run_state = [&](const std::filesystem::path& dir) {
    RunRecord{options.seed,    episode_returns, episode_end_steps,       checks.to_json(),
              progress.rows(), train_seconds,   {{"next_log", next_log}}}
        .save(dir);
    if (best_parameters.defined()) torch::save(best_parameters, (dir / "best.pt").string());
  };
  bool stopped = false;
  if (!eval_only) {
    ProgressLine line("cartpole_dqn", config.agent.total_steps, "steps");
    if (resuming) {
      agent.load_checkpoint(run_dir / "checkpoint", env);
      const auto record = RunRecord::load(run_dir / "checkpoint");
      options.seed = record.seed;
      episode_returns = record.episode_returns;
      episode_end_steps = record.episode_end_steps;
      next_log = record.extra.at("next_log").get<std::int64_t>();
      checks.load_json(record.checks);
      if (std::filesystem::exists(run_dir / "checkpoint" / "best.pt")) {
        torch::load(best_parameters, (run_dir / "checkpoint" / "best.pt").string());
      }
      train_seconds = record.train_seconds;
      for (const auto& row : record.progress) progress.add_row(row);
    } else {
      agent.begin(env, derive_seed(options.seed, "env"));
    }
    const double seconds_before = train_seconds;
    const auto start = std::chrono::steady_clock::now();
    std::int64_t next_checkpoint =
        config.checkpoint_every > 0
            ? (agent.env_steps() / config.checkpoint_every + 1) * config.checkpoint_every
            : -1;
    while (agent.env_steps() < config.agent.total_steps && !checks.solved()) {
      if (stop_after > 0 && agent.env_steps() >= stop_after) {
        stopped = true;
        break;
      }
      agent.step(env);
      for (const auto& episode : env.finished_episodes()) {
        if (checks.due(episode.episode_return, agent.env_steps())) run_check();
        episode_returns.push_back(episode.episode_return);
        episode_end_steps.push_back(static_cast<double>(agent.env_steps()));
        tensorboard.add_scalar("charts/episodic_return", episode.episode_return, agent.env_steps());
      }
      if (agent.env_steps() >= next_log) {
        next_log += config.log_every;
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const double recent = trailing_mean(episode_returns, 100);
        progress.add_row({double(agent.env_steps()), double(episode_returns.size()),
                          agent.epsilon(), recent, agent.last_loss(), agent.last_mean_q(),
                          double(agent.updates()), seconds});
        tensorboard.add_scalar("losses/td_loss", agent.last_loss(), agent.env_steps());
        tensorboard.add_scalar("losses/q_values", agent.last_mean_q(), agent.env_steps());
        tensorboard.add_scalar("charts/epsilon", agent.epsilon(), agent.env_steps());
        tensorboard.add_scalar("charts/SPS", agent.env_steps() / seconds, agent.env_steps());
        line.update(agent.env_steps(), agent.env_steps(), recent);
      }
      if (next_checkpoint > 0 && agent.env_steps() >= next_checkpoint) {
        next_checkpoint += config.checkpoint_every;
        train_seconds =
            seconds_before +
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        progress.flush();
        tensorboard.flush();
        agent.save_checkpoint(run_dir / "checkpoint", env, save_run_state);
      }
    }
    if (!stopped && checks.enabled() && !checks.solved()) {
      // The budget ran out unsolved: the final network against the best checked one.
      run_check();
      agent.restore_parameters(best_parameters);
    }
    train_seconds = seconds_before +
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (stopped) {  // like a kill: nothing more is written
      std::printf(
          "cartpole_dqn: stopped after %lld env steps as asked; continue with --resume %s\n",
          static_cast<long long>(agent.env_steps()), run_dir.c_str());
      return 0;
    }
    line.finish(agent.env_steps(), agent.env_steps(), trailing_mean(episode_returns, 100));
    progress.flush();
    tensorboard.flush();
    save_q_policy(agent.online(), run_dir / "policy.pt");
  }

  // 4. Greedy evaluation, through the saved TorchScript policy: what is shipped is
  // what is measured.
  TorchScriptPolicy policy(eval_only ? std::filesystem::path(policy_file) : run_dir / "policy.pt",
                           obs_size, num_actions);
  const auto evaluation = evaluate<Eigen::VectorXf, int>(
      *eval_env, config.eval_episodes, derive_seed(options.seed, "evaluation"),
      [&](const Eigen::VectorXf& obs) {
        return policy.act(torch::from_blob(const_cast<float*>(obs.data()), {1, obs_size}))[0];
      });
  const MeanStd eval_return = mean_std(evaluation.returns);

  // 5. Diagnostics, plots, summary.
  Diagnostics diagnostics;
  if (!eval_only) {
    watch_for_trouble(diagnostics, agent, eval_return.mean, trailing_mean(episode_returns, 20),
                      max_return);
    const auto moving = moving_mean(episode_returns, 50);
    save_line_plot(run_dir / "returns.png",
                   {fmt::format("{} DQN, seed {}", config.env, options.seed),
                    "env steps",
                    "episode return",
                    {{"episode return", episode_end_steps, episode_returns, "b"},
                     {"moving average (50 episodes)", episode_end_steps, moving, "r2"}}});
    save_line_plot(run_dir / "loss.png",
                   {fmt::format("{} DQN TD loss, seed {}", config.env, options.seed),
                    "env steps",
                    "loss",
                    {{"TD loss", progress.column("env_steps"), progress.column("loss"), "b"}}});
  }
  nlohmann::json summary{
      {"app", "cartpole_dqn"},
      {"env", config.env},
      {"env_kwargs", config.env_kwargs},
      {"seed", options.seed},
      {"eval_only", eval_only},
      {"eval_mean_return", eval_return.mean},
      {"eval_std_return", eval_return.std},
      {"eval_episodes", config.eval_episodes},
      {"env_steps", agent.env_steps()},
      {"updates", agent.updates()},
      {"train_seconds", train_seconds},
      {"steps_per_s", train_seconds > 0 ? agent.env_steps() / train_seconds : 0.0},
      {"threads", config.threads},
      {"num_envs", config.num_envs},
      {"episodes", episode_returns.size()},
      {"stopped_early", !eval_only && agent.env_steps() < config.agent.total_steps},
      {"checks", checks.to_json()},
      {"resumed", resuming},
      {"train_mean_return_100", trailing_mean(episode_returns, 100)},
      {"warnings", diagnostics.to_json()},
  };
  write_json_file(run_dir / "summary.json", summary);
  std::printf("%s DQN, seed %llu\n", config.env.c_str(),
              static_cast<unsigned long long>(options.seed));
  std::printf("  greedy evaluation %.1f +- %.1f over %d episodes\n", eval_return.mean,
              eval_return.std, config.eval_episodes);
  if (!eval_only) {
    std::printf("  trained %lld env steps (%lld updates) in %.2f s on %d thread(s)\n",
                static_cast<long long>(agent.env_steps()), static_cast<long long>(agent.updates()),
                train_seconds, config.threads);
  }
  std::printf("  results in %s\n", run_dir.c_str());
  diagnostics.print("cartpole_dqn");
  return 0;
}

}  // namespace
}  // namespace rl::app

int main(int argc, char** argv) {
  return rl::app::guarded_main("cartpole_dqn", [&] { return rl::app::run(argc, argv); });
}
