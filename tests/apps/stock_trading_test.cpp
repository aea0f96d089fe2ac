// stock_trading as a user runs it: the walk-forward's files, its selection on
// validation, its saved policy backtesting the same again, resuming a stopped
// run, the workshop env's run, and one-line errors for bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "tests/support/app_process.hpp"
#include "tests/support/interrupted_run.hpp"
#include "tests/support/scratch.hpp"
#include "tests/support/video_probe.hpp"

namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using rl::testing::read_json;
using rl::testing::run_command;

const std::string kStockTrading = STOCK_TRADING_BIN;
// Two test decades, two seeds, short runs: the protocol, not the result.
const std::string kSmall =
    " --set seeds=2 --set test_years=1990,2000 --set dqn.total_steps=3000"
    " --set dqn.learning_starts=500 --set ppo.total_steps=4000 --set check.every=1000"
    " --set bootstrap_resamples=200";

fs::path scratch(const std::string& name) {
  const fs::path dir = rl::testing::scratch_path("stock_trading_test", name);
  fs::remove_all(dir);
  return dir;
}

std::vector<std::vector<std::string>> read_csv(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream stream(line);
    for (std::string cell; std::getline(stream, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    rows.push_back(cells);
  }
  return rows;
}

std::string text_of(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(StockTrading_App, WalkForwardReportsSelectsOnValidationAndItsPolicyBacktestsTheSame) {
  const auto dir = scratch("walk_forward");
  const auto trained =
      run_command(kStockTrading + kSmall + " --seed 3 --video 1 --out " + dir.string());
  ASSERT_EQ(trained.status, 0) << trained.output;
  // The shipped policy trading the last test period: a frame a month of its
  // decade (2000-2009), and one before the first decision.
  const auto videos = read_json(dir / "summary.json")["videos"];
  ASSERT_EQ(videos, json({"videos/evaluation-episode-0.mp4", "videos/evaluation-episode-0.gif"}));
  const auto mp4 = rl::testing::probe_video(dir / "videos/evaluation-episode-0.mp4");
  EXPECT_EQ(mp4.width, 600);
  EXPECT_GE(mp4.frames, 12 * 10);
  EXPECT_LE(mp4.frames, 12 * 10 + 2);
  EXPECT_EQ(rl::testing::gif_mismatch(
                mp4, rl::testing::probe_video(dir / "videos/evaluation-episode-0.gif")),
            "");
  for (const char* file : {"config.yaml", "metrics.csv", "trades.csv", "equity.png", "position.png",
                           "folds.png", "policy.pt", "summary.json"}) {
    EXPECT_TRUE(fs::exists(dir / file)) << file;
  }
  const json summary = read_json(dir / "summary.json");
  EXPECT_EQ(summary["test_start"], "1990-01-01");
  EXPECT_EQ(summary["test_end"], "2010-01-01");
  for (const char* name :
       {"agent", "dqn", "ppo", "buy_and_hold", "cash", "random", "ma_10", "momentum_12_1"}) {
    for (const char* key : {"total_return", "cagr", "volatility", "sharpe", "sortino",
                            "max_drawdown", "calmar", "turnover"}) {
      EXPECT_TRUE(summary[name].contains(key)) << name << "." << key;
    }
  }
  // Buy-and-hold enters once in 20 years; cash earns nothing and has no Sharpe ratio.
  EXPECT_NEAR(summary["buy_and_hold"]["turnover"].get<double>(), 1.0 / 20, 1e-12);
  EXPECT_EQ(summary["cash"]["total_return"], 0.0);
  EXPECT_TRUE(summary["cash"]["sharpe"].is_null());
  EXPECT_NE(summary["verdict"].get<std::string>().find("buy-and-hold"), std::string::npos);
  const auto& interval = summary["sharpe_vs_buy_and_hold"];
  EXPECT_LE(interval["low"].get<double>(), interval["estimate"].get<double>());
  EXPECT_GE(interval["high"].get<double>(), interval["estimate"].get<double>());

  // Each fold's agent is the run with the best validation score.
  ASSERT_EQ(summary["selection"].size(), 2u);
  for (const auto& fold : summary["selection"]) {
    double best = -1e300;
    for (const char* algo : {"dqn", "ppo"}) {
      for (int seed : {3, 4}) {
        const auto run = read_json(dir / "folds" / fold["fold"].get<std::string>() / algo /
                                   ("seed-" + std::to_string(seed)) / "summary.json");
        best = std::max(best, run["eval_mean_return"].get<double>());
      }
    }
    EXPECT_EQ(fold["agent"]["validation_log_growth"].get<double>(), best) << fold.dump();
  }

  // trades.csv: one row a month, 1990 to 2010, ending where the summary does.
  const auto trades = read_csv(dir / "trades.csv");
  ASSERT_EQ(trades.size(), 1u + 20 * 12 + 1);
  EXPECT_EQ(trades[0],
            (std::vector<std::string>{"date", "price", "position", "equity", "benchmark_equity"}));
  EXPECT_EQ(trades[1][0], "1990-01-01");
  EXPECT_EQ(trades.back()[0], "2010-01-01");
  EXPECT_NEAR(std::stod(trades.back()[3]), 1 + summary["agent"]["total_return"].get<double>(),
              1e-6);
  EXPECT_NEAR(std::stod(trades.back()[4]),
              1 + summary["buy_and_hold"]["total_return"].get<double>(), 1e-6);

  // The saved policy, backtested alone on the last test decade, is the one
  // the walk-forward tested there.
  const auto again = scratch("eval_only");
  const auto evaluated =
      run_command(kStockTrading + " --eval-only --policy " + (dir / "policy.pt").string() +
                  " --start 2000-01-01 --end 2010-01-01 --out " + again.string());
  ASSERT_EQ(evaluated.status, 0) << evaluated.output;
  const json alone = read_json(again / "summary.json");
  EXPECT_EQ(alone["agent"]["sharpe"], summary["folds"][1]["agent"]["sharpe"]);
  EXPECT_EQ(alone["agent"]["cagr"], summary["folds"][1]["agent"]["cagr"]);
  EXPECT_EQ(alone["buy_and_hold"]["cagr"], summary["folds"][1]["buy_and_hold"]["cagr"]);
  // --data names the file backtested on: a missing one is named in the error.
  const auto missing =
      run_command(kStockTrading + " --eval-only --policy " + (dir / "policy.pt").string() +
                  " --data " + (again / "none.csv").string() + " --out " + again.string() + "2");
  EXPECT_NE(missing.status, 0);
  EXPECT_NE(missing.output.find("none.csv"), std::string::npos) << missing.output;
}

TEST(StockTrading_App, PpoOnBoxPositionsSavesAPolicyPythonRuns) {
  const auto dir = scratch("box");
  const auto trained = run_command(
      kStockTrading +
      " --set algos=ppo --set ppo_positions=box --set seeds=1 --set test_years=2000"
      " --set ppo.total_steps=4000 --set check.every=1000 --set bootstrap_resamples=200 --out " +
      dir.string());
  ASSERT_EQ(trained.status, 0) << trained.output;
  const json summary = read_json(dir / "summary.json");
  EXPECT_EQ(summary["selection"][0]["agent"]["algo"], "ppo");
  // Python's torch runs policy.pt: positions in [0, 1], one per observation.
  const auto python =
      run_command(std::string(RL_SYSTEM_PYTHON) + " -c \"import torch; m = torch.jit.load('" +
                  (dir / "policy.pt").string() +
                  "'); p = m(torch.randn(5, 7)); "
                  "print(p.shape[0], float(p.min()) >= 0, float(p.max()) <= 1)\"");
  ASSERT_EQ(python.status, 0) << python.output;
  EXPECT_EQ(python.output, "5 True True\n");
}

TEST(StockTrading_App, ResumeAfterAStopEndsWithTheSameNumbers) {
  const std::string settings =
      " --set algos=dqn --set seeds=1 --set test_years=2000 --set dqn.total_steps=3000"
      " --set dqn.learning_starts=500 --set check.every=1000 --set bootstrap_resamples=200"
      " --seed 5";
  const auto whole = scratch("whole");
  ASSERT_EQ(run_command(kStockTrading + settings + " --out " + whole.string()).status, 0);
  const auto resumed = scratch("resumed");
  const auto stopped =
      run_command(kStockTrading + settings + " --stop-after 1500 --out " + resumed.string());
  ASSERT_EQ(stopped.status, 0) << stopped.output;
  EXPECT_FALSE(fs::exists(resumed / "summary.json"));
  const auto finished = run_command(kStockTrading + " --resume " + resumed.string());
  ASSERT_EQ(finished.status, 0) << finished.output;
  EXPECT_EQ(text_of(resumed / "metrics.csv"), text_of(whole / "metrics.csv"));
  EXPECT_EQ(text_of(resumed / "trades.csv"), text_of(whole / "trades.csv"));
}

TEST(StockTrading_App, CtrlCKeepsTheWalkForwardAndResumesToTheSameNumbers) {
  const std::string settings =
      " --set algos=dqn --set seeds=1 --set test_years=2000 --set dqn.total_steps=30000"
      " --set dqn.learning_starts=500 --set check.every=5000 --set bootstrap_resamples=200"
      " --set checkpoint_every=2000 --seed 5";
  const auto whole = scratch("ctrl_c_whole");
  ASSERT_EQ(run_command(kStockTrading + settings + " --out " + whole.string()).status, 0);
  const auto dir = scratch("ctrl_c");
  // The walk-forward's runs print no progress line: Ctrl-C once the first has
  // written its first checkpoint.
  const auto interrupted = rl::testing::run_interrupted(
      kStockTrading + settings + " --out " + dir.string(),
      [&] { return rl::testing::checkpoint_written(dir); }, scratch("ctrl_c.log"));
  ASSERT_EQ(interrupted.status, 130) << interrupted.output;
  EXPECT_FALSE(fs::exists(dir / "summary.json")) << "summary.json is a finished run's";
  const auto finished = run_command(kStockTrading + " --resume " + dir.string());
  ASSERT_EQ(finished.status, 0) << finished.output;
  EXPECT_EQ(text_of(dir / "metrics.csv"), text_of(whole / "metrics.csv"));
  EXPECT_EQ(text_of(dir / "trades.csv"), text_of(whole / "trades.csv"));
}

TEST(StockTrading_App, WorkshopEnvComparesPath42AndFreshPaths) {
  const auto dir = scratch("workshop_env");
  const auto result = run_command(
      kStockTrading +
      " --env WorkshopStockTrading-v0 --config workshop_env --set dqn.total_steps=3000"
      " --set dqn.learning_starts=500 --set check.every=999 --set fresh_paths=5 --out " +
      dir.string());
  ASSERT_EQ(result.status, 0) << result.output;
  for (const char* file : {"config.yaml", "progress.csv", "returns.png", "policy.pt"}) {
    EXPECT_TRUE(fs::exists(dir / file)) << file;
  }
  const json summary = read_json(dir / "summary.json");
  const auto& path = summary["path_42"];
  // policy.pt takes raw observations: played on the raw env, it earns what the
  // training run's evaluation (on scaled observations) saw.
  EXPECT_NEAR(path["agent"]["total_reward"].get<double>(),
              summary["eval_mean_return"].get<double>(), 1e-6);
  // Buy on the first step at $100 with 0.1 % cost: 99 shares and $90.10 left,
  // worth 99 x the path's last price (326.2306618816054) at the end.
  EXPECT_NEAR(path["buy_and_hold"]["final_value"].get<double>(), 90.1 + 99 * 326.2306618816054,
              1e-6);
  // Never buying keeps the $10,000 and earns the Hold bonus alone.
  EXPECT_DOUBLE_EQ(path["cash"]["final_value"].get<double>(), 10000.0);
  EXPECT_GT(path["cash"]["hold_bonus"].get<double>(), 0);
  EXPECT_DOUBLE_EQ(path["cash"]["total_reward"].get<double>(),
                   path["cash"]["hold_bonus"].get<double>());
  EXPECT_DOUBLE_EQ(path["cash"]["hold_bonus_without_shares"].get<double>(),
                   path["cash"]["hold_bonus"].get<double>());
  EXPECT_EQ(summary["fresh_paths"]["paths"], 5);
  EXPECT_FALSE(summary["finding"].get<std::string>().empty());
}

TEST(StockTrading_App, BadInputIsAOneLineError) {
  const auto dir = scratch("bad");
  const std::vector<std::pair<std::string, std::string>> cases{
      {" --set algos=sac", "algos: 'sac' is not one of dqn, ppo"},
      {" --kw start=1990-01-01", "env_kwargs.start"},
      {" --set test_years=2030", "test_years: 2030"},
      {" --eval-only", "--eval-only needs --policy"},
      {" --data prices.csv", "--data, --start and --end"},
      {" --eval-only --policy " + (dir / "missing.pt").string(), "missing.pt"},
      {" --kw data=" + (dir / "none.csv").string(), "none.csv"},
  };
  for (const auto& [arguments, message] : cases) {
    const auto result = run_command(kStockTrading + arguments + " --out " + dir.string());
    EXPECT_NE(result.status, 0) << arguments;
    EXPECT_NE(result.output.find(message), std::string::npos) << arguments << ": " << result.output;
    EXPECT_EQ(result.output.find("stock_trading: "), 0u) << result.output;
  }
}

}  // namespace
