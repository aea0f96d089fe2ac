// continuous_control: the workshop's next step, off-policy actor-critics on
// continuous actions (Pendulum-v1 by default; any registered env with Box
// observations and a bounded Box action space: MountainCarContinuous-v0,
// LunarLander-v3 with continuous=true).
//
// Trains SAC, TD3 or DDPG (`algo`, SAC by default) on a vector of envs,
// evaluates the deterministic policy over 100 episodes through the saved
// TorchScript file, and writes into the run folder:
// config.yaml, progress.csv, tensorboard/, returns.png, losses.png, policy.pt
// (forward(obs) -> action in the env's units) and summary.json.

#include "apps/continuous_control/run.hpp"

#include <fmt/format.h>

#include <optional>

#include "agents/torch_runtime.hpp"
#include "agents/training/trainees.hpp"
#include "envs/registry.hpp"
#include "rl/plot.hpp"

namespace rl::app::continuous_control {
namespace {

/// The config of a run of `algo`: its keys at the top level, beside the
/// run's own (a SAC key in a TD3 run is an unknown key, not silently unused).
struct RunConfig {
  explicit RunConfig(std::string chosen) : algo(std::move(chosen)) {
    run.log_every = 500;  // Pendulum is solved in a few thousand steps
    run.checkpoint_every = 10000;
    if (algo == "ddpg") td3 = ddpg_config();
  }

  std::string env = "Pendulum-v1";
  Kwargs env_kwargs;
  std::string algo;
  int num_envs = 1;       ///< envs stepped together
  SacConfig sac;          ///< algo sac
  Td3Config td3;          ///< algo td3 or ddpg (TD3 with its three tricks off)
  int threads = 1;        ///< LibTorch threads
  TrainingRunConfig run;  ///< evaluation, logs, checkpoints, greedy checks

  void bind(Config& binder) {
    binder.bind("env", &env, "environment ID (Box actions)");
    binder.bind("env_kwargs", &env_kwargs, "environment keywords");
    binder.bind_choice("algo", &algo, {algo}, "the algorithm (chosen by --algo or the config)");
    binder.bind("num_envs", &num_envs, "envs stepped together");
    if (algo == "sac") {
      sac.bind(binder);
    } else {
      td3.bind(binder);
    }
    binder.bind("threads", &threads, "LibTorch threads");
    run.bind(binder);
  }
  void validate() const {
    if (num_envs < 1) throw std::invalid_argument("num_envs must be at least 1");
    if (algo == "sac") {
      sac.validate();
    } else {
      td3.validate();
    }
    run.validate();
  }
  /// How the algorithm is named in titles.
  std::string algo_name() const { return algo == "sac" ? "SAC" : algo == "td3" ? "TD3" : "DDPG"; }
};

/// `agent` trained by `training`, as an actor-critic trainee.
template <class Agent>
nlohmann::json train(Agent& agent, const EnvMaker<Eigen::VectorXf>& make, int num_envs,
                     TrainingRun& training) {
  ActorCriticTrainee<Agent> trainee(agent, make, num_envs);
  return training.train(trainee);
}

/// The losses plot: the critic's loss over SAC's temperature or the actor's
/// loss, in two panels (their scales differ).
void save_losses_plot(const std::filesystem::path& path, const std::string& title,
                      const RunHistory& history, bool sac) {
  const auto steps = history.progress.column("env_steps");
  LinePlot critic{"", "", "critic loss", {{"", steps, history.progress.column("critic_loss")}}};
  const std::string second = sac ? "ent_coef" : "actor_loss";
  LinePlot lower{"",
                 "env steps",
                 sac ? "temperature alpha" : "actor loss",
                 {{"", steps, history.progress.column(second), {plot_colors::kOrange}}}};
  save_stacked_plot(path, {title, {critic, lower}, {0.5, 0.5}});
}

}  // namespace

nlohmann::json run(const RunRequest& request) {
  // 1. Configuration: a resumed run reads back the config it ran with.
  RunConfig config(chosen_algo(request, "continuous_control", {"sac", "td3", "ddpg"},
                               "sac_pendulum", shipped_configs()));
  Config binder("continuous_control");
  config.bind(binder);
  load_run_config(binder, request,
                  request.algo.empty() ? "sac_pendulum" : request.algo + "_pendulum",
                  shipped_configs(), config.env, config.env_kwargs);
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
  const Box actions = std::get<Box>(probe->action_space());
  std::optional<Sac> sac;
  std::optional<Td3> td3;
  if (config.algo == "sac") {
    sac.emplace(obs_size, actions, config.sac, request.options.seed);
  } else {
    td3.emplace(obs_size, actions, config.td3, request.options.seed);
  }
  const RunFolder folder = open_run_dir(request, "continuous_control", binder);
  const auto& run_dir = folder.path;

  // 3. Train, evaluate the saved policy, report.
  const std::string name = config.env + " " + config.algo_name();
  RunSetup setup = run_setup(request, "continuous_control", name, run_dir);
  setup.plot_window = 10;
  setup.threads = config.threads;
  setup.evaluation_kind = "deterministic";
  RunCallbacks callbacks = request.callbacks;
  callbacks.on_finish = [&, app_finish = request.callbacks.on_finish](nlohmann::json& summary,
                                                                      const RunHistory* history) {
    if (history && setup.plots) {
      save_losses_plot(
          run_dir / "losses.png",
          fmt::format("{} losses, seed {}", name, summary["seed"].get<std::uint64_t>()), *history,
          config.algo == "sac");
    }
    summary.update({{"env", config.env},
                    {"env_kwargs", config.env_kwargs},
                    {"algo", config.algo},
                    {"num_envs", config.num_envs}});
    if (app_finish) app_finish(summary, history);
  };
  TrainingRun training(setup, config.run, callbacks);
  return sac ? train(*sac, make, config.num_envs, training)
             : train(*td3, make, config.num_envs, training);
}

}  // namespace rl::app::continuous_control
