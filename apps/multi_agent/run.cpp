// multi_agent: the workshop's bonus exercise, cooperative multi-agent RL.
//
// compare: algorithms runs the deep learners on any multi-agent env
// (apps/multi_agent/algorithms.hpp). The other comparisons train independent
// Q-learners (one Q-table per agent) on CoopGoal-v0, `seeds` seeds per
// condition, as `compare` says:
//   reward         the team reward (all paid only when all stand on the goal
//                  together) against individual rewards (each paid for its
//                  own arrival): "compare individual and team rewards";
//   communication  on the partially observable task (only agent_0 sees the
//                  goal), without and with a message channel (`messages`;
//                  envs/multi_agent/message_channel.hpp): "experiment
//                  with communication protocols". Whether the channel is used
//                  is measured: the mutual information between agent_0's
//                  messages and the goal's and agent_1's cells (what the
//                  listener needs to know), in bits, beside the same estimate
//                  with the messages shuffled (its bias).
// Every training run has its own folder (<condition>/seed-<k>/: progress.csv,
// TensorBoard events, q_tables.txt, summary.json). The final greedy policies
// are played for eval_episodes episodes, counting how often the agents stand
// on the goal together (the task) and how often each gets there at all. The
// run folder gets learning.png (the training success rate, mean over seeds
// with their range as a band) and summary.json: per condition, the together
// rate's interquartile mean over seeds with its 95 % stratified-bootstrap
// interval, and the finding in words.

#include "apps/multi_agent/run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <optional>

#include "agents/training/iql_trainee.hpp"
#include "apps/multi_agent/algorithms.hpp"
#include "apps/multi_agent/episode.hpp"
#include "apps/multi_agent/run_config.hpp"
#include "apps/multi_agent/seed_interval.hpp"
#include "envs/multi_agent/coop_goal.hpp"
#include "envs/multi_agent/message_channel.hpp"
#include "envs/registry.hpp"
#include "rl/files.hpp"
#include "rl/plot.hpp"
#include "rl/render/record_video.hpp"
#include "rl/robust_stats.hpp"
#include "rl/stats.hpp"

