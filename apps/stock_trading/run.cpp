// stock_trading: exercise 6 and final challenge 4, trading with RL.
//
// By default, the walk-forward on the S&P 500 since 1871 (walk_forward.hpp):
// DQN and PPO, five seeds each, trained per fold, selected on validation, and
// tested with every baseline on decades they never saw. The run folder gets
// config.yaml, folds/<fold>/<algo>/seed-<k>/ (each training run's own files),
// metrics.csv, trades.csv, equity.png, position.png, folds.png, policy.pt (the
// last fold's selected policy: observations [B, 7] -> positions [B]) and
// summary.json with the verdict.
//
// --eval-only --policy FILE backtests a position policy on any price file
// (--kw data=FILE start=DATE end=DATE); --env WorkshopStockTrading-v0 trains
// DQN on the workshop's own env (workshop_env.hpp).

#include "apps/stock_trading/run.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cmath>

#include "agents/torch_runtime.hpp"
#include "apps/stock_trading/position_policy.hpp"
#include "apps/stock_trading/run_config.hpp"
#include "apps/stock_trading/trading_report.hpp"
#include "apps/stock_trading/walk_forward.hpp"
#include "apps/stock_trading/workshop_env.hpp"
#include "rl/files.hpp"
#include "rl/interrupt.hpp"
#include "rl/stats.hpp"

