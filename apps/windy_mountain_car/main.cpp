// windy_mountain_car: tile-coded Sarsa(lambda) or PPO on WindyMountainCar-v0 or
// MountainCar-v0, against random and heuristic drivers; the run itself is
// apps/windy_mountain_car/run.cpp. `--sweep` is `--set sweep=true`, with the
// force_wind config by default.

#include "apps/windy_mountain_car/run.hpp"
#include "rl/interrupt.hpp"

int main(int argc, char** argv) {
  using namespace rl::app;
  return guarded_main("windy_mountain_car", [&] {
    CLI::App cli{
        "windy_mountain_car: tile-coded Sarsa(lambda) or PPO on WindyMountainCar-v0 or "
        "MountainCar-v0, against random and heuristic drivers"};
    RunRequest request;
    add_common_options(cli, request.options, /*with_env=*/true,
                       windy_mountain_car::shipped_configs());
    add_video_option(cli, request);
    bool sweep = false;
    cli.add_flag("--sweep", sweep, "train and score at every wind strength of sweep_strengths");
    try {
      cli.parse(argc, argv);
    } catch (const CLI::ParseError& error) {
      return cli.exit(error);
    }
    if (sweep) {
      if (request.options.config.empty() && request.options.env != "MountainCar-v0") {
        request.options.config = "force_wind";
      }
      request.options.sets.insert(request.options.sets.begin(), "sweep=true");
    }
    rl::install_interrupt_handlers();
    return exit_status(windy_mountain_car::run(request));
  });
}
