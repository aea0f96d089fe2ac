#include "rl/env_checker.hpp"

#include <gtest/gtest.h>

#include "envs/registry.hpp"

namespace rl {
namespace {

CheckResult::Status status_of(const std::vector<CheckResult>& results, const std::string& name) {
  for (const auto& r : results) {
    if (r.name == name) return r.status;
  }
  ADD_FAILURE() << "no check named " << name;
  return CheckResult::Status::kFail;
}

TEST(EnvChecker_Unit, FrozenLakePasses) {
  const auto results = check_env([] { return make("FrozenLake-v1"); }, 0);
  EXPECT_TRUE(all_passed(results));
  EXPECT_EQ(status_of(results, "different seeds differ"), CheckResult::Status::kPass);
}

TEST(EnvChecker_Unit, DeterministicLakeOnlyWarnsThatSeedsChangeNothing) {
  const auto results = check_env(
      [] {
        return make("FrozenLake-v1", {{"is_slippery", "false"}});
      },
      0);
  EXPECT_TRUE(all_passed(results));
  EXPECT_EQ(status_of(results, "different seeds differ"), CheckResult::Status::kWarn);
}

// An env that breaks the contract: its observations leave the space and it
// ignores the reset seed.
class BrokenEnv : public DiscreteEnv {
 public:
  BrokenEnv() : DiscreteEnv("Broken", Discrete(3), Discrete(2)) {}

 protected:
  void do_reset(std::optional<std::uint64_t>, int& out) override { out = 0; }
  StepStatus do_step(const int&, int& out) override {
    out = static_cast<int>(rng_() % 5);
    return {0.0, rng_() % 10 == 0, false};
  }

 private:
  Rng rng_{entropy_seed()};
};

TEST(EnvChecker_Unit, BrokenEnvFails) {
  const auto results = check_env([] { return std::make_unique<BrokenEnv>(); }, 0);
  EXPECT_FALSE(all_passed(results));
  EXPECT_EQ(status_of(results, "observations and rewards are valid"), CheckResult::Status::kFail);
  EXPECT_EQ(status_of(results, "same seed, same trajectory"), CheckResult::Status::kFail);
  EXPECT_EQ(status_of(results, "state round-trips"), CheckResult::Status::kWarn);
  EXPECT_EQ(status_of(results, "step before reset is an error"), CheckResult::Status::kPass)
      << "the base class enforces the protocol even for a broken env";
}

}  // namespace
}  // namespace rl