namespace rl::app::stock_trading {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::vector<std::string> baseline_names() {
  std::vector<std::string> names;
  for (const auto& baseline : trading_baselines()) names.push_back(baseline.name);
  return names;
}

/// What the series says about its own gaps, in words for summary.json.
json data_notes(const MarketSeries& series) {
  json notes = json::array();
  const auto price_only = series.price_only_periods();
  if (!price_only.empty()) {
    notes.push_back(fmt::format(
        "{} has no dividend for {} periods (from {}): their total return is the price return "
        "alone, which understates it by about the dividend yield.",
        series.source, price_only.size(), series.dates[price_only.front()].text()));
  }
  notes.push_back(series.layout == MarketSeries::Layout::kShillerMonthly
                      ? "Sharpe and Sortino ratios are over the Long Interest Rate column / 12, "
                        "the last known rate carried into months without one."
                      : "The file has no interest rate: Sharpe and Sortino ratios are over a "
                        "risk-free return of 0.");
  return notes;
}

void print_table(const json& summary, const std::vector<std::string>& names) {
  std::printf("\n%-16s %9s %8s %8s %9s %9s\n", "strategy", "CAGR %", "Sharpe", "Sortino",
              "max DD %", "turnover");
  // A statistic without a meaning (cash's Sharpe ratio) is null: "-".
  auto cell = [](const json& v, double scale, int width, int digits) {
    return v.is_number() ? fmt::format("{:{}.{}f}", v.get<double>() * scale, width, digits)
                         : fmt::format("{:>{}}", "-", width);
  };
  for (const auto& name : names) {
    if (!summary.contains(name)) continue;
    const json& m = summary.at(name);
    std::printf("%-16s %s %s %s %s %s\n", name.c_str(), cell(m["cagr"], 100, 9, 2).c_str(),
                cell(m["sharpe"], 1, 8, 2).c_str(), cell(m["sortino"], 1, 8, 2).c_str(),
                cell(m["max_drawdown"], 100, 9, 1).c_str(), cell(m["turnover"], 1, 9, 2).c_str());
  }
  std::printf("\n%s\n", summary.value("finding", summary.at("verdict")).get<std::string>().c_str());
}

/// The walk-forward's strategies per fold: "agent" (the best validation score
/// of every algorithm and seed), each algorithm's best seed, each seed.
std::vector<PeriodBacktests> fold_backtests(const WalkForward& walk, json& selection) {
  std::vector<PeriodBacktests> periods;
  selection = json::array();
  for (const auto& result : walk.results()) {
    PeriodBacktests period{result.fold.label, result.baselines};
    const TrainedPolicy* best = nullptr;
    json chosen = {{"fold", result.fold.label}};
    for (const auto& [algo, runs] : result.runs) {
      const TrainedPolicy* best_seed = nullptr;
      for (const auto& run : runs) {
        period.strategies[fmt::format("{}_seed_{}", algo, run.seed)] = run.test;
        if (!best_seed || run.validation_log_growth > best_seed->validation_log_growth) {
          best_seed = &run;
        }
      }
      period.strategies[algo] = best_seed->test;
      chosen[algo] = {{"seed", best_seed->seed},
                      {"validation_log_growth", best_seed->validation_log_growth}};
      if (!best || best_seed->validation_log_growth > best->validation_log_growth) best = best_seed;
    }
    period.strategies["agent"] = best->test;
    chosen["agent"] = {{"algo", best->algo},
                       {"seed", best->seed},
                       {"validation_log_growth", best->validation_log_growth},
                       {"policy", best->positions_file.string()}};
    selection.push_back(chosen);
    periods.push_back(std::move(period));
  }
  return periods;
}

/// Each algorithm's seeds over all test periods: their statistics and spread.
json seed_spread(const WalkForward& walk, const RunConfig& config, const json& market) {
  json spread = json::object();
  for (const auto& algo : config.algo_list()) {
    json seeds = json::array();
    std::vector<double> sharpes, cagrs;
    int beats = 0;
    for (int k = 0; k < config.seeds; ++k) {
      std::vector<const Backtest*> parts;
      for (const auto& result : walk.results()) parts.push_back(&result.runs.at(algo)[k].test);
      const auto joined = join_backtests(parts, walk.series().periods_per_year());
      json entry = joined.performance.to_json();
      entry["seed"] = walk.results().front().runs.at(algo)[k].seed;
      seeds.push_back(entry);
      sharpes.push_back(joined.performance.sharpe);
      cagrs.push_back(joined.performance.cagr);
      beats += market["sharpe"].is_number() &&
               joined.performance.sharpe > market["sharpe"].get<double>();
    }
    // Over the seeds that have the statistic (a seed always in cash has no Sharpe ratio).
    const auto range = [](const std::vector<double>& all) {
      std::vector<double> v;
      for (double x : all) {
        if (std::isfinite(x)) v.push_back(x);
      }
      if (v.empty()) return json{{"mean", nullptr}, {"min", nullptr}, {"max", nullptr}};
      return json{{"mean", mean_std(v).mean},
                  {"min", *std::min_element(v.begin(), v.end())},
                  {"max", *std::max_element(v.begin(), v.end())}};
    };
    spread[algo] = {{"seeds", seeds},
                    {"sharpe", range(sharpes)},
                    {"cagr", range(cagrs)},
                    {"seeds_above_buy_and_hold_sharpe", beats}};
  }
  return spread;
}

/// Plain-words warnings on what the agent's test positions show.
json trading_warnings(const json& summary) {
  json warnings = json::array();
  const json& agent = summary.at("agent");
  const double in_market = agent.value("time_in_market", 0.0);
  const double years =
      summary.at("test_periods").get<double>() / summary.at("periods_per_year").get<double>();
  const double turnover = agent.value("turnover", 0.0);
  if (turnover * years <= 1.0 + 1e-9 && (in_market >= 1.0 - 1e-9 || in_market <= 1e-9)) {
    warnings.push_back(
        {{"code", "constant_position"},
         {"message",
          in_market > 0.5
              ? "the agent held the index all through the test periods: it learned the "
                "market's drift, no timing, and is buy-and-hold under another name. A "
                "risk_penalty in env_kwargs makes being out of a falling market pay."
              : "the agent stayed in cash all through the test periods: it learned that "
                "trading costs more than it earns. Check cost and the reward scale; PPO's "
                "ent_coef keeps it exploring longer."}});
  }
  return warnings;
}

/// The verdict, then each algorithm on its own and its seeds, in words.
std::string walk_forward_finding(const json& summary, const RunConfig& config) {
  std::string finding = summary.at("verdict").get<std::string>();
  const json& by_strategy = summary.at("sharpe_vs_buy_and_hold_by_strategy");
  for (const auto& algo : config.algo_list()) {
    const json& spread = summary.at("agents").at(algo);
    std::string upper = algo;
    for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    const json& sharpe = summary.at(algo).at("sharpe");
    finding += sharpe.is_number()
                   ? fmt::format(" {} alone (each fold's best validation seed): Sharpe {:.2f}",
                                 upper, sharpe.get<double>())
                   : fmt::format(
                         " {} alone (each fold's best validation seed) has no Sharpe "
                         "ratio: it stayed in cash",
                         upper);
    if (by_strategy.contains(algo)) {
      const json& d = by_strategy.at(algo);
      finding += fmt::format(", {:+.2f} [{:+.2f}, {:+.2f}] against buy-and-hold",
                             d.at("estimate").get<double>(), d.at("low").get<double>(),
                             d.at("high").get<double>());
    }
    const json& lowest = spread.at("sharpe").at("min");
    const json& highest = spread.at("sharpe").at("max");
    finding += fmt::format("; {} of its {} seeds have a higher test Sharpe than buy-and-hold",
                           spread.at("seeds_above_buy_and_hold_sharpe").get<int>(), config.seeds);
    finding += lowest.is_number() && highest.is_number()
                   ? fmt::format(" (seed Sharpes {:.2f} to {:.2f}).", lowest.get<double>(),
                                 highest.get<double>())
                   : ".";
  }
  return finding;
}

json walk_forward(const RunConfig& config, RunRequest request, const fs::path& run_dir) {
  // The folds' seeds and the bootstrap's come from the walk-forward's seed.
  request.options.seed =
      persisted_seed(request, run_dir, "walk_forward.json", "a stock_trading walk-forward");
  // interrupted.json marks a walk-forward stopped by Ctrl-C, as TrainingRun marks a run.
  const auto interrupted_file = run_dir / "interrupted.json";
  fs::remove(interrupted_file);
  WalkForward walk(config, run_dir, request.options.seed, request.quiet);
  if (!walk.run(request.stop_after)) {  // --stop-after, or an interrupt (checkpointed)
    const json stopped{
        {"stopped", true}, {"interrupted", interrupt_requested()}, {"resumable", true}};
    if (interrupt_requested()) write_json_file(interrupted_file, stopped);
    return stopped;
  }

  json selection;
  const auto periods = fold_backtests(walk, selection);
  ReportOptions options;
  options.title = "S&P 500 walk-forward";
  options.headline = {"agent"};
  for (const auto& algo : config.algo_list()) options.headline.push_back(algo);
  for (const auto& name : baseline_names()) options.headline.push_back(name);
  options.equity_lines = {"agent", "buy_and_hold", "ma_10", "momentum_12_1"};
  options.fold_bars = {"agent"};
  for (const auto& algo : config.algo_list()) options.fold_bars.push_back(algo);
  for (const char* name : {"buy_and_hold", "ma_10", "momentum_12_1", "random"}) {
    options.fold_bars.push_back(name);
  }
  options.bootstrap_block = config.bootstrap_block;
  options.bootstrap_resamples = config.bootstrap_resamples;
  options.seed = request.options.seed;
  options.plots = request.plots;
  json summary = write_trading_report(periods, walk.series(), options, run_dir);

  // The last fold's selected policy is the one a user would trade next.
  const fs::path last_policy = selection.back()["agent"]["policy"].get<std::string>();
  fs::copy_file(last_policy, run_dir / "policy.pt.tmp", fs::copy_options::overwrite_existing);
  fs::rename(run_dir / "policy.pt.tmp", run_dir / "policy.pt");
  if (request.video > 0) {
    // What the shipped policy did on the last test period, its one episode.
    summary["videos"] = walk.film_last_test(last_policy, run_dir / "videos").relative_to(run_dir);
  }

  std::int64_t env_steps = 0;
  double train_seconds = 0;
  std::vector<double> seed_growth;
  for (const auto& result : walk.results()) {
    for (const auto& [algo, runs] : result.runs) {
      for (const auto& run : runs) env_steps += run.env_steps, train_seconds += run.train_seconds;
    }
  }
  summary["selection"] = selection;
  summary["agents"] = seed_spread(walk, config, summary["buy_and_hold"]);
  for (const auto& [algo, spread] : summary["agents"].items()) {
    for (const auto& s : spread["seeds"])
      seed_growth.push_back(std::log1p(s["total_return"].get<double>()));
  }
  summary["notes"] = data_notes(walk.series());
  summary["data"] = walk.series().source;
  summary["sharpe_difference_vs_buy_and_hold"] = summary["sharpe_vs_buy_and_hold"]["estimate"];
  summary["finding"] = walk_forward_finding(summary, config);
  summary["algos"] = config.algo_list();
  summary["seeds"] = config.seeds;
  // The contract's keys: the agent's log growth over the test periods, its
  // spread over every algorithm's seeds, one "episode" per test period.
  summary["eval_mean_return"] = summary["agent_log_growth"];
  summary["eval_std_return"] = mean_std(seed_growth).std;
  summary["eval_episodes"] = periods.size();
  summary["env_steps"] = env_steps;
  summary["train_seconds"] = train_seconds;
  summary["seed"] = request.options.seed;
  summary["threads"] = config.threads;
  summary["warnings"] = trading_warnings(summary);
  if (!request.quiet) {
    for (const auto& warning : summary["warnings"]) {
      std::fprintf(stderr, "stock_trading: warning: %s\n",
                   warning["message"].get<std::string>().c_str());
    }
  }
  return summary;
}

json evaluate_policy(const RunConfig& config, const RunRequest& request, const fs::path& run_dir) {
  PositionPolicy policy(request.eval_policy);
  Kwargs kwargs = config.env_kwargs;
  kwargs["window"] = "0";
  const auto env = make_backtest_env(kwargs);
  PeriodBacktests period;
  period.strategies["agent"] = run_backtest(
      *env, [&](const Eigen::VectorXf& obs) { return policy(obs); }, request.options.seed);
  for (const auto& baseline : trading_baselines()) {
    period.strategies[baseline.name] = run_backtest(*env, baseline.rule, request.options.seed);
  }
  const auto& dates = period.strategies["agent"].dates;
  period.label = fmt::format("{}..{}", dates.front().text(), dates.back().text());
  ReportOptions options;
  options.title = fs::path(env->series().source).filename().string();
  options.headline = {"agent"};
  for (const auto& name : baseline_names()) options.headline.push_back(name);
  options.equity_lines = {"agent", "buy_and_hold", "ma_10", "momentum_12_1"};
  options.fold_bars = {"agent", "buy_and_hold", "ma_10", "momentum_12_1", "random"};
  options.bootstrap_block = config.bootstrap_block;
  options.bootstrap_resamples = config.bootstrap_resamples;
  options.seed = request.options.seed;
  options.plots = request.plots;
  json summary = write_trading_report({period}, env->series(), options, run_dir);
  summary["policy"] = request.eval_policy;
  summary["data"] = env->series().source;
  summary["notes"] = data_notes(env->series());
  summary["eval_mean_return"] = summary["agent_log_growth"];
  summary["eval_std_return"] = 0.0;
  summary["eval_episodes"] = 1;
  summary["env_steps"] = 0;
  summary["train_seconds"] = 0.0;
  summary["seed"] = request.options.seed;
  summary["warnings"] = json::array();
  return summary;
}

}  // namespace

