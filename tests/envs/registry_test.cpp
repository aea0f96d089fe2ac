#include "envs/registry.hpp"

#include <gtest/gtest.h>

#include "envs/toy_text/frozen_lake.hpp"

namespace rl {
namespace {

std::string error_of(const std::string& id, const Kwargs& kwargs) {
  try {
    make(id, kwargs);
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  ADD_FAILURE() << "make(" << id << ") did not throw";
  return "";
}

TEST(Registry_Unit, ListsGymnasiumIds) {
  const auto ids = registered_ids();
  EXPECT_NE(std::find(ids.begin(), ids.end(), "FrozenLake-v1"), ids.end());
  EXPECT_NE(std::find(ids.begin(), ids.end(), "FrozenLake8x8-v1"), ids.end());
}

TEST(Registry_Reference, RegisteredEpisodeLimits) {
  EXPECT_EQ(make("FrozenLake-v1")->max_episode_steps(), 100);
  EXPECT_EQ(make("FrozenLake-v1", {{"map_name", "8x8"}})->max_episode_steps(), 100)
      << "FrozenLake-v1 keeps its 100-step limit whatever the map";
  EXPECT_EQ(make("FrozenLake8x8-v1")->max_episode_steps(), 200);
  EXPECT_EQ(make("FrozenLake8x8-v1", {{"max_episode_steps", "7"}})->max_episode_steps(), 7);
  EXPECT_EQ(std::get<Discrete>(make("FrozenLake8x8-v1")->observation_space()).n, 64);
}

TEST(Registry_Unit, PresetKeywordsCanBeOverridden) {
  auto env = make("FrozenLake8x8-v1", {{"map_name", "4x4"}});
  EXPECT_EQ(std::get<Discrete>(env->observation_space()).n, 16);
  auto custom = make("FrozenLake-v1", {{"desc", "SFH,FFG"}});
  EXPECT_EQ(std::get<Discrete>(custom->observation_space()).n, 6);
  EXPECT_EQ(dynamic_cast<const FrozenLake&>(custom->unwrapped()).tile(5), 'G');
}

TEST(Registry_Unit, RandomMapsAreSeededByMapSeed) {
  auto a = make("FrozenLake-v1", {{"map_name", "random"}, {"size", "6"}, {"map_seed", "4"}});
  auto b = make("FrozenLake-v1", {{"map_name", "random"}, {"size", "6"}, {"map_seed", "4"}});
  const auto& map_a = dynamic_cast<const FrozenLake&>(a->unwrapped()).params().desc;
  EXPECT_EQ(map_a, dynamic_cast<const FrozenLake&>(b->unwrapped()).params().desc);
  EXPECT_EQ(map_a.size(), 6u);
}

TEST(Registry_Unit, ErrorsSayWhatIsValid) {
  auto message = error_of("FrozenLake-v2", {});
  EXPECT_NE(message.find("FrozenLake-v1"), std::string::npos) << message;
  message = error_of("FrozenLake-v1", {{"slippery", "true"}});
  EXPECT_NE(message.find("unknown keyword 'slippery'"), std::string::npos) << message;
  EXPECT_NE(message.find("is_slippery"), std::string::npos) << message;
  message = error_of("FrozenLake-v1", {{"is_slippery", "sometimes"}});
  EXPECT_NE(message.find("is_slippery=sometimes"), std::string::npos) << message;
  message = error_of("FrozenLake-v1", {{"map_name", "16x16"}});
  EXPECT_NE(message.find("map_name"), std::string::npos) << message;
  message = error_of("FrozenLake-v1", {{"max_episode_steps", "0"}});
  EXPECT_NE(message.find("max_episode_steps"), std::string::npos) << message;
  message = error_of("FrozenLake-v1", {{"size", "5"}});
  EXPECT_NE(message.find("map_name=random"), std::string::npos) << message;
  message = error_of("FrozenLake-v1", {{"reward_schedule", "1,0"}});
  EXPECT_NE(message.find("reward_schedule"), std::string::npos) << message;
}

TEST(Registry_Unit, TypedMakeChecksTypes) {
  EXPECT_NO_THROW((make_env<int, int>("FrozenLake-v1")));
  EXPECT_THROW((make_env<Eigen::VectorXf, int>("FrozenLake-v1")), std::invalid_argument);
}

}  // namespace
}  // namespace rl
