// cartpole_dqn: exercise 2, the DQN family on CartPole ("keep the pole up for 500
// steps").
//
// Trains DQN on a vector of CartPoles, evaluates the greedy policy over 100
// episodes, and writes into the run folder: config.yaml, progress.csv,
// tensorboard/, returns.png (episode returns, raw and moving average), loss.png,
// policy.pt (TorchScript: forward(obs[B,4]) -> actions[B], and q_values) and
// summary.json. With eval_policy it evaluates any TorchScript policy with that
// signature, ours or one scripted in Python.

#include "apps/cartpole_dqn/run.hpp"

#include <fmt/format.h>

#include "agents/torch_runtime.hpp"
#include "agents/training/trainees.hpp"
#include "envs/registry.hpp"
#include "rl/plot.hpp"

namespace rl::app::cartpole_dqn {
namespace {

struct RunConfig {
  std::string env = "CartPole-v1";
  Kwargs env_kwargs;
  int num_envs = 4;       ///< CartPoles stepped together
  DqnConfig agent;        ///< every DQN hyperparameter
  int threads = 1;        ///< LibTorch threads
  TrainingRunConfig run;  ///< evaluation, logs, checkpoints, greedy checks

  RunConfig() {
    run.log_every = 1000;
    run.checkpoint_every = 10000;
  }
  void bind(Config& binder) {
    binder.bind("env", &env, "environment ID");
    binder.bind("env_kwargs", &env_kwargs, "environment keywords");
    binder.bind("num_envs", &num_envs, "envs stepped together");
    agent.bind(binder);
    binder.bind("threads", &threads, "LibTorch threads");
    run.bind(binder);
  }
  void validate() const {
    if (num_envs < 1) throw std::invalid_argument("num_envs must be at least 1");
    agent.validate();
    run.validate();
  }
};

/// What the switches make of DQN, for titles.
std::string algorithm_name(const DqnConfig& agent) {
  if (agent.distributional == "c51") return agent.noisy ? "Rainbow" : "C51";
  if (agent.distributional == "qr") return "QR-DQN";
  return "DQN";
}

std::string loss_name(const DqnConfig& agent) {
  if (agent.distributional == "c51") return "cross-entropy loss";
  if (agent.distributional == "qr") return "quantile Huber loss";
  return "TD loss";
}

}  // namespace

nlohmann::json run(const RunRequest& request) {
  // 1. Configuration: a resumed run reads back the config it ran with.
  RunConfig config;
  Config binder("cartpole_dqn");
  config.bind(binder);
  load_run_config(binder, request, "tuned", shipped_configs(), config.env, config.env_kwargs);
  config.validate();
  if (request.dry_run) return dry_run_summary(binder);
  set_torch_threads(config.threads);
  const RunFolder folder = open_run_dir(request, "cartpole_dqn", binder);
  const auto& run_dir = folder.path;

  // 2. Envs and agent.
  EnvMaker<int> make = [&] {
    return make_env<Eigen::VectorXf, int>(config.env, config.env_kwargs);
  };
  const auto probe = make();
  const int obs_size = std::get<Box>(probe->observation_space()).size();
  const int actions = discrete_size(probe->action_space(), config.env + " actions");
  Dqn agent(obs_size, actions, config.agent, request.options.seed);
  DqnTrainee trainee(agent, make, config.num_envs);

  // 3. Train, evaluate the saved policy, report.
  const std::string algorithm = algorithm_name(config.agent);
  RunSetup setup = run_setup(request, "cartpole_dqn", config.env + " " + algorithm, run_dir);
  setup.plot_window = 50;
  setup.threads = config.threads;
  setup.evaluation_kind = "greedy";
  RunCallbacks callbacks = request.callbacks;
  callbacks.on_finish = [&, app_finish = request.callbacks.on_finish](nlohmann::json& summary,
                                                                      const RunHistory* history) {
    if (history && setup.plots) {
      const std::string loss = loss_name(config.agent);
      save_line_plot(
          run_dir / "loss.png",
          {fmt::format("{} {} {}, seed {}", config.env, algorithm, loss,
                       summary["seed"].get<std::uint64_t>()),
           "env steps",
           "loss",
           {{loss, history->progress.column("env_steps"), history->progress.column("loss"), {}}}});
    }
    summary.update(
        {{"env", config.env}, {"env_kwargs", config.env_kwargs}, {"num_envs", config.num_envs}});
    if (app_finish) app_finish(summary, history);
  };
  TrainingRun training(setup, config.run, callbacks);
  if (!request.eval_policy.empty()) return training.evaluate_only(trainee, request.eval_policy);
  return training.train(trainee);
}

}  // namespace rl::app::cartpole_dqn