namespace rl::app::multi_agent {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

/// One arm of the comparison.
struct Condition {
  std::string name;
  Kwargs kwargs;
  int messages = 0;  ///< 0: no channel
};

std::vector<Condition> conditions_of(const RunConfig& config) {
  Kwargs team = config.env_kwargs, individual = config.env_kwargs;
  team["reward"] = "team";
  individual["reward"] = "individual";
  if (config.compare == "reward") return {{"team", team, 0}, {"individual", individual, 0}};
  team["partial"] = "true";
  return {{"no_channel", team, 0}, {"channel", team, config.messages}};
}

std::unique_ptr<MultiAgentEnv> make_condition_env(const RunConfig& config, const Condition& c) {
  auto env = make_multi_agent(config.env, c.kwargs);
  if (c.messages == 0) return env;
  return std::make_unique<MessageChannel>(std::move(env), c.messages);
}

/// How the final greedy policy of one run plays.
struct Played {
  double together = 0;             ///< share of episodes ending with all agents on the goal
  double every_agent_arrives = 0;  ///< share of episodes in which each stood on the goal at all
  double mean_length = 0;
  /// With a channel: I(agent_0's message; the goal's and agent_1's cells), in
  /// bits, and the same with the messages shuffled (the estimate's bias).
  double message_bits = 0, shuffled_bits = 0;
  bool first_together = false;  ///< the first episode's end, for its sheet's title
  int first_length = 0;
};

/// The plug-in mutual information of the two values of `pairs`, in bits.
double mutual_information(const std::vector<std::pair<int, int>>& pairs) {
  std::map<std::pair<int, int>, double> joint;
  for (const auto& p : pairs) joint[p] += 1;
  double total = 0;
  std::map<int, double> first, second;
  for (const auto& [pair, n] : joint) first[pair.first] += n, second[pair.second] += n, total += n;
  double bits = 0;
  for (const auto& [pair, n] : joint) {
    bits += n / total * std::log2(n * total / (first[pair.first] * second[pair.second]));
  }
  return bits;
}

/// `film`, when given, gets the first episode's frames; `recorder`, when
/// given, films the episodes it is asked for.
Played play_policy(const RunConfig& config, const Condition& condition, const fs::path& tables,
                   std::uint64_t seed, EpisodeFilm* film = nullptr,
                   EpisodeRecorder* recorder = nullptr) {
  auto env = make_condition_env(config, condition);
  auto* channel = dynamic_cast<MessageChannel*>(env.get());
  const auto& task = dynamic_cast<const CoopGoal&>(channel ? channel->inner() : *env);
  IndependentQLearning agent(env->num_agents(), env->action_space().n,
                             env->observation_space().size(), config.iql, seed);
  std::istringstream text(read_text_file(tables));
  agent.load_tables(text);
  Rng ties(derive_seed(seed, "evaluation ties"));
  Played played;
  std::vector<std::pair<int, int>> pairs;  ///< (agent_0's message, goal and listener cells)
  std::vector<int> actions(static_cast<std::size_t>(env->num_agents()));
  const int episodes = config.run.eval_episodes;
  for (int e = 0; e < episodes; ++e) {
    env->reset(derive_seed(seed, "evaluation") + static_cast<std::uint64_t>(e));
    EpisodeFilm* filming = e == 0 ? film : nullptr;
    if (filming) film_step(*filming, *env);
    if (recorder) recorder->start(*env);
    std::vector<bool> arrived(actions.size(), false);
    MultiAgentStepStatus status;
    int length = 0;
    while (!status.done()) {
      for (std::size_t i = 0; i < actions.size(); ++i) {
        actions[i] =
            agent.greedy(static_cast<int>(i),
                         env->observations().row(static_cast<Eigen::Index>(i)).data(), ties);
      }
      status = env->step(actions);
      if (filming) film_step(*filming, *env);
      if (recorder) recorder->step(*env, status.done());
      ++length;
      for (std::size_t i = 0; i < actions.size(); ++i) {
        arrived[i] = arrived[i] || task.positions()[i] == task.goal();
      }
      // What the listener needs: where the goal is, from where it stands.
      if (channel) {
        pairs.emplace_back(channel->last_messages()[0],
                           task.goal() * task.rows() * task.cols() + task.positions()[1]);
      }
    }
    if (e == 0) played.first_together = status.terminated, played.first_length = length;
    played.together += status.terminated;
    played.mean_length += length;
    played.every_agent_arrives +=
        std::all_of(arrived.begin(), arrived.end(), [](bool a) { return a; });
  }
  played.together /= episodes;
  played.mean_length /= episodes;
  played.every_agent_arrives /= episodes;
  if (channel) {
    played.message_bits = mutual_information(pairs);
    // The plug-in estimate is biased up with many cells: the same estimate
    // with the messages shuffled among the steps measures that bias.
    std::vector<int> messages;
    for (const auto& p : pairs) messages.push_back(p.first);
    Rng shuffle_rng(derive_seed(seed, "shuffled messages"));
    std::shuffle(messages.begin(), messages.end(), shuffle_rng);
    for (std::size_t k = 0; k < pairs.size(); ++k) pairs[k].first = messages[k];
    played.shuffled_bits = mutual_information(pairs);
  }
  return played;
}

std::string percent_interval(const json& together) {
  return fmt::format("{:.1f} % [{:.1f}, {:.1f}]", 100 * together["iqm"].get<double>(),
                     100 * together["low"].get<double>(), 100 * together["high"].get<double>());
}

std::string finding(const RunConfig& config, const json& conditions) {
  const auto mean_of = [](const json& values) {
    return mean_std(values.get<std::vector<double>>()).mean;
  };
  if (config.compare == "reward") {
    const json& team = conditions["team"];
    const json& individual = conditions["individual"];
    return fmt::format(
        "With the team reward the agents stand on the goal together in {} of greedy episodes "
        "(IQM over {} seeds, 95 % interval). With individual rewards each agent learns to reach "
        "the goal (both arrive in {:.1f} % of episodes, on average), but together only {}: paid "
        "for its own arrival, neither waits for the other.",
        percent_interval(team["together"]), config.seeds,
        100 * mean_of(individual["every_agent_arrives"]), percent_interval(individual["together"]));
  }
  const json& without = conditions["no_channel"];
  const json& with = conditions["channel"];
  const double bits = mean_of(with["message_bits"]);
  const double shuffled = mean_of(with["shuffled_message_bits"]);
  const double gain =
      with["together"]["iqm"].get<double>() - without["together"]["iqm"].get<double>();
  return fmt::format(
      "Only agent_0 sees the goal. Without a channel the agents stand on it together in {}; "
      "with {} messages, in {}. agent_0's messages carry {:.2f} bits (of at most {:.2f}) about "
      "where the goal is from where agent_1 stands, against {:.2f} for the same messages "
      "shuffled (the estimate's bias): {}",
      percent_interval(without["together"]), config.messages, percent_interval(with["together"]),
      bits, std::log2(config.messages), shuffled,
      gain > 0.05 && bits > 2 * shuffled + 0.05
          ? "the agents learned to use the channel, and it pays."
          : "the channel does not help these independent learners much; what its messages say "
            "is measured above.");
}

/// compare: reward or communication, tabular IQL on CoopGoal-v0.
json compare_tabular(const RunRequest& request, const RunConfig& config, const fs::path& run_dir) {
  json conditions = json::object();
  LinePlot curves{fmt::format("CoopGoal-v0, independent Q-learning: together on the goal in "
                              "training (mean of {} episodes; band: lowest to highest seed)",
                              config.plot_window),
                  "training episodes",
                  "share of episodes",
                  {}};
  std::int64_t env_steps = 0;
  double train_seconds = 0;
  std::size_t condition_index = 0;
  std::vector<std::string> videos;
  for (const Condition& condition : conditions_of(config)) {
    std::vector<double> together, every_arrives, lengths, bits, shuffled_bits;
    std::vector<std::vector<double>> seed_curves;
    for (int k = 0; k < config.seeds; ++k) {
      const std::uint64_t seed = request.options.seed + static_cast<std::uint64_t>(k);
      const fs::path dir = run_dir / condition.name / fmt::format("seed-{}", seed);
      const auto probe = make_condition_env(config, condition);
      if (config.compare == "communication" && probe->num_agents() < 2) {
        throw std::invalid_argument("compare: communication needs at least two agents");
      }
      IndependentQLearning agent(probe->num_agents(), probe->action_space().n,
                                 probe->observation_space().size(), config.iql, seed);
      IqlTrainee trainee(agent, [&] { return make_condition_env(config, condition); });
      RunSetup setup;
      setup.app = "multi_agent";
      setup.title = "CoopGoal-v0 IQL " + condition.name;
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
      EpisodeFilm film;
      const bool filmed = request.plots && k == 0;  // the first seed's first episode
      // --video films the first seed's first episodes.
      std::optional<EpisodeRecorder> recorder;
      VideoRecording recording{run_dir / condition.name / "videos", "evaluation", request.video};
      if (k == 0 && request.video > 0) recorder.emplace(recording);
      const Played played = play_policy(config, condition, dir / trainee.policy_file_name(), seed,
                                        filmed ? &film : nullptr, recorder ? &*recorder : nullptr);
      if (recorder) {
        recorder->close();
        for (auto& video : recording.record->relative_to(run_dir)) videos.push_back(video);
      }
      if (filmed) {
        film.write_sheet(
            run_dir / condition.name / "episode.png",
            fmt::format(
                "CoopGoal-v0 IQL, {}, seed {}: {} in {} steps", condition.name, seed,
                played.first_together ? "together on the goal" : "never together on the goal",
                played.first_length));
      }
      together.push_back(played.together);
      every_arrives.push_back(played.every_agent_arrives);
      lengths.push_back(played.mean_length);
      bits.push_back(played.message_bits);
      shuffled_bits.push_back(played.shuffled_bits);
      seed_curves.push_back(
          moving_mean(trainee.successes(), static_cast<std::size_t>(config.plot_window)));
      if (!request.quiet) {
        std::fprintf(
            stderr,
            "multi_agent: %s, seed %llu: together %.3f, every agent arrives %.3f (%.1f s)\n",
            condition.name.c_str(), static_cast<unsigned long long>(seed), played.together,
            played.every_agent_arrives, summary.at("train_seconds").get<double>());
      }
    }
    Rng rng(derive_seed(request.options.seed, "bootstrap " + condition.name));
    conditions[condition.name] = {{"together", seed_interval(together, rng)},
                                  {"every_agent_arrives", every_arrives},
                                  {"mean_length", lengths}};
    if (condition.messages > 0) {
      conditions[condition.name]["message_bits"] = bits;
      conditions[condition.name]["shuffled_message_bits"] = shuffled_bits;
    }
    std::vector<double> episodes(seed_curves.front().size());
    std::iota(episodes.begin(), episodes.end(), 1.0);
    add_seed_mean(curves, condition.name + " (mean of seeds)", episodes, seed_curves,
                  series_color(condition_index++));
  }
  if (request.plots) save_line_plot(run_dir / "learning.png", curves);

  const auto names = conditions_of(config);
  const json& first = conditions[names.front().name];
  json summary = {
      {"env", config.env},
      {"env_kwargs", config.env_kwargs},
      {"compare", config.compare},
      {"algo", "independent_q_learning"},
      {"conditions", conditions},
      {"finding", finding(config, conditions)},
      {"eval_mean_return", first["together"]["iqm"]},
      {"eval_std_return", mean_std(first["together"]["seeds"].get<std::vector<double>>()).std},
      {"eval_episodes", config.run.eval_episodes},
      {"env_steps", env_steps},
      {"train_seconds", train_seconds},
      {"seed", request.options.seed},
      {"seeds", config.seeds},
      {"threads", 1},
      {"warnings", json::array()},
      {"videos", videos}};
  for (const auto& condition : names) {
    summary[condition.name + "_together_iqm"] = conditions[condition.name]["together"]["iqm"];
  }
  return summary;
}

}  // namespace

