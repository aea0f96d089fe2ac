// cartpole_dqn: DQN (Double, dueling, n-step) on CartPole; the run itself is
// apps/cartpole_dqn/run.cpp. `--eval-only --policy FILE` evaluates any
// TorchScript policy with forward(obs[B,4]) -> actions[B].

#include "apps/cartpole_dqn/run.hpp"

int main(int argc, char** argv) {
  using namespace rl::app;
  return guarded_main("cartpole_dqn", [&] {
    bool eval_only = false;
    return run_main(
        argc, argv, "cartpole_dqn: DQN (Double, dueling, n-step) on CartPole",
        cartpole_dqn::shipped_configs(),
        [&](const RunRequest& request) {
          if (eval_only && request.eval_policy.empty()) {
            throw std::invalid_argument("--eval-only needs --policy FILE");
          }
          if (!eval_only && !request.eval_policy.empty()) {
            throw std::invalid_argument("--policy FILE is evaluated with --eval-only only");
          }
          return cartpole_dqn::run(request);
        },
        [&](CLI::App& cli, RunRequest& request) {
          cli.add_flag("--eval-only", eval_only,
                       "evaluate a TorchScript policy instead of training");
          cli.add_option("--policy", request.eval_policy,
                         "TorchScript policy to evaluate (with --eval-only)");
        });
  });
}
