// multi_agent: the workshop's bonus exercise, cooperative multi-agent RL.
//
// Independent Q-learners (one Q-table per agent) on CoopGoal-v0, trained with
// the team reward (all paid only when all stand on the goal together) and
// with individual rewards (each paid for its own arrival), `seeds` seeds each.
// Every training run has its own folder (team/seed-<k>/, individual/seed-<k>/:
// progress.csv, TensorBoard events, q_tables.txt, summary.json). The final
// greedy policies are then played for eval_episodes episodes, counting how
// often the agents stand on the goal together (the task) and how often each
// one gets there at all. The run folder gets learning.png (the training
// success rate, mean over seeds with the range of seeds as a band) and
// summary.json: per reward, the together rate's interquartile mean over seeds
// with its 95 % stratified-bootstrap interval, the arrival rates, and the
// finding in words.

#include "apps/multi_agent/run.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "agents/training/iql_trainee.hpp"
#include "envs/multi_agent/coop_goal.hpp"
#include "envs/registry.hpp"
#include "rl/files.hpp"
#include "rl/plot.hpp"
#include "rl/robust_stats.hpp"
#include "rl/stats.hpp"

namespace rl::app::multi_agent {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct RunConfig {
  std::string env = "CoopGoal-v0";
  Kwargs env_kwargs;
  IqlConfig iql;
  int seeds = 5;
  int plot_window = 200;  ///< training episodes in the learning curves' moving mean
  TrainingRunConfig run;

  RunConfig() { run.eval_episodes = 1000; }
  void bind(Config& binder) {
    binder.bind("env", &env, "CoopGoal-v0");
    binder.bind("env_kwargs", &env_kwargs, "environment keywords (reward is set per comparison)");
    iql.bind(binder);
    binder.bind("seeds", &seeds, "training seeds per reward: seed, seed + 1, ...");
    binder.bind("plot_window", &plot_window, "episodes in the learning curves' moving mean");
    run.bind(binder);
  }
  void validate() const {
    if (env != "CoopGoal-v0") {
      throw std::invalid_argument("env: multi_agent trains on CoopGoal-v0, not " + env);
    }
    if (env_kwargs.count("reward")) {
      throw std::invalid_argument("env_kwargs.reward: the run compares both rewards itself");
    }
    if (seeds < 1) throw std::invalid_argument("seeds must be at least 1");
    if (plot_window < 1) throw std::invalid_argument("plot_window must be at least 1");
    iql.validate();
    run.validate();
  }
};

/// How the final greedy policy of one run plays.
struct Played {
  double together = 0;          ///< share of episodes ending with all agents on the goal
  std::vector<double> arrives;  ///< per agent: share of episodes it stood on the goal at all
  double mean_length = 0;
};

Played play_policy(const RunConfig& config, const Kwargs& kwargs, const fs::path& tables,
                   std::uint64_t seed) {
  auto made = make_multi_agent(config.env, kwargs);
  auto& env = dynamic_cast<CoopGoal&>(*made);
  const auto obs_size = env.observation_space().size();
  IndependentQLearning agent(env.num_agents(), env.action_space().n, obs_size, config.iql, seed);
  std::istringstream text(read_text_file(tables));
  agent.load_tables(text);
  Rng ties(derive_seed(seed, "evaluation ties"));
  Played played;
  played.arrives.assign(static_cast<std::size_t>(env.num_agents()), 0.0);
  std::vector<int> actions(static_cast<std::size_t>(env.num_agents()));
  const int episodes = config.run.eval_episodes;
  for (int e = 0; e < episodes; ++e) {
    env.reset(derive_seed(seed, "evaluation") + static_cast<std::uint64_t>(e));
    std::vector<bool> arrived(actions.size(), false);
    MultiAgentStepStatus status;
    int length = 0;
    while (!status.done()) {
      for (std::size_t i = 0; i < actions.size(); ++i) {
        actions[i] = agent.greedy(
            static_cast<int>(i), env.observations().row(static_cast<Eigen::Index>(i)).data(), ties);
      }
      status = env.step(actions);
      ++length;
      for (std::size_t i = 0; i < actions.size(); ++i) {
        arrived[i] = arrived[i] || env.positions()[i] == env.goal();
      }
    }
    played.together += status.terminated;
    played.mean_length += length;
    for (std::size_t i = 0; i < arrived.size(); ++i) played.arrives[i] += arrived[i];
  }
  played.together /= episodes;
  played.mean_length /= episodes;
  for (double& a : played.arrives) a /= episodes;
  return played;
}

/// The training success rate, as a moving mean over `window` episodes.
std::vector<double> learning_curve(const std::vector<double>& successes, int window) {
  return moving_mean(successes, static_cast<std::size_t>(window));
}

}  // namespace

