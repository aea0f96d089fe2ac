#include "rl/config.hpp"

#include <gtest/gtest.h>

namespace rl {
namespace {

struct Sample {
  double alpha = 0.1;
  int episodes = 10;
  bool verbose = false;
  std::string algorithm = "q_learning";
  Kwargs env_kwargs;
};

class Config_Unit : public ::testing::Test {
 protected:
  void SetUp() override {
    config.bind("agent.alpha", &sample.alpha, "learning rate");
    config.bind("episodes", &sample.episodes, "episodes");
    config.bind("verbose", &sample.verbose, "talk");
    config.bind_choice("algorithm", &sample.algorithm, {"q_learning", "sarsa"}, "algorithm");
    config.bind("env_kwargs", &sample.env_kwargs, "env keywords");
  }
  // The message of the ConfigError that `action` throws.
  template <class F>
  std::string error_of(F action) {
    try {
      action();
    } catch (const ConfigError& error) {
      return error.what();
    }
    ADD_FAILURE() << "no ConfigError thrown";
    return "";
  }
  Sample sample;
  Config config{"sample"};
};

TEST_F(Config_Unit, ReadsNestedAndDottedKeys) {
  config.load_string("agent:\n  alpha: 0.5\nepisodes: 20\nverbose: yes\n", "a.yaml");
  EXPECT_DOUBLE_EQ(sample.alpha, 0.5);
  EXPECT_EQ(sample.episodes, 20);
  EXPECT_TRUE(sample.verbose);
  config.load_string("agent.alpha: 0.25\n", "b.yaml");
  EXPECT_DOUBLE_EQ(sample.alpha, 0.25);
}

TEST_F(Config_Unit, OverridesApplyAfterTheFile) {
  config.load_string("episodes: 20\n", "a.yaml");
  config.set("episodes=30");
  config.set("env_kwargs.is_slippery=false");
  EXPECT_EQ(sample.episodes, 30);
  EXPECT_EQ(sample.env_kwargs.at("is_slippery"), "false");
}

TEST_F(Config_Unit, UnknownKeyNamesFileLineKeyAndSuggestion) {
  const auto message =
      error_of([&] { config.load_string("episodes: 3\nagent:\n  alpah: 1\n", "run.yaml"); });
  EXPECT_NE(message.find("run.yaml:3"), std::string::npos) << message;
  EXPECT_NE(message.find("agent.alpah"), std::string::npos) << message;
  EXPECT_NE(message.find("did you mean 'agent.alpha'"), std::string::npos) << message;
}

TEST_F(Config_Unit, BadValuesNameTheKey) {
  auto message = error_of([&] { config.load_string("episodes: ten\n", "run.yaml"); });
  EXPECT_NE(message.find("episodes"), std::string::npos) << message;
  EXPECT_NE(message.find("run.yaml:1"), std::string::npos) << message;
  message = error_of([&] { config.set("agent.alpha=0.1x"); });
  EXPECT_NE(message.find("agent.alpha"), std::string::npos) << message;
  message = error_of([&] { config.set("algorithm=reinforce"); });
  EXPECT_NE(message.find("q_learning, sarsa"), std::string::npos) << message;
  message = error_of([&] { config.set("verbose=maybe"); });
  EXPECT_NE(message.find("verbose"), std::string::npos) << message;
  EXPECT_THROW(config.set("no_equals_sign"), std::invalid_argument);
  EXPECT_EQ(sample.episodes, 10) << "a failed load must not half-apply a bad value";
}

TEST_F(Config_Unit, MalformedYamlIsAnErrorWithALine) {
  const auto message =
      error_of([&] { config.load_string("episodes: [1, 2\nverbose: true\n", "bad.yaml"); });
  EXPECT_NE(message.find("bad.yaml"), std::string::npos) << message;
  EXPECT_NE(message.find("malformed YAML"), std::string::npos) << message;
  EXPECT_FALSE(error_of([&] { config.load_file("/nonexistent/run.yaml"); }).empty());
}

TEST_F(Config_Unit, YamlOutputReadsBackToTheSameValues) {
  config.set("agent.alpha=0.75");
  config.set("episodes=99");
  config.set("env_kwargs.map_name=8x8");
  const std::string yaml = config.to_yaml();
  Sample other;
  Config reader("sample");
  reader.bind("agent.alpha", &other.alpha, "");
  reader.bind("episodes", &other.episodes, "");
  reader.bind("verbose", &other.verbose, "");
  reader.bind_choice("algorithm", &other.algorithm, {"q_learning", "sarsa"}, "");
  reader.bind("env_kwargs", &other.env_kwargs, "");
  reader.load_string(yaml, "round trip");
  EXPECT_DOUBLE_EQ(other.alpha, 0.75);
  EXPECT_EQ(other.episodes, 99);
  EXPECT_EQ(other.env_kwargs.at("map_name"), "8x8");
}

}  // namespace
}  // namespace rl
