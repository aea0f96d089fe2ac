// stock_trading: exercise 6, RL trading; the run itself is apps/stock_trading/run.cpp.
// `--eval-only --policy FILE [--data CSV] [--start DATE] [--end DATE]` backtests
// a saved position policy against the baselines on any price file.

#include "apps/stock_trading/run.hpp"

int main(int argc, char** argv) {
  using namespace rl::app;
  return guarded_main("stock_trading", [&] {
    bool eval_only = false;
    std::string data, start, end;
    return run_main(
        argc, argv,
        "stock_trading: DQN and PPO trading the S&P 500 in a walk-forward backtest, or the "
        "workshop's env (--env WorkshopStockTrading-v0)",
        stock_trading::shipped_configs(),
        [&](const RunRequest& given) {
          if (eval_only && given.eval_policy.empty()) {
            throw std::invalid_argument("--eval-only needs --policy FILE");
          }
          if (!eval_only && !given.eval_policy.empty()) {
            throw std::invalid_argument("--policy FILE is backtested with --eval-only only");
          }
          if (!eval_only && !(data.empty() && start.empty() && end.empty())) {
            throw std::invalid_argument(
                "--data, --start and --end choose the period of --eval-only; the walk-forward "
                "takes its file from env_kwargs.data and its periods from test_years");
          }
          RunRequest request = given;
          if (!data.empty()) request.options.kw.push_back("data=" + data);
          if (!start.empty()) request.options.kw.push_back("start=" + start);
          if (!end.empty()) request.options.kw.push_back("end=" + end);
          return stock_trading::run(request);
        },
        [&](CLI::App& cli, RunRequest& request) {
          cli.add_flag("--eval-only", eval_only, "backtest a position policy instead of training");
          cli.add_option("--policy", request.eval_policy,
                         "TorchScript position policy to backtest (with --eval-only)");
          cli.add_option("--data", data, "price file to backtest on (with --eval-only)");
          cli.add_option("--start", start, "first date, YYYY-MM-DD (with --eval-only)");
          cli.add_option("--end", end, "last date, YYYY-MM-DD (with --eval-only)");
        });
  });
}
