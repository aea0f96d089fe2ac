// continuous_control: SAC on Pendulum-v1 (or any env with Box actions); the run
// itself is apps/continuous_control/run.cpp.

#include "apps/continuous_control/run.hpp"

int main(int argc, char** argv) {
  using namespace rl::app;
  return guarded_main("continuous_control", [&] {
    return run_main(argc, argv,
                    "continuous_control: SAC on Pendulum-v1 (or any env with bounded Box actions)",
                    continuous_control::shipped_configs(), continuous_control::run);
  });
}
