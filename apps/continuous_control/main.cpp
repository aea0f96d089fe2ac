// continuous_control: SAC, TD3 or DDPG on Pendulum-v1 (or any env with Box actions); the run
// itself is apps/continuous_control/run.cpp.

#include "apps/continuous_control/run.hpp"

int main(int argc, char** argv) {
  using namespace rl::app;
  return guarded_main("continuous_control", [&] {
    return run_main(
        argc, argv,
        "continuous_control: SAC, TD3 or DDPG on Pendulum-v1 (or any env with bounded Box actions)",
        continuous_control::shipped_configs(), continuous_control::run,
        [](CLI::App& cli, RunRequest& request) {
          cli.add_option("--algo", request.algo,
                         "sac | td3 | ddpg; without --config, runs that algorithm's shipped "
                         "Pendulum config")
              ->check(CLI::IsMember({"sac", "td3", "ddpg"}));
        });
  });
}