nlohmann::json run(const RunRequest& request) {
  RunConfig config;
  Config binder("multi_agent");
  config.bind(binder);
  load_run_config(binder, request, "workshop", shipped_configs(), config.env, config.env_kwargs);
  config.validate();
  if (request.dry_run) return dry_run_summary(binder);
  const auto run_dir = open_run_dir(request, "multi_agent", binder);

  json conditions = json::object();
  LinePlot curves{fmt::format("CoopGoal-v0, independent Q-learning: together on the goal in "
                              "training (mean of {} episodes)",
                              config.plot_window),
                  "training episodes (thousands)",
                  "share of episodes",
                  {}};
  const char* styles[] = {"b2", "r2"};
  std::int64_t env_steps = 0;
  double train_seconds = 0;
  int style = 0;
  for (const std::string reward : {"team", "individual"}) {
    Kwargs kwargs = config.env_kwargs;
    kwargs["reward"] = reward;
    std::vector<double> together, arrive_both, lengths;
    std::vector<std::vector<double>> seed_curves;
    for (int k = 0; k < config.seeds; ++k) {
      const std::uint64_t seed = request.options.seed + static_cast<std::uint64_t>(k);
      const fs::path dir = run_dir / reward / fmt::format("seed-{}", seed);
      auto probe = make_multi_agent(config.env, kwargs);
      IndependentQLearning agent(probe->num_agents(), probe->action_space().n,
                                 probe->observation_space().size(), config.iql, seed);
      IqlTrainee trainee(agent, [&] { return make_multi_agent(config.env, kwargs); });
      RunSetup setup;
      setup.app = "multi_agent";
      setup.title = "CoopGoal-v0 IQL " + reward;
      setup.run_dir = dir;
      setup.seed = seed;
      setup.quiet = true;
      setup.plots = false;
      setup.returns_plot = false;
      fs::create_directories(dir);
      TrainingRun training(setup, config.run);
      const json summary = training.train(trainee);
      env_steps += summary.at("env_steps").get<std::int64_t>();
      train_seconds += summary.at("train_seconds").get<double>();
      const Played played = play_policy(config, kwargs, dir / trainee.policy_file_name(), seed);
      together.push_back(played.together);
      arrive_both.push_back(*std::min_element(played.arrives.begin(), played.arrives.end()));
      lengths.push_back(played.mean_length);
      seed_curves.push_back(learning_curve(trainee.successes(), config.plot_window));
      if (!request.quiet) {
        std::fprintf(
            stderr,
            "multi_agent: %s reward, seed %llu: together %.3f, each arrives %.3f (%.1f s)\n",
            reward.c_str(), static_cast<unsigned long long>(seed), played.together,
            arrive_both.back(), summary.at("train_seconds").get<double>());
      }
    }
    Rng rng(derive_seed(request.options.seed, "bootstrap " + reward));
    const Interval iqm = iqm_interval({together}, rng);
    conditions[reward] = {
        {"together",
         {{"iqm", iqm.estimate}, {"low", iqm.low}, {"high", iqm.high}, {"seeds", together}}},
        {"every_agent_arrives", arrive_both},
        {"mean_length", lengths}};
    // Mean over seeds with the seeds' range as a band.
    std::vector<double> x, mean, low, high;
    for (std::size_t e = 0; e < seed_curves.front().size(); ++e) {
      double sum = 0, lo = 1, hi = 0;
      for (const auto& curve : seed_curves)
        sum += curve[e], lo = std::min(lo, curve[e]), hi = std::max(hi, curve[e]);
      x.push_back(static_cast<double>(e + 1) / 1000.0);
      mean.push_back(sum / static_cast<double>(seed_curves.size()));
      low.push_back(lo);
      high.push_back(hi);
    }
    const std::string pen = styles[style++];
    curves.series.push_back({reward + " reward (mean of seeds)", x, mean, pen});
    curves.series.push_back({"", x, low, pen.substr(0, 1) + "1:"});
    curves.series.push_back({"", x, high, pen.substr(0, 1) + "1:"});
  }
  if (request.plots) save_line_plot(run_dir / "learning.png", curves);

  const json& team = conditions["team"];
  const json& individual = conditions["individual"];
  const auto mean_of = [](const json& values) {
    return mean_std(values.get<std::vector<double>>()).mean;
  };
  json summary = {
      {"env", config.env},
      {"env_kwargs", config.env_kwargs},
      {"algo", "independent_q_learning"},
      {"conditions", conditions},
      {"finding",
       fmt::format(
           "With the team reward the agents stand on the goal together in {:.1f} % of greedy "
           "episodes (IQM over {} seeds, 95 % interval [{:.1f}, {:.1f}]). With individual rewards "
           "each agent learns to reach the goal ({:.1f} % of episodes see both arrive, on "
           "average), but together only {:.1f} % [{:.1f}, {:.1f}]: paid for its own arrival, "
           "neither waits for the other.",
           100 * team["together"]["iqm"].get<double>(), config.seeds,
           100 * team["together"]["low"].get<double>(),
           100 * team["together"]["high"].get<double>(),
           100 * mean_of(individual["every_agent_arrives"]),
           100 * individual["together"]["iqm"].get<double>(),
           100 * individual["together"]["low"].get<double>(),
           100 * individual["together"]["high"].get<double>())},
      {"team_together_iqm", team["together"]["iqm"]},
      {"individual_together_iqm", individual["together"]["iqm"]},
      {"eval_mean_return", team["together"]["iqm"]},
      {"eval_std_return", mean_std(team["together"]["seeds"].get<std::vector<double>>()).std},
      {"eval_episodes", config.run.eval_episodes},
      {"env_steps", env_steps},
      {"train_seconds", train_seconds},
      {"seed", request.options.seed},
      {"seeds", config.seeds},
      {"threads", 1},
      {"warnings", json::array()}};
  if (request.callbacks.on_finish) request.callbacks.on_finish(summary, nullptr);
  write_json_file(run_dir / "summary.json", summary);
  if (!request.quiet) {
    std::printf("%s\nmulti_agent: wrote %s\n", summary["finding"].get<std::string>().c_str(),
                run_dir.c_str());
  }
  return summary;
}

}  // namespace rl::app::multi_agent
