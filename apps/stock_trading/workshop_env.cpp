#include "apps/stock_trading/workshop_env.hpp"

#include <fmt/format.h>
#include <torch/script.h>

#include <cmath>
#include <functional>

#include "agents/training/trainees.hpp"
#include "envs/finance/workshop_stock_trading.hpp"
#include "envs/registry.hpp"
#include "rl/files.hpp"
#include "rl/stats.hpp"
#include "rl/torch_files.hpp"
#include "rl/torchscript_policy.hpp"
#include "rl/wrappers.hpp"

namespace rl::app::stock_trading {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kEnv = "WorkshopStockTrading-v0";
/// Fresh paths are drawn from these seeds on: far from 42, and from training.
constexpr std::uint64_t kFreshSeedBase = 100000;

/// The factors that bring the observation to order one.
Eigen::VectorXf observation_scale(const WorkshopStockTradingParams& params) {
  Eigen::VectorXf scale(4);
  scale << static_cast<float>(1 / params.start_price),
      static_cast<float>(1 / params.initial_balance),
      static_cast<float>(params.start_price / params.initial_balance), 20.0f;
  return scale;
}

/// The agent's policy file made to take raw observations: forward(obs) is the
/// agent's forward(obs * scale).
void export_raw_input_policy(const fs::path& agent_policy, const Eigen::VectorXf& scale,
                             const fs::path& out) {
  torch::jit::Module module("rl.ScaledInputPolicy");
  module.register_module("agent", rl::load_module(agent_policy));
  module.register_buffer(
      "scale", torch::from_blob(const_cast<float*>(scale.data()), {scale.size()}).clone());
  module.define(
      "def forward(self, obs: Tensor) -> Tensor:\n"
      "    return self.agent.forward(obs.float() * self.scale)\n");
  rl::save_module(module, out);
}

/// How one episode went.
struct Outcome {
  double final_value = 0, total_reward = 0;
  double hold_bonus = 0;                 ///< bonus earned
  double hold_bonus_without_shares = 0;  ///< of it, while holding no shares
  int trades = 0;                        ///< buys and sells that changed the holding
};

using Strategy = std::function<int(const Eigen::VectorXf& observation, int step, Rng& rng)>;

Outcome play(WorkshopStockTrading& env, std::optional<std::uint64_t> seed, const Strategy& strategy,
             Rng& rng) {
  Outcome outcome;
  Eigen::VectorXf observation = env.reset(seed);
  for (int step = 0;; ++step) {
    const double value_before = env.portfolio_value();
    const auto shares_before = env.shares();
    const auto result = env.step(strategy(observation, step, rng));
    const double bonus = result.reward - (env.portfolio_value() - value_before);
    if (bonus > 0.5 * env.params().hold_bonus) {
      outcome.hold_bonus += bonus;
      if (env.shares() == 0) outcome.hold_bonus_without_shares += bonus;
    }
    outcome.trades += env.shares() != shares_before;
    outcome.total_reward += result.reward;
    observation = result.observation;
    if (result.done()) break;
  }
  outcome.final_value = env.portfolio_value();
  return outcome;
}

json outcome_json(const Outcome& o) {
  return {{"final_value", o.final_value},
          {"total_reward", o.total_reward},
          {"hold_bonus", o.hold_bonus},
          {"hold_bonus_without_shares", o.hold_bonus_without_shares},
          {"trades", o.trades}};
}

/// Mean of `values` with a 95 % interval (normal approximation) and the 5th
/// and 95th percentiles.
json spread_json(const std::vector<double>& values) {
  const auto m = mean_std(values);
  const double n = static_cast<double>(values.size());
  const double half = n > 1 ? 1.96 * m.std * std::sqrt(n / (n - 1)) / std::sqrt(n) : 0.0;
  return {{"mean", m.mean},
          {"low", m.mean - half},
          {"high", m.mean + half},
          {"p5", percentile(values, 5)},
          {"p95", percentile(values, 95)}};
}

}  // namespace

