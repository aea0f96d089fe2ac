// Registry entries for FrozenLake-v1 and FrozenLake8x8-v1 (Gymnasium's
// gymnasium/envs/__init__.py: limits 100 and 200, thresholds 0.70 and 0.85).

#include <memory>

#include "envs/registry_entries.hpp"
#include "envs/toy_text/frozen_lake.hpp"
#include "rl/wrappers.hpp"

namespace rl {
namespace {

std::unique_ptr<AnyEnv> build_frozen_lake(const KwargReader& kw) {
  FrozenLakeParams params;
  const std::string map_name = kw.text("map_name", "4x4");
  const bool random_map = map_name == "random" && !kw.has("desc");
  if (!random_map) {
    for (const char* key : {"size", "p", "map_seed"}) {
      if (kw.has(key)) kw.fail(key, "applies only with map_name=random");
    }
  }
  if (kw.has("desc")) {  // as in Gymnasium, a custom map wins over map_name
    params.desc = split_list(kw.text("desc", ""));
  } else if (map_name == "4x4") {
    params.desc = FrozenLake::map_4x4();
  } else if (map_name == "8x8") {
    params.desc = FrozenLake::map_8x8();
  } else if (random_map) {
    const auto map_seed = kw.seed("map_seed");
    numpy::Generator rng(map_seed ? *map_seed : entropy_seed());
    params.desc = generate_random_map(kw.integer("size", 8), kw.number("p", 0.8), rng);
  } else {
    kw.fail("map_name", "is not one of 4x4, 8x8, random");
  }
  params.is_slippery = kw.boolean("is_slippery", true);
  params.success_rate = kw.number("success_rate", 1.0 / 3.0);
  const auto rewards = kw.numbers("reward_schedule", {1.0, 0.0, 0.0});
  if (rewards.size() != 3) kw.fail("reward_schedule", "must have three values: goal,hole,frozen");
  params.reward_schedule = {rewards[0], rewards[1], rewards[2]};
  return std::make_unique<FrozenLake>(std::move(params));
}

std::vector<KeywordSpec> frozen_lake_keywords() {
  return {
      {"map_name", "4x4", "4x4, 8x8, or random (generate_random_map with size, p, map_seed)"},
      {"desc", "", "a custom map, rows separated by commas: SFFF,FHFH,FFFH,HFFG"},
      {"is_slippery", "true", "move sideways with probability 1 - success_rate"},
      {"success_rate", "0.333333", "probability of the intended move on slippery ice"},
      {"reward_schedule", "1,0,0", "rewards for entering goal, hole, frozen tile"},
      {"size", "8", "side of a random map, 2 to 256 (map_name=random)"},
      {"p", "0.8", "probability that a tile of a random map is frozen (map_name=random)"},
      {"map_seed", "", "seed of the random map (map_name=random); unset: fresh entropy"},
  };
}

}  // namespace

void register_frozen_lake(std::vector<EnvSpec>& specs) {
  EnvSpec base{
      "FrozenLake-v1",
      "Cross a frozen lake from S to G without falling into a hole",
      frozen_lake_keywords(),
      {},
      100,
      0.70,
      build_frozen_lake,
      limit_env<int, int>,
  };
  EnvSpec big = base;
  big.id = "FrozenLake8x8-v1";
  big.preset = {{"map_name", "8x8"}};
  big.max_episode_steps = 200;
  big.reward_threshold = 0.85;
  specs.push_back(std::move(base));
  specs.push_back(std::move(big));
}

}  // namespace rl