nlohmann::json run(const RunRequest& request) {
  RunConfig config;
  Config binder("multi_agent");
  config.bind(binder);
  load_run_config(binder, request, "workshop", shipped_configs(), config.env, config.env_kwargs);
  config.validate();
  if (request.dry_run) {
    return dry_run_summary(
        binder, {"team_together_iqm", "individual_together_iqm", "channel_together_iqm",
                 "no_channel_together_iqm", "iql_return_iqm", "vdn_return_iqm", "qmix_return_iqm",
                 "mappo_return_iqm", "ippo_return_iqm"});
  }
  const RunFolder folder = open_run_dir(request, "multi_agent", binder);
  const auto& run_dir = folder.path;
  json summary;
  if (config.tabular()) {
    summary = compare_tabular(request, config, run_dir);
  } else {
    const auto seed = persisted_seed(request, run_dir, "multi_agent.json", "a multi_agent run");
    summary = compare_algorithms(request, config, run_dir, seed);
    if (summary.value("stopped", false)) return summary;
  }
  if (request.callbacks.on_finish) request.callbacks.on_finish(summary, nullptr);
  write_json_file(run_dir / "summary.json", summary);
  if (!request.quiet) {
    std::printf("%s\nmulti_agent: wrote %s\n", summary["finding"].get<std::string>().c_str(),
                run_dir.c_str());
  }
  return summary;
}

}  // namespace rl::app::multi_agent
