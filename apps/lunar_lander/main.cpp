// lunar_lander: exercise 3, the policy-gradient family on LunarLander-v3 (and on
// any registered env with Box observations: CartPole-v1, LunarLander-v3 with
// continuous=true).
//
// Trains REINFORCE, A2C or PPO (`--algo`, PPO by default) on a vector of envs,
// evaluates the deterministic policy over 100 episodes through the saved
// TorchScript file, and writes into the run folder:
// config.yaml, progress.csv, tensorboard/, returns.png, policy.pt (forward(obs)
// -> actions, value(obs)) and summary.json.

#include <fmt/format.h>
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "agents/policy_gradient/a2c.hpp"
#include "agents/policy_gradient/policy_export.hpp"
#include "agents/policy_gradient/ppo.hpp"
#include "agents/policy_gradient/reinforce.hpp"
#include "agents/torch_runtime.hpp"
#include "apps/common/app.hpp"
#include "apps/common/run_record.hpp"
#include "envs/registry.hpp"
#include "rl/csv_log.hpp"
#include "rl/evaluation.hpp"
#include "rl/files.hpp"
#include "rl/greedy_checks.hpp"
#include "rl/normalize.hpp"
#include "rl/plot.hpp"
#include "rl/progress.hpp"
#include "rl/stats.hpp"
#include "rl/tensorboard.hpp"

namespace rl::app {
namespace {

struct PolicyGradientRunConfig {
  std::string env = "LunarLander-v3";
  Kwargs env_kwargs;
  std::string algo = "ppo";
  int num_envs = 16;  ///< REINFORCE: the episodes of one update
  PpoConfig agent;    ///< PPO and A2C
  ReinforceConfig reinforce;
  /// Stop once the mean training return of the last stop_window episodes
  /// reaches stop_mean_return (the workshop's "solved" rule); 0 = off.
  int stop_window = 0;
  /// Train on observations normalised by running statistics (saved in policy.pt).
  bool normalize_observation = false;
  /// Env steps between checkpoints into <run>/checkpoint (0 = none).
  std::int64_t checkpoint_every = 0;
  double stop_mean_return = 200;
  int eval_episodes = 100;
  int threads = 1;
  /// Greedy checks (off unless check.episodes > 0): stop at the first check that
  /// passes, otherwise ship the best-checked policy.
  GreedyCheckConfig check;