nlohmann::json run(const RunRequest& request) {
  RunConfig config;
  Config binder("stock_trading");
  config.bind(binder);
  load_run_config(binder, request, "walk_forward", shipped_configs(), config.env,
                  config.env_kwargs);
  config.validate();
  if (!request.eval_policy.empty() && config.workshop_env()) {
    throw std::invalid_argument(
        "--eval-only backtests StockTrading-v0 policies, not the workshop env's");
  }
  if (request.eval_policy.empty() && !config.workshop_env()) config.validate_walk_forward();
  if (request.dry_run) {
    return dry_run_summary(binder, {"sharpe_difference_vs_buy_and_hold", "agent_log_growth",
                                    "path_42_final_value", "fresh_mean_final_value"});
  }
  set_torch_threads(config.threads);
  const RunFolder folder = open_run_dir(request, "stock_trading", binder);
  const auto& run_dir = folder.path;

  json summary;
  if (config.workshop_env()) {
    summary = workshop_env_run(config, request, run_dir);
  } else if (!request.eval_policy.empty()) {
    summary = evaluate_policy(config, request, run_dir);
  } else {
    summary = walk_forward(config, request, run_dir);
  }
  if (summary.value("stopped", false)) return summary;
  summary["env"] = config.env;
  summary["env_kwargs"] = config.env_kwargs;
  if (request.callbacks.on_finish) request.callbacks.on_finish(summary, nullptr);
  write_json_file(run_dir / "summary.json", summary);
  if (!request.quiet && !config.workshop_env()) {
    std::vector<std::string> names = {"agent"};
    if (request.eval_policy.empty()) {
      for (const auto& algo : config.algo_list()) names.push_back(algo);
    }
    for (const auto& name : baseline_names()) names.push_back(name);
    print_table(summary, names);
    std::printf("stock_trading: wrote %s\n", run_dir.c_str());
  }
  return summary;
}

}  // namespace rl::app::stock_trading
