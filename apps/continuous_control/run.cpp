// continuous_control: the workshop's next step, off-policy actor-critics on
// continuous actions (Pendulum-v1 by default; any registered env with Box
// observations and a bounded Box action space: MountainCarContinuous-v0,
// LunarLander-v3 with continuous=true).
//
// Trains SAC on a vector of envs, evaluates the deterministic policy over 100
// episodes through the saved TorchScript file, and writes into the run folder:
// config.yaml, progress.csv, tensorboard/, returns.png, losses.png, policy.pt
// (forward(obs) -> action in the env's units) and summary.json.

#include "apps/continuous_control/run.hpp"

#include <fmt/format.h>

#include "agents/torch_runtime.hpp"
#include "agents/training/trainees.hpp"
#include "envs/registry.hpp"
#include "rl/plot.hpp"

namespace rl::app::continuous_control {
namespace {

struct RunConfig {
  std::string env = "Pendulum-v1";
  Kwargs env_kwargs;
  std::string algo = "sac";
  int num_envs = 1;       ///< envs stepped together
  SacConfig sac;          ///< every SAC hyperparameter
  int threads = 1;        ///< LibTorch threads
  TrainingRunConfig run;  ///< evaluation, logs, checkpoints, greedy checks

  RunConfig() {
    run.log_every = 500;  // Pendulum is solved in a few thousand steps
    run.checkpoint_every = 10000;
  }
  void bind(Config& binder) {
    binder.bind("env", &env, "environment ID (Box actions)");
    binder.bind("env_kwargs", &env_kwargs, "environment keywords");
    binder.bind_choice("algo", &algo, {"sac"}, "the algorithm");
    binder.bind("num_envs", &num_envs, "envs stepped together");
    sac.bind(binder);
    binder.bind("threads", &threads, "LibTorch threads");
    run.bind(binder);
  }
  void validate() const {
    if (num_envs < 1) throw std::invalid_argument("num_envs must be at least 1");
    sac.validate();
    run.validate();
  }
};

}  // namespace

nlohmann::json run(const RunRequest& request) {
  // 1. Configuration: a resumed run reads back the config it ran with.
  RunConfig config;
  Config binder("continuous_control");
  config.bind(binder);
  load_run_config(binder, request, "sac_pendulum", shipped_configs(), config.env,
                  config.env_kwargs);
  config.validate();
  if (request.dry_run) return dry_run_summary(binder);
  set_torch_threads(config.threads);

  // 2. Envs and agent, before the run folder: an env without Box actions (the
  // registry names what it has) leaves no folder behind.
  EnvMaker<Eigen::VectorXf> make = [&] {
    return make_env<Eigen::VectorXf, Eigen::VectorXf>(config.env, config.env_kwargs);
  };
  const auto probe = make();
  const int obs_size = std::get<Box>(probe->observation_space()).size();
  Sac agent(obs_size, std::get<Box>(probe->action_space()), config.sac, request.options.seed);
  SacTrainee trainee(agent, make, config.num_envs);
  const auto run_dir = open_run_dir(request, "continuous_control", binder);

  // 3. Train, evaluate the saved policy, report.
  RunSetup setup = run_setup(request, "continuous_control", config.env + " SAC", run_dir);
  setup.plot_window = 10;
  setup.threads = config.threads;
  setup.evaluation_kind = "deterministic";
  RunCallbacks callbacks = request.callbacks;
  callbacks.on_finish = [&, app_finish = request.callbacks.on_finish](nlohmann::json& summary,
                                                                      const RunHistory* history) {
    if (history && setup.plots) {
      // Two panels: the critic's loss and the temperature live on different scales.
      const auto steps = history->progress.column("env_steps");
      LinePlot critic{
          "", "", "critic loss", {{"", steps, history->progress.column("critic_loss")}}};
      LinePlot alpha{"",
                     "env steps",
                     "temperature alpha",
                     {{"", steps, history->progress.column("ent_coef"), {plot_colors::kOrange}}}};
      save_stacked_plot(run_dir / "losses.png",
                        {fmt::format("{} SAC critic loss and entropy temperature, seed {}",
                                     config.env, summary["seed"].get<std::uint64_t>()),
                         {critic, alpha},
                         {0.5, 0.5}});
    }
    summary.update({{"env", config.env},
                    {"env_kwargs", config.env_kwargs},
                    {"algo", config.algo},
                    {"num_envs", config.num_envs}});
    if (app_finish) app_finish(summary, history);
  };
  TrainingRun training(setup, config.run, callbacks);
  return training.train(trainee);
}

}  // namespace rl::app::continuous_control
