#include "rl/config.hpp"

#include <gtest/gtest.h>

#include "rl/parse.hpp"

namespace rl {
namespace {

struct Sample {
  double alpha = 0.1;
  int episodes = 10;
  bool verbose = false;
  std::string algorithm = "q_learning";
  Kwargs env_kwargs;
  std::vector<int> hidden{64, 64};
  std::vector<double> weights;
};

class Config_Unit : public ::testing::Test {
 protected:
  void SetUp() override {
    config.bind("agent.alpha", &sample.alpha, "learning rate");
    config.bind("episodes", &sample.episodes, "episodes");
    config.bind("verbose", &sample.verbose, "talk");
    config.bind_choice("algorithm", &sample.algorithm, {"q_learning", "sarsa"}, "algorithm");
    config.bind("env_kwargs", &sample.env_kwargs, "env keywords");
    config.bind("hidden", &sample.hidden, "layer widths");
    config.bind("weights", &sample.weights, "weights");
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
  EXPECT_NE(error_of([&] { config.set("no_equals_sign"); }).find("expected key=value"),
            std::string::npos);
  EXPECT_EQ(sample.episodes, 10) << "a failed load must not half-apply a bad value";
}

TEST_F(Config_Unit, ListsReadFromYamlAndFromSetInEitherSpelling) {
  config.load_string("hidden: [32, 16]\nweights: [0.5, 2]\n", "a.yaml");
  EXPECT_EQ(sample.hidden, (std::vector<int>{32, 16}));
  EXPECT_EQ(sample.weights, (std::vector<double>{0.5, 2.0}));
  config.set("hidden=8,4,2");
  EXPECT_EQ(sample.hidden, (std::vector<int>{8, 4, 2}));
  config.set("hidden= [ 128, 128 ] ");
  EXPECT_EQ(sample.hidden, (std::vector<int>{128, 128}));
  config.set("weights=[]");
  EXPECT_TRUE(sample.weights.empty());
  EXPECT_NE(error_of([&] { config.set("hidden=[]"); }).find("hidden = '[]' is an empty list"),
            std::string::npos);
  EXPECT_NE(error_of([&] { config.set("hidden=[64,x]"); }).find("is not a list of integers"),
            std::string::npos);
  EXPECT_NE(error_of([&] { config.set("hidden=[64,64"); }).find("is not a list of integers"),
            std::string::npos);
  EXPECT_EQ(sample.hidden, (std::vector<int>{128, 128})) << "a refused value must not half-apply";
}

TEST_F(Config_Unit, MalformedYamlIsAnErrorWithALine) {
  const auto message =
      error_of([&] { config.load_string("episodes: [1, 2\nverbose: true\n", "bad.yaml"); });
  EXPECT_NE(message.find("bad.yaml"), std::string::npos) << message;
  EXPECT_NE(message.find("malformed YAML"), std::string::npos) << message;
  EXPECT_FALSE(error_of([&] { config.load_file("/nonexistent/run.yaml"); }).empty());
}

TEST_F(Config_Unit, TextThatIsNotUtf8IsRefusedWithItsLine) {
  // Latin-1's e-acute, as an editor set to it would save "algorithm: sarsa # é".
  const auto message = error_of(
      [&] { config.load_string("episodes: 5\nalgorithm: sarsa # \xE9\n", "latin1.yaml"); });
  EXPECT_NE(message.find("latin1.yaml:2: not UTF-8 text (byte 0xE9)"), std::string::npos)
      << message;
  EXPECT_EQ(sample.episodes, 10);
  // yaml-cpp reads the escape \_ (U+00A0) as the Latin-1 byte 0xA0: refused too.
  const auto escaped =
      error_of([&] { config.load_string("episodes: 5\nalgorithm: \"sar\\_sa\"\n", "esc.yaml"); });
  EXPECT_NE(escaped.find("esc.yaml:2: a value that is not printable UTF-8"), std::string::npos)
      << escaped;
  const auto control = error_of([&] { config.load_string("episodes: 5\x01\n", "nul.yaml"); });
  EXPECT_NE(control.find("nul.yaml:1: a control character (byte 0x01)"), std::string::npos)
      << control;
  config.load_string("env_kwargs: {name: \"caf\xC3\xA9 \xE2\x82\xAC \xF0\x9D\x84\x9E\"}\n",
                     "utf8.yaml");
  EXPECT_EQ(sample.env_kwargs.at("name"), "caf\xC3\xA9 \xE2\x82\xAC \xF0\x9D\x84\x9E");
}

TEST(Parse_Unit, FirstInvalidUtf8FindsEveryKindOfBadSequence) {
  EXPECT_EQ(first_invalid_utf8("plain ASCII"), std::nullopt);
  EXPECT_EQ(first_invalid_utf8("caf\xC3\xA9 \xE2\x82\xAC \xF0\x9D\x84\x9E \xF4\x8F\xBF\xBF"),
            std::nullopt);
  EXPECT_EQ(first_invalid_utf8("ab\x80"), 2u);            // a continuation byte alone
  EXPECT_EQ(first_invalid_utf8("a\xC0\x80"), 1u);         // overlong NUL
  EXPECT_EQ(first_invalid_utf8("\xE0\x80\xAF"), 0u);      // overlong '/'
  EXPECT_EQ(first_invalid_utf8("x\xED\xA0\x80"), 1u);     // a UTF-16 surrogate
  EXPECT_EQ(first_invalid_utf8("\xF4\x90\x80\x80"), 0u);  // past U+10FFFF
  EXPECT_EQ(first_invalid_utf8("\xE2\x82"), 0u);          // cut short
  EXPECT_EQ(first_invalid_utf8("\xE2\x82x"), 0u);         // broken off
  EXPECT_EQ(first_invalid_utf8("\xFF"), 0u);
}

TEST_F(Config_Unit, YamlOutputReadsBackToTheSameValues) {
  config.set("agent.alpha=0.75");
  config.set("episodes=99");
  config.set("env_kwargs.map_name=8x8");
  config.set("hidden=[32,16]");
  const std::string yaml = config.to_yaml();
  Sample other;
  Config reader("sample");
  reader.bind("agent.alpha", &other.alpha, "");
  reader.bind("episodes", &other.episodes, "");
  reader.bind("verbose", &other.verbose, "");
  reader.bind_choice("algorithm", &other.algorithm, {"q_learning", "sarsa"}, "");
  reader.bind("env_kwargs", &other.env_kwargs, "");
  reader.bind("hidden", &other.hidden, "");
  other.weights = {1.0};
  reader.bind("weights", &other.weights, "");
  reader.load_string(yaml, "round trip");
  EXPECT_DOUBLE_EQ(other.alpha, 0.75);
  EXPECT_EQ(other.episodes, 99);
  EXPECT_EQ(other.env_kwargs.at("map_name"), "8x8");
  EXPECT_EQ(other.hidden, (std::vector<int>{32, 16}));
  EXPECT_TRUE(other.weights.empty()) << "an empty list must read back as empty\n" << yaml;
}

}  // namespace
}  // namespace rl
