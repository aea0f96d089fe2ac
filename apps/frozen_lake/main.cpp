// frozen_lake: tabular Q-learning (and Sarsa, Expected Sarsa, Double Q-learning)
// on FrozenLake; the run itself is apps/frozen_lake/run.cpp.

#include "apps/frozen_lake/run.hpp"
#include "rl/interrupt.hpp"

int main(int argc, char** argv) {
  using namespace rl::app;
  return guarded_main("frozen_lake", [&] {
    CLI::App cli{
        "frozen_lake: tabular Q-learning (and SARSA, Expected SARSA, Double Q) on FrozenLake"};
    RunRequest request;
    add_common_options(cli, request.options, /*with_env=*/true, frozen_lake::shipped_configs());
    add_video_option(cli, request);
    bool eval_only = false;
    cli.add_flag("--eval-only", eval_only, "evaluate a saved Q-table instead of training");
    cli.add_option("--qtable", request.eval_policy, "Q-table CSV to evaluate (with --eval-only)");
    try {
      cli.parse(argc, argv);
    } catch (const CLI::ParseError& error) {
      return cli.exit(error);
    }
    if (eval_only && request.eval_policy.empty()) {
      throw std::invalid_argument("--eval-only needs --qtable FILE");
    }
    if (!eval_only && !request.eval_policy.empty()) {
      throw std::invalid_argument("--qtable FILE is evaluated with --eval-only only");
    }
    rl::install_interrupt_handlers();
    return exit_status(frozen_lake::run(request));
  });
}
