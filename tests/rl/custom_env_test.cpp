// The README's "write your own environment" example, compiled and checked, so the
// documentation stays true.
#include <gtest/gtest.h>

#include <algorithm>

#include "rl/env.hpp"
#include "rl/env_checker.hpp"
#include "rl/wrappers.hpp"

namespace {

class Corridor : public rl::DiscreteEnv {
 public:
  explicit Corridor(int length)
      : rl::DiscreteEnv("Corridor", rl::Discrete(length), rl::Discrete(2)), length_(length) {}
  std::vector<double> state() const override { return {double(position_)}; }

 protected:
  void do_reset(std::optional<std::uint64_t> /*seed*/, int& observation) override {
    observation = position_ = 0;
  }
  rl::StepStatus do_step(const int& action, int& observation) override {
    observation = position_ = std::clamp(position_ + (action == 1 ? 1 : -1), 0, length_ - 1);
    const bool at_end = position_ == length_ - 1;
    return {at_end ? 1.0 : 0.0, /*terminated=*/at_end, /*truncated=*/false};
  }

 private:
  int length_;
  int position_ = 0;
};

TEST(CustomEnv_Unit, ReadmeExampleWorksAndPassesTheChecker) {
  rl::TimeLimit<int, int> env(std::make_unique<Corridor>(4), 50);
  EXPECT_EQ(env.reset(), 0);
  EXPECT_EQ(env.step(1).observation, 1);
  EXPECT_EQ(env.step(1).observation, 2);
  const auto end = env.step(1);
  EXPECT_TRUE(end.terminated);
  EXPECT_EQ(end.reward, 1.0);
  EXPECT_THROW(env.step(1), rl::ResetNeeded);
  env.reset();
  EXPECT_THROW(env.step(2), std::invalid_argument);

  const auto results = rl::check_env([] { return std::make_unique<Corridor>(10); });
  EXPECT_TRUE(rl::all_passed(results));
}

}  // namespace