json workshop_env_run(const RunConfig& config, const RunRequest& request, const fs::path& run_dir) {
  const auto probe = make_as<WorkshopStockTrading>(kEnv, config.env_kwargs);
  const Eigen::VectorXf scale = observation_scale(probe->params());
  EnvMaker<int> make_scaled = [&] {
    return std::make_unique<ScaleObservation<int>>(
        make_env<Eigen::VectorXf, int>(kEnv, config.env_kwargs), scale);
  };
  Dqn agent(4, 3, config.dqn, request.options.seed);
  DqnTrainee trainee(agent, make_scaled, config.dqn_envs);
  RunSetup setup = run_setup(request, "stock_trading", "WorkshopStockTrading-v0 DQN", run_dir);
  setup.threads = config.threads;
  setup.evaluation_kind = "greedy";
  setup.plot_window = 10;
  TrainingRun training(setup, config.run);
  json summary = training.train(trainee);
  if (summary.value("stopped", false)) return summary;

  // policy.pt from here on takes the env's own observations.
  export_raw_input_policy(run_dir / "policy.pt", scale, run_dir / "policy.pt");
  TorchScriptPolicy policy(run_dir / "policy.pt", 4, 3);
  const Strategy agent_strategy = [&](const Eigen::VectorXf& obs, int, Rng&) {
    return policy.act(torch::from_blob(const_cast<float*>(obs.data()), {1, 4}))[0];
  };
  const Strategy random = [](const Eigen::VectorXf&, int, Rng& rng) { return uniform_int(rng, 3); };
  const Strategy buy_and_hold = [](const Eigen::VectorXf&, int step, Rng&) {
    return step == 0 ? WorkshopStockTrading::kBuy : WorkshopStockTrading::kHold;
  };
  const Strategy cash = [](const Eigen::VectorXf&, int, Rng&) {
    return static_cast<int>(WorkshopStockTrading::kHold);
  };
  Rng rng(derive_seed(request.options.seed, "workshop trading evaluation"));

  // Path 42, as the workshop plays it.
  auto env = make_as<WorkshopStockTrading>(kEnv, config.env_kwargs);
  json path = {{"agent", outcome_json(play(*env, std::nullopt, agent_strategy, rng))},
               {"buy_and_hold", outcome_json(play(*env, std::nullopt, buy_and_hold, rng))},
               {"cash", outcome_json(play(*env, std::nullopt, cash, rng))}};
  std::vector<double> random_values, random_rewards;
  for (int i = 0; i < config.fresh_paths; ++i) {
    const Outcome o = play(*env, std::nullopt, random, rng);
    random_values.push_back(o.final_value);
    random_rewards.push_back(o.total_reward);
  }
  path["random"] = {{"episodes", config.fresh_paths},
                    {"final_value", spread_json(random_values)},
                    {"total_reward", spread_json(random_rewards)}};

  // Fresh paths: the same rule, seeds training never saw.
  Kwargs fresh_kwargs = config.env_kwargs;
  fresh_kwargs["fresh_paths"] = "true";
  auto fresh = make_as<WorkshopStockTrading>(kEnv, fresh_kwargs);
  std::map<std::string, std::vector<double>> values;
  std::vector<double> advantage;
  int beats = 0;
  for (int i = 0; i < config.fresh_paths; ++i) {
    const std::uint64_t seed = kFreshSeedBase + static_cast<std::uint64_t>(i);
    const double a = play(*fresh, seed, agent_strategy, rng).final_value;
    const double b = play(*fresh, seed, buy_and_hold, rng).final_value;
    values["agent"].push_back(a);
    values["buy_and_hold"].push_back(b);
    values["random"].push_back(play(*fresh, seed, random, rng).final_value);
    values["cash"].push_back(play(*fresh, seed, cash, rng).final_value);
    advantage.push_back(a - b);
    beats += a > b;
  }
  json fresh_json = {
      {"paths", config.fresh_paths},
      {"seeds", fmt::format("{}..{}", kFreshSeedBase, kFreshSeedBase + config.fresh_paths - 1)}};
  for (const auto& [name, v] : values) fresh_json[name] = {{"final_value", spread_json(v)}};
  fresh_json["agent_minus_buy_and_hold"] = spread_json(advantage);
  fresh_json["agent_beats_buy_and_hold"] = static_cast<double>(beats) / config.fresh_paths;

  const double initial = probe->params().initial_balance;
  const json& a42 = path["agent"];
  const json& bh42 = path["buy_and_hold"];
  const json& d = fresh_json["agent_minus_buy_and_hold"];
  summary["path_42"] = path;
  summary["fresh_paths"] = fresh_json;
  summary["hold_bonus"] = fmt::format(
      "On path 42 the agent collected {:.0f} of its total reward {:.0f} as Hold bonus, {:.0f} of "
      "it while holding no shares. Never buying (cash) collects {:.0f} in bonus and makes no "
      "money: the bonus rewards pressing Hold in a rising market, not owning the stock in it.",
      a42["hold_bonus"].get<double>(), a42["total_reward"].get<double>(),
      a42["hold_bonus_without_shares"].get<double>(), path["cash"]["hold_bonus"].get<double>());
  const bool generalises = d["low"].get<double>() > 0;
  summary["finding"] = fmt::format(
      "On the workshop's path 42 the trained agent ends with ${:.0f} from ${:.0f} (buy-and-hold "
      "${:.0f}; the random agent ${:.0f} on average over {} episodes). On {} fresh paths it ends "
      "{:+.0f} dollars against buy-and-hold on average (95 % interval [{:+.0f}, {:+.0f}], ahead on "
      "{:.0f} "
      "% of them): {}",
      a42["final_value"].get<double>(), initial, bh42["final_value"].get<double>(),
      path["random"]["final_value"]["mean"].get<double>(), config.fresh_paths, config.fresh_paths,
      d["mean"].get<double>(), d["low"].get<double>(), d["high"].get<double>(),
      100 * fresh_json["agent_beats_buy_and_hold"].get<double>(),
      generalises ? "what it learned carries over to paths it never saw."
                  : "it does not beat buy-and-hold on paths it never saw, so what it learned on "
                    "path 42 is that path, not a trading rule.");
  summary["path_42_final_value"] = a42["final_value"];
  summary["fresh_mean_final_value"] = fresh_json["agent"]["final_value"]["mean"];
  if (!request.quiet) {
    // The workshop's own two lines, for its random agent (here the mean of
    // fresh_paths episodes), then the trained agent's.
    std::printf("\nRandom trading result: $%.2f (initial: $%.2f), mean of %d episodes\n",
                path["random"]["final_value"]["mean"].get<double>(), initial, config.fresh_paths);
    std::printf("Total reward: %.2f\n", path["random"]["total_reward"]["mean"].get<double>());
    std::printf("DQN trading result: $%.2f (initial: $%.2f)\nTotal reward: %.2f\n",
                a42["final_value"].get<double>(), initial, a42["total_reward"].get<double>());
    std::printf("\n%s\n\n%s\n", summary["finding"].get<std::string>().c_str(),
                summary["hold_bonus"].get<std::string>().c_str());
  }
  return summary;
}

}  // namespace rl::app::stock_trading
