// lunar_lander: REINFORCE, A2C or PPO on LunarLander-v3 (or any env with Box
// observations); the run itself is apps/lunar_lander/run.cpp.

#include "apps/lunar_lander/run.hpp"

int main(int argc, char** argv) {
  using namespace rl::app;
  return guarded_main("lunar_lander", [&] {
    return run_main(
        argc, argv,
        "lunar_lander: REINFORCE, A2C or PPO on LunarLander-v3 (or any Box-observation env)",
        lunar_lander::shipped_configs(), lunar_lander::run, [](CLI::App& cli, RunRequest& request) {
          cli.add_option("--algo", request.algo,
                         "reinforce | a2c | ppo; without --config, runs that algorithm's shipped "
                         "LunarLander config")
              ->check(CLI::IsMember({"reinforce", "a2c", "ppo"}));
        });
  });
}
