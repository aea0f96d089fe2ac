#include "apps/windy_mountain_car/run_config.hpp"

#include <stdexcept>

namespace rl::app::windy_mountain_car {

void WindyRunConfig::bind(Config& binder) {
  binder.bind("env", &env, "environment ID");
  binder.bind("env_kwargs", &env_kwargs, "environment keywords");
  binder.bind_choice("algo", &algo, {"tile_sarsa", "ppo"}, "the learner");
  agent.bind(binder);
  ppo.bind(binder);
  binder.bind("episodes", &episodes, "tile_sarsa: training episodes");
  binder.bind("threads", &threads, "LibTorch threads (PPO)");
  binder.bind("sweep_strengths", &sweep_strengths, "wind strengths of --sweep");
  binder.bind("sweep", &sweep, "train and score at every wind strength of sweep_strengths");
  run.bind(binder);
}

void WindyRunConfig::validate() const {
  if (episodes < 1) throw std::invalid_argument("episodes must be at least 1");
  if (threads < 1) throw std::invalid_argument("threads must be at least 1");
  if (sweep_strengths.empty()) throw std::invalid_argument("sweep_strengths is empty");
  agent.validate();
  ppo.validate();
  run.validate();
  if (run.checkpoint_every > 0) {
    throw std::invalid_argument(
        "checkpoint_every: windy_mountain_car runs take seconds and keep no checkpoints");
  }
}

}  // namespace rl::app::windy_mountain_car