  void bind(Config& binder) {
    binder.bind("env", &env, "environment ID");
    binder.bind("env_kwargs", &env_kwargs, "environment keywords");
    binder.bind_choice("algo", &algo, {"ppo", "a2c", "reinforce"}, "the algorithm");
    binder.bind("num_envs", &num_envs, "envs stepped together (REINFORCE: episodes per update)");
    agent.bind(binder);
    reinforce.bind(binder, "reinforce.");
    binder.bind("stop_window", &stop_window,
                "stop when the mean of this many training returns reaches stop_mean_return "
                "(0 = off)");
    binder.bind("stop_mean_return", &stop_mean_return, "see stop_window");
    binder.bind("checkpoint_every", &checkpoint_every,
                "env steps between checkpoints (0 = none); --resume continues from the last");
    binder.bind("normalize_observation", &normalize_observation,
                "normalise observations with running statistics (policy.pt does it too)");
    binder.bind("eval_episodes", &eval_episodes, "deterministic evaluation episodes");
    binder.bind("threads", &threads, "LibTorch threads");
    check.bind(binder);
  }
  void validate() const {
    if (num_envs < 1) throw std::invalid_argument("num_envs must be at least 1");
    if (eval_episodes < 1) throw std::invalid_argument("eval_episodes must be at least 1");
    if (stop_window < 0) throw std::invalid_argument("stop_window must be >= 0");
    if (checkpoint_every < 0) throw std::invalid_argument("checkpoint_every must be >= 0");
    if (algo == "reinforce")
      reinforce.validate();
    else
      agent.validate();
    check.validate();
  }
};

/// How far a run has got, in the unit of its budget: env steps for PPO and
/// A2C, episodes for REINFORCE.
std::int64_t budget_used(const Ppo& agent) { return agent.env_steps(); }
std::int64_t budget_used(const Reinforce& agent) { return agent.episodes(); }

/// --resume and --stop-after.
struct ResumeOptions {
  bool resuming = false;
  std::int64_t stop_after = 0;  ///< stop as if killed after this many env steps (0 = never)
};

template <class Act, class Agent>
int train_and_evaluate(PolicyGradientRunConfig& config, const CommonOptions& options,
                       const std::filesystem::path& run_dir, Agent& agent, std::int64_t budget,
                       const char* budget_unit, const ResumeOptions& resume) {
  std::uint64_t seed = options.seed;  // a resumed run's comes from its checkpoint
  // Training envs, normalising their observations with shared statistics if asked.
  const int obs_size =
      std::get<Box>(make(config.env, config.env_kwargs)->observation_space()).size();
  std::shared_ptr<NormalizerStats> obs_stats;
  if (config.normalize_observation) obs_stats = std::make_shared<NormalizerStats>(obs_size);
  std::vector<std::unique_ptr<Env<Eigen::VectorXf, Act>>> envs;
  for (int i = 0; i < config.num_envs; ++i) {
    auto single = make_env<Eigen::VectorXf, Act>(config.env, config.env_kwargs);
    if (obs_stats)
      single = std::make_unique<NormalizeObservation<Act>>(std::move(single), obs_stats);
    envs.push_back(std::move(single));
  }
  VectorEnv<Act> env(std::move(envs), AutoReset::kSameStep);
  auto eval_env = make_env<Eigen::VectorXf, Act>(config.env, config.env_kwargs);
  const Space& action_space = env.single_action_space();
  Eigen::VectorXf low, high;
  if (const auto* box = std::get_if<Box>(&action_space)) low = box->low, high = box->high;

  CsvLog progress(run_dir / "progress.csv",
                  {"env_steps", "episodes", "mean_return_100", "policy_loss", "value_loss",
                   "entropy", "approx_kl", "clip_fraction", "explained_variance", "seconds"});
  TensorBoardWriter tensorboard(run_dir / "tensorboard");
  std::vector<double> episode_returns, episode_end_steps;
  GreedyChecks checks(config.check);
  torch::Tensor best_parameters;
  std::optional<VectorEnv<Act>> check_env;
  if (checks.enabled()) {
    check_env.emplace(make_vector_env<Act>(config.env, config.env_kwargs, config.check.episodes,
                                           AutoReset::kNextStep));
  }
  // The policy as exported: raw observations, normalised with the statistics so far.
  auto policy_input = [&](const auto& obs) {
    auto input = torch::from_blob(const_cast<float*>(obs.data()), {obs.rows(), obs.cols()});
    if (!obs_stats) return input;
    const auto& s = obs_stats->stats;
    const auto mean =
        torch::from_blob(const_cast<double*>(s.mean().data()), {obs_size}, torch::kFloat64);
    const auto var =
        torch::from_blob(const_cast<double*>(s.variance().data()), {obs_size}, torch::kFloat64);
    return ((input - mean.to(torch::kFloat32)) / torch::sqrt(var.to(torch::kFloat32) + 1e-8f))
        .contiguous();
  };
  auto run_check = [&] {
    const auto check =
        evaluate_batched<Act>(*check_env, checks.next_seed(seed), [&](const auto& obs) {
          return to_env_actions<Act>(agent.act_deterministic(policy_input(obs)), low, high);
        });
    if (checks.record(check, agent.env_steps())) best_parameters = agent.parameters_snapshot();
  };

  ProgressLine line("lunar_lander", budget, budget_unit);
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  // The app's part of a checkpoint, beside the agent's.
  double seconds_before = 0;
  auto save_run_state = [&](const std::filesystem::path& dir) {
    nlohmann::json extra = nlohmann::json::object();
    if (obs_stats) {
      std::ostringstream stats;
      obs_stats->stats.save(stats);
      extra["observation_stats"] = stats.str();
    }
    RunRecord{seed,
              episode_returns,
              episode_end_steps,
              checks.to_json(),
              progress.rows(),
              seconds_before + elapsed(),
              extra}
        .save(dir);
    if (best_parameters.defined()) torch::save(best_parameters, (dir / "best.pt").string());
  };
  if (resume.resuming) {
    agent.load_checkpoint(run_dir / "checkpoint", env);
    const auto record = RunRecord::load(run_dir / "checkpoint");
    seed = record.seed;
    episode_returns = record.episode_returns;
    episode_end_steps = record.episode_end_steps;
    checks.load_json(record.checks);
    for (const auto& row : record.progress) progress.add_row(row);
    seconds_before = record.train_seconds;
    if (obs_stats) {
      std::istringstream stats(record.extra.at("observation_stats").get<std::string>());
      obs_stats->stats.load(stats);
      if (!stats) throw std::runtime_error("the checkpoint's observation statistics are malformed");
    }
    if (std::filesystem::exists(run_dir / "checkpoint" / "best.pt")) {
      torch::load(best_parameters, (run_dir / "checkpoint" / "best.pt").string());
    }
  } else {
    agent.begin(env, derive_seed(seed, "env"));
  }
  std::int64_t next_checkpoint =
      config.checkpoint_every > 0
          ? (agent.env_steps() / config.checkpoint_every + 1) * config.checkpoint_every
          : -1;
  auto reached_stop_mean = [&] {
    return config.stop_window > 0 &&
           static_cast<int>(episode_returns.size()) >= config.stop_window &&
           trailing_mean(episode_returns, config.stop_window) >= config.stop_mean_return;
  };
  while (budget_used(agent) < budget && !checks.solved() && !reached_stop_mean()) {
    if (resume.stop_after > 0 && agent.env_steps() >= resume.stop_after) {
      std::printf(
          "lunar_lander: stopped after %lld env steps as asked; continue with --resume %s\n",
          static_cast<long long>(agent.env_steps()), run_dir.c_str());
      return 0;  // like a kill: nothing more is written
    }
    agent.collect(env);
    for (const auto& episode : agent.finished_episodes()) {
      episode_returns.push_back(episode.episode_return);
      episode_end_steps.push_back(static_cast<double>(agent.env_steps()));
      tensorboard.add_scalar("charts/episodic_return", episode.episode_return, agent.env_steps());
    }
    agent.learn();
    const auto& s = agent.last_stats();
    const double recent = trailing_mean(episode_returns, 100);
    progress.add_row({double(agent.env_steps()), double(episode_returns.size()), recent,
                      s.policy_loss, s.value_loss, s.entropy, s.approx_kl, s.clip_fraction,
                      s.explained_variance, seconds_before + elapsed()});
    tensorboard.add_scalar("losses/policy_loss", s.policy_loss, agent.env_steps());
    tensorboard.add_scalar("losses/value_loss", s.value_loss, agent.env_steps());
    tensorboard.add_scalar("losses/entropy", s.entropy, agent.env_steps());
    tensorboard.add_scalar("losses/approx_kl", s.approx_kl, agent.env_steps());
    line.update(budget_used(agent), agent.env_steps(), recent);
    const double trigger = trailing_mean(episode_returns, config.check.trigger_window);
    if (static_cast<int>(episode_returns.size()) >= config.check.trigger_window &&
        checks.due(trigger, agent.env_steps())) {
      run_check();
    }
    if (next_checkpoint > 0 && agent.env_steps() >= next_checkpoint) {
      next_checkpoint += config.checkpoint_every;
      progress.flush();
      tensorboard.flush();
      agent.save_checkpoint(run_dir / "checkpoint", env, save_run_state);
    }
  }
  if (checks.enabled() && !checks.solved()) {
    run_check();  // the final policy against the best checked one
    agent.restore_parameters(best_parameters);
  }
  const double train_seconds = seconds_before + elapsed();
  line.finish(budget_used(agent), agent.env_steps(), trailing_mean(episode_returns, 100));
  progress.flush();
  tensorboard.flush();
  PolicyExportOptions export_options{low, high, {}, {}};
  if (obs_stats) {
    export_options.observation_mean = obs_stats->stats.mean().cast<float>();
    export_options.observation_variance = obs_stats->stats.variance().cast<float>();
  }
  save_actor_critic_policy(agent.network(), run_dir / "policy.pt", export_options);

  // Deterministic evaluation through the saved file: what is shipped is measured.
  auto policy = torch::jit::load((run_dir / "policy.pt").string());
  const auto evaluation = evaluate<Eigen::VectorXf, Act>(
      *eval_env, config.eval_episodes, derive_seed(seed, "evaluation"),
      [&](const Eigen::VectorXf& obs) {
        torch::NoGradGuard no_grad;
        const auto input = torch::from_blob(const_cast<float*>(obs.data()), {1, obs_size});
        return to_env_actions<Act>(policy.forward({input}).toTensor(), low, high)[0];
      });
  const MeanStd eval_return = mean_std(evaluation.returns);

  const auto moving = moving_mean(episode_returns, 100);
  save_line_plot(run_dir / "returns.png",
                 {fmt::format("{} {}, seed {}", config.env, config.algo, seed),
                  "env steps",
                  "episode return",
                  {{"episode return", episode_end_steps, episode_returns, "b"},
                   {"moving average (100 episodes)", episode_end_steps, moving, "r2"}}});
  const nlohmann::json summary{
      {"app", "lunar_lander"},
      {"env", config.env},
      {"env_kwargs", config.env_kwargs},
      {"algo", config.algo},
      {"seed", seed},
      {"eval_mean_return", eval_return.mean},
      {"eval_std_return", eval_return.std},
      // LunarLander: landed or crashed; Mountain Car: reached the goal.
      {"eval_terminated_share",
       static_cast<double>(std::count(evaluation.terminated.begin(), evaluation.terminated.end(),
                                      std::uint8_t{1})) /
           std::max<std::size_t>(evaluation.terminated.size(), 1)},
      {"eval_episodes", config.eval_episodes},
      {"env_steps", agent.env_steps()},
      {"updates", agent.updates()},
      {"train_seconds", train_seconds},
      {"steps_per_s", train_seconds > 0 ? agent.env_steps() / train_seconds : 0.0},
      {"threads", config.threads},
      {"num_envs", config.num_envs},
      {"episodes", episode_returns.size()},
      {"train_mean_return_100", trailing_mean(episode_returns, 100)},
      {"stopped_at_train_mean", reached_stop_mean()},
      {"resumed", resume.resuming},
      {"checks", checks.to_json()},
  };
  write_json_file(run_dir / "summary.json", summary);
  std::printf("%s %s, seed %llu\n", config.env.c_str(), config.algo.c_str(),
              static_cast<unsigned long long>(seed));
  std::printf("  deterministic evaluation %.1f +- %.1f over %d episodes\n", eval_return.mean,
              eval_return.std, config.eval_episodes);
  std::printf("  trained %lld env steps (%lld updates) in %.2f s on %d thread(s)\n",
              static_cast<long long>(agent.env_steps()), static_cast<long long>(agent.updates()),
              train_seconds, config.threads);
  std::printf("  results in %s\n", run_dir.c_str());
  return 0;
}

/// Builds the chosen agent for `probe`'s spaces and runs it.
template <class Act>
int train(PolicyGradientRunConfig& config, const CommonOptions& options,
          const std::filesystem::path& run_dir, const AnyEnv& probe, const ResumeOptions& resume) {
  const int obs_size = std::get<Box>(probe.observation_space()).size();
  if (config.algo == "reinforce") {
    Reinforce agent(obs_size, probe.action_space(), config.reinforce, options.seed);
    return train_and_evaluate<Act>(config, options, run_dir, agent, config.reinforce.max_episodes,
                                   "episodes", resume);
  }
  if (config.algo == "a2c") {
    A2c agent(obs_size, probe.action_space(), config.agent, options.seed);
    return train_and_evaluate<Act>(config, options, run_dir, agent, config.agent.total_steps,
                                   "steps", resume);
  }
  Ppo agent(obs_size, probe.action_space(), config.agent, options.seed);
  return train_and_evaluate<Act>(config, options, run_dir, agent, config.agent.total_steps, "steps",
                                 resume);
}

int run(int argc, char** argv) {
  CLI::App cli{
      "lunar_lander: REINFORCE, A2C or PPO on LunarLander-v3 (or any Box-observation env)"};
  CommonOptions options;
  add_common_options(cli, options, /*with_env=*/true);
  std::string algo;
  cli.add_option("--algo", algo,
                 "reinforce | a2c | ppo; without --config, runs that algorithm's shipped "
                 "LunarLander config")
      ->check(CLI::IsMember({"reinforce", "a2c", "ppo"}));
  std::string resume_dir;
  ResumeOptions resume;
  cli.add_option("--resume", resume_dir,
                 "continue the killed run in this folder from its last checkpoint");
  cli.add_option("--stop-after", resume.stop_after,
                 "stop after this many env steps as if killed (to try --resume)");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    return cli.exit(error);
  }
  PolicyGradientRunConfig config;
  Config binder("lunar_lander");
  config.bind(binder);
  resume.resuming = !resume_dir.empty();
  if (resume.resuming) {  // the run's own config, as it was written
    if (!options.config.empty() || !options.sets.empty() || !options.out.empty() ||
        !options.env.empty() || !options.kw.empty() || !algo.empty()) {
      throw std::invalid_argument(
          "--resume takes the run's own config; drop --config, --set, --algo, --env, --kw and "
          "--out");
    }
    binder.load_file(std::filesystem::path(resume_dir) / "config.yaml");
  } else {
    load_config(binder, options.config, algo.empty() ? "ppo" : algo, options.sets);
    if (!algo.empty()) config.algo = algo;
    if (!options.env.empty()) config.env = options.env;
    for (const auto& [key, value] : parse_kwargs(options.kw)) config.env_kwargs[key] = value;
  }
  config.validate();
  set_torch_threads(config.threads);
  const auto run_dir = prepare_run_dir(resume.resuming ? resume_dir : options.out, "lunar_lander");
  if (!resume.resuming) write_file_atomically(run_dir / "config.yaml", binder.to_yaml());
  const auto probe = make(config.env, config.env_kwargs);
  if (std::holds_alternative<Box>(probe->action_space())) {
    return train<Eigen::VectorXf>(config, options, run_dir, *probe, resume);
  }
  return train<int>(config, options, run_dir, *probe, resume);
}

}  // namespace
}  // namespace rl::app

int main(int argc, char** argv) {
  return rl::app::guarded_main("lunar_lander", [&] { return rl::app::run(argc, argv); });
}
