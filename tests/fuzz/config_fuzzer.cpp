// The YAML config and --set: the input's first line is a `--set key=value`
// assignment, the rest a config file, both bound to fields of every kind a
// config has. Parsing may refuse with a ConfigError; nothing else may escape.
#include <cstdint>
#include <string>
#include <vector>

#include "rl/config.hpp"
#include "rl/schedule.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto [assignment, yaml] = rl::fuzz::first_line_and_rest(rl::fuzz::as_text(data, size));
  double learning_rate = 0.001, shorthand = 0;
  int episodes = 10;
  std::int64_t total_steps = 1000;
  bool double_q = false;
  std::string env = "CartPole-v1", algo = "ppo";
  std::vector<int> hidden{64, 64};
  std::vector<double> weights;
  rl::Kwargs kwargs;
  rl::Config config("fuzz");
  config.bind("learning_rate", &learning_rate, "a number");
  config.bind("episodes", &episodes, "an int");
  config.bind("train.total_steps", &total_steps, "a 64-bit int, nested");
  config.bind("double_q", &double_q, "a flag");
  config.bind("env", &env, "a string");
  config.bind_choice("algo", &algo, {"ppo", "a2c", "reinforce"}, "a choice");
  config.bind("hidden", &hidden, "a list of ints");
  config.bind("weights", &weights, "a list of numbers");
  config.bind("env_kwargs", &kwargs, "a map of strings");
  config.bind_shorthand(
      "clip", [&](double value) { shorthand = value; }, "a group's shorthand");
  try {
    config.load_string(yaml, "fuzz.yaml");
    if (!assignment.empty()) config.set(assignment);
    (void)config.to_yaml();
  } catch (const rl::ConfigError&) {
  }
  return 0;
}
