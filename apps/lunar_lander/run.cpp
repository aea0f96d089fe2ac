// lunar_lander: exercise 3, the policy-gradient family on LunarLander-v3 (and on
// any registered env with Box observations: CartPole-v1, LunarLander-v3 with
// continuous=true).
//
// Trains REINFORCE, A2C or PPO (`algo`, PPO by default) on a vector of envs,
// evaluates the deterministic policy over 100 episodes through the saved
// TorchScript file, and writes into the run folder: config.yaml, progress.csv,
// tensorboard/, returns.png, policy.pt (forward(obs) -> actions, value(obs))
// and summary.json.

#include "apps/lunar_lander/run.hpp"

#include "agents/policy_gradient/a2c.hpp"
#include "agents/policy_gradient/ppo.hpp"
#include "agents/torch_runtime.hpp"
#include "agents/training/trainees.hpp"
#include "envs/registry.hpp"

namespace rl::app::lunar_lander {
namespace {

/// The config of a run of `algo`: its keys at the top level, beside the
/// run's own (a PPO key in an A2C run is an unknown key, not silently unused).
struct RunConfig {
  explicit RunConfig(std::string chosen) : algo(std::move(chosen)) {}

  std::string env = "LunarLander-v3";
  Kwargs env_kwargs;
  std::string algo;
  int num_envs = 16;  ///< REINFORCE: the episodes of one update
  PpoConfig ppo;
  A2cConfig a2c;
  ReinforceConfig reinforce;
  /// Train on observations normalised by running statistics (saved in policy.pt).
  bool normalize_observation = false;
  int threads = 1;
  TrainingRunConfig run;  ///< evaluation, checkpoints, greedy checks, stop mean

  void bind(Config& binder) {
    binder.bind("env", &env, "environment ID");
    binder.bind("env_kwargs", &env_kwargs, "environment keywords");
    binder.bind_choice("algo", &algo, {algo}, "the algorithm (chosen by --algo or the config)");
    binder.bind("num_envs", &num_envs, "envs stepped together (REINFORCE: episodes per update)");
    if (algo == "reinforce") {
      reinforce.bind(binder);
    } else if (algo == "a2c") {
      a2c.bind(binder);
    } else {
      ppo.bind(binder);
    }
    binder.bind("normalize_observation", &normalize_observation,
                "normalise observations with running statistics (policy.pt does it too)");
    binder.bind("threads", &threads, "LibTorch threads");
    run.bind(binder);
  }
  void validate() const {
    if (num_envs < 1) throw std::invalid_argument("num_envs must be at least 1");
    if (algo == "reinforce") {
      reinforce.validate();
    } else if (algo == "a2c") {
      a2c.validate();
    } else {
      ppo.validate();
    }
    run.validate();
  }
};

/// The chosen algorithm on `Act` actions, trained and reported by `training`.
template <class Act>
nlohmann::json train(const RunConfig& config, std::uint64_t seed, TrainingRun& training) {
  EnvMaker<Act> make = [&] {
    return make_env<Eigen::VectorXf, Act>(config.env, config.env_kwargs);
  };
  const auto probe = make();
  const int obs_size = std::get<Box>(probe->observation_space()).size();
  const Space& actions = probe->action_space();
  if (config.algo == "reinforce") {
    Reinforce agent(obs_size, actions, config.reinforce, seed);
    PolicyGradientTrainee<Act, Reinforce> trainee(agent, make, config.num_envs,
                                                  config.normalize_observation);
    return training.train(trainee);
  }
  std::unique_ptr<RolloutAgent> agent;
  if (config.algo == "a2c") {
    agent = std::make_unique<A2c>(obs_size, actions, config.a2c, seed);
  } else {
    agent = std::make_unique<Ppo>(obs_size, actions, config.ppo, seed);
  }
  PolicyGradientTrainee<Act, RolloutAgent> trainee(*agent, make, config.num_envs,
                                                   config.normalize_observation);
  return training.train(trainee);
}

}  // namespace

nlohmann::json run(const RunRequest& request) {
  RunConfig config(
      chosen_algo(request, "lunar_lander", {"ppo", "a2c", "reinforce"}, "ppo", shipped_configs()));
  Config binder("lunar_lander");
  config.bind(binder);
  load_run_config(binder, request, request.algo.empty() ? "ppo" : request.algo, shipped_configs(),
                  config.env, config.env_kwargs);
  config.validate();
  if (request.dry_run) return dry_run_summary(binder);
  set_torch_threads(config.threads);
  const RunFolder folder = open_run_dir(request, "lunar_lander", binder);
  const auto& run_dir = folder.path;

  RunSetup setup = run_setup(request, "lunar_lander", config.env + " " + config.algo, run_dir);
  setup.threads = config.threads;
  RunCallbacks callbacks = request.callbacks;
  callbacks.on_finish = [&, app_finish = request.callbacks.on_finish](nlohmann::json& summary,
                                                                      const RunHistory* history) {
    summary.update({{"env", config.env},
                    {"env_kwargs", config.env_kwargs},
                    {"algo", config.algo},
                    {"num_envs", config.num_envs}});
    if (app_finish) app_finish(summary, history);
  };
  TrainingRun training(setup, config.run, callbacks);
  if (std::holds_alternative<Box>(make(config.env, config.env_kwargs)->action_space())) {
    return train<Eigen::VectorXf>(config, request.options.seed, training);
  }
  return train<int>(config, request.options.seed, training);
}

}  // namespace rl::app::lunar_lander
