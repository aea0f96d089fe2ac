#include "rl/vector_env.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <tuple>

#include "envs/classic_control/cart_pole.hpp"
#include "envs/registry.hpp"
#include "rl/env_checker.hpp"
#include "rl/normalize.hpp"

namespace rl {
namespace {

// Two CartPoles, env 0 placed one push from falling over.
VectorEnv<int> two_carts(AutoReset mode) {
  auto vec = make_vector_env<int>("CartPole-v1", {}, 2, mode);
  vec.reset(10);
  vec.env(0).set_state({2.399, 1.0, 0, 0});
  return vec;
}

TEST(VectorEnv_Unit, ObservationsAreOneContiguousBuffer) {
  auto vec = make_vector_env<int>("CartPole-v1", {}, 3, AutoReset::kSameStep);
  const auto& obs = vec.reset(4);
  EXPECT_EQ(obs.rows(), 3);
  EXPECT_EQ(obs.cols(), 4);
  EXPECT_EQ(&obs(1, 0), obs.data() + 4) << "row-major, rows back to back";
  // Env i is seeded seed + i.
  CartPole single;
  const auto first = single.reset(4 + 2);
  for (int j = 0; j < 4; ++j) EXPECT_EQ(obs(2, j), first[j]);
}

TEST(VectorEnv_Unit, NextStepAutoresetReturnsTheFinalObservationThenResets) {
  auto vec = two_carts(AutoReset::kNextStep);
  vec.step({1, 1});
  EXPECT_TRUE(vec.terminated(0));
  EXPECT_GT(vec.observations()(0, 0), 2.4f) << "the step that ends returns the last observation";
  ASSERT_EQ(vec.finished_episodes().size(), 1u);
  EXPECT_EQ(vec.finished_episodes()[0].length, 1);
  const auto steps_before = vec.total_steps();
  vec.step({0, 0});
  EXPECT_FALSE(vec.terminated(0));
  EXPECT_EQ(vec.rewards()[0], 0.0f) << "the reset step pays nothing";
  EXPECT_LE(std::abs(vec.observations()(0, 0)), 0.05f) << "a fresh first observation";
  EXPECT_EQ(vec.total_steps(), steps_before + 1) << "the reset step is not an env step";
}

TEST(VectorEnv_Unit, SameStepAutoresetKeepsTheFinalObservation) {
  auto vec = two_carts(AutoReset::kSameStep);
  vec.step({1, 1});
  EXPECT_TRUE(vec.terminated(0));
  EXPECT_FALSE(vec.done(1));
  EXPECT_GT(vec.final_observations()(0, 0), 2.4f);
  EXPECT_LE(std::abs(vec.observations()(0, 0)), 0.05f) << "already reset";
  EXPECT_EQ(vec.rewards()[0], 1.0f);
}

TEST(VectorEnv_Unit, TruncationIsReportedApartFromTermination) {
  auto vec =
      make_vector_env<int>("CartPole-v1", {{"max_episode_steps", "3"}}, 2, AutoReset::kSameStep);
  vec.reset(0);
  for (int i = 0; i < 3; ++i) vec.step({i % 2, (i + 1) % 2});
  EXPECT_TRUE(vec.truncated(0));
  EXPECT_FALSE(vec.terminated(0));
  EXPECT_EQ(vec.finished_episodes().size(), 2u);
  EXPECT_EQ(vec.finished_episodes()[0].episode_return, 3.0);
}

TEST(VectorEnv_Unit, WrongActionCountIsAnError) {
  auto vec = make_vector_env<int>("CartPole-v1", {}, 2, AutoReset::kSameStep);
  vec.reset(0);
  EXPECT_THROW(vec.step({0}), std::invalid_argument);
  EXPECT_THROW(make_vector_env<int>("CartPole-v1", {}, 0, AutoReset::kSameStep),
               std::invalid_argument);
}

// An env with image observations and MultiDiscrete actions: a (2, rows, cols)
// image whose channel 1 marks a target pixel drawn at reset; action (r, c) paints
// pixel (r, c) of channel 0, and painting the target ends the episode with reward 1.
class PaintEnv : public Env<Eigen::VectorXf, Eigen::VectorXi> {
 public:
  PaintEnv(int rows = 3, int cols = 4)
      : Env("Paint", Box({2, rows, cols}, 0.0f, 1.0f), MultiDiscrete({rows, cols})),
        rows_(rows),
        cols_(cols) {}

  /// Where element (channel, r, c) sits in the flat row-major observation.
  int index(int channel, int r, int c) const { return (channel * rows_ + r) * cols_ + c; }
  std::vector<double> state() const override { return {double(target_r_), double(target_c_)}; }
  void set_state(const std::vector<double>& state) override {
    target_r_ = static_cast<int>(state.at(0));
    target_c_ = static_cast<int>(state.at(1));
  }

 protected:
  void do_reset(std::optional<std::uint64_t> seed, Eigen::Ref<Eigen::VectorXf> out) override {
    if (seed) rng_.seed(*seed);
    target_r_ = uniform_int(rng_, rows_);
    target_c_ = uniform_int(rng_, cols_);
    out.setZero();
    out[index(1, target_r_, target_c_)] = 1.0f;
  }
  StepStatus do_step(const Eigen::VectorXi& action, Eigen::Ref<Eigen::VectorXf> out) override {
    out[index(0, action[0], action[1])] = 1.0f;
    const bool hit = action[0] == target_r_ && action[1] == target_c_;
    return {hit ? 1.0 : 0.0, /*terminated=*/hit, /*truncated=*/false};
  }

 private:
  int rows_, cols_;
  int target_r_ = 0, target_c_ = 0;
  Rng rng_{0};
};

VectorEnv<Eigen::VectorXi> two_painters(AutoReset mode) {
  std::vector<std::unique_ptr<Env<Eigen::VectorXf, Eigen::VectorXi>>> envs;
  envs.push_back(std::make_unique<PaintEnv>());
  envs.push_back(std::make_unique<PaintEnv>());
  return VectorEnv<Eigen::VectorXi>(std::move(envs), mode);
}

TEST(VectorEnv_Unit, ShapedObservationsAreRowMajorRowsOfTheBuffer) {
  auto vec = two_painters(AutoReset::kSameStep);
  EXPECT_EQ(vec.observation_size(), 24);
  EXPECT_EQ(vec.observation_shape(), (std::vector<int>{2, 3, 4}));
  EXPECT_EQ(describe(vec.single_observation_space()), "Box(0.0, 1.0, (2, 3, 4), float32)");
  EXPECT_EQ(to_json(vec.single_observation_space())["shape"], nlohmann::json({2, 3, 4}));
  const auto& obs = vec.reset(3);
  ASSERT_EQ(obs.rows(), 2);
  ASSERT_EQ(obs.cols(), 24);
  EXPECT_EQ(obs.row(0).sum(), 1.0f) << "one target pixel in channel 1";
  EXPECT_EQ(obs.row(0).head(12).sum(), 0.0f) << "channel 0 blank after reset";

  // Paint a pixel that is not the target in each env: it lands at (0, r, c).
  const auto& painter = static_cast<const PaintEnv&>(vec.env(0));
  std::vector<Eigen::VectorXi> actions;
  for (int i = 0; i < 2; ++i) {
    const auto target = vec.env(i).state();
    const int r = (static_cast<int>(target[0]) + 1) % 3;
    actions.push_back(Eigen::Vector2i(r, 2));
  }
  vec.step(actions);
  for (int i = 0; i < 2; ++i) {
    EXPECT_FALSE(vec.done(i));
    EXPECT_EQ(vec.observations()(i, painter.index(0, actions[static_cast<std::size_t>(i)][0], 2)),
              1.0f);
    EXPECT_EQ(vec.observations().row(i).head(12).sum(), 1.0f);
  }
}

TEST(VectorEnv_Unit, MultiDiscreteActionsAutoresetAndKeepTheFinalImage) {
  auto vec = two_painters(AutoReset::kSameStep);
  vec.reset(11);
  const auto& painter = static_cast<const PaintEnv&>(vec.env(0));
  const auto target = vec.env(0).state();
  const int r = static_cast<int>(target[0]), c = static_cast<int>(target[1]);
  const Eigen::Vector2i miss(r, (c + 1) % 4);
  vec.step({Eigen::Vector2i(r, c), miss});
  EXPECT_TRUE(vec.terminated(0));
  EXPECT_FALSE(vec.done(1));
  EXPECT_EQ(vec.rewards()[0], 1.0f);
  EXPECT_EQ(vec.final_observations()(0, painter.index(0, r, c)), 1.0f)
      << "the final image has the painted target";
  EXPECT_EQ(vec.observations().row(0).head(12).sum(), 0.0f) << "env 0 already reset";
  ASSERT_EQ(vec.finished_episodes().size(), 1u);
  EXPECT_EQ(vec.finished_episodes()[0].episode_return, 1.0);
}

TEST(VectorEnv_Unit, MultiDiscreteActionsOutsideTheSpaceAreRejected) {
  auto vec = two_painters(AutoReset::kSameStep);
  vec.reset(0);
  EXPECT_THROW(vec.step({Eigen::Vector2i(0, 0), Eigen::Vector2i(3, 0)}), std::invalid_argument);
  EXPECT_THROW(vec.step({Eigen::Vector2i(0, 0), Eigen::Vector2i(0, -1)}), std::invalid_argument);
  EXPECT_THROW(vec.step({Eigen::Vector2i(0, 0), Eigen::VectorXi(Eigen::Vector3i(0, 0, 0))}),
               std::invalid_argument);
}

TEST(VectorEnv_Unit, EnvsWithDifferentObservationShapesAreRejected) {
  std::vector<std::unique_ptr<Env<Eigen::VectorXf, Eigen::VectorXi>>> envs;
  envs.push_back(std::make_unique<PaintEnv>(3, 4));
  envs.push_back(std::make_unique<PaintEnv>(4, 3));  // the same 24 floats, another shape
  try {
    VectorEnv<Eigen::VectorXi> vec(std::move(envs), AutoReset::kSameStep);
    ADD_FAILURE() << "a (2, 4, 3) env was accepted next to a (2, 3, 4) one";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("(2, 4, 3)"), std::string::npos) << error.what();
  }
}

TEST(VectorEnv_Unit, NormalizedImagesKeepTheirShape) {
  auto stats = std::make_shared<NormalizerStats>(24);
  std::vector<std::unique_ptr<Env<Eigen::VectorXf, Eigen::VectorXi>>> envs;
  envs.push_back(
      std::make_unique<NormalizeObservation<Eigen::VectorXi>>(std::make_unique<PaintEnv>(), stats));
  VectorEnv<Eigen::VectorXi> vec(std::move(envs), AutoReset::kSameStep);
  EXPECT_EQ(vec.observation_shape(), (std::vector<int>{2, 3, 4}));
  EXPECT_EQ(describe(vec.single_observation_space()), "Box(-inf, inf, (2, 3, 4), float32)");
}

TEST(MultiDiscreteEnv_Unit, FlatFaceChecksActionsAndPassesTheChecker) {
  PaintEnv env;
  env.reset_flat(5);
  EXPECT_THROW(env.step_flat(Eigen::Vector2f(0.5f, 1.0f)), std::invalid_argument)
      << "not an integer";
  EXPECT_THROW(env.step_flat(Eigen::Vector2f(3.0f, 1.0f)), std::invalid_argument)
      << "outside MultiDiscrete([3 4])";
  const auto target = env.state();
  const auto step =
      env.step_flat(Eigen::Vector2f(static_cast<float>(target[0]), static_cast<float>(target[1])));
  EXPECT_TRUE(step.terminated);
  EXPECT_EQ(step.observation.size(), 24);

  const auto results = check_env([] { return std::make_unique<PaintEnv>(); }, 0);
  for (const auto& r : results) {
    EXPECT_EQ(r.status, CheckResult::Status::kPass) << r.name << ": " << r.detail;
  }
}

/// A 3-float env whose step `bad_step` (counted from 1 since construction)
/// returns `bad` as observation[1], or as the reward when `in_reward`.
class BlowsUp : public Env<Eigen::VectorXf, int> {
 public:
  BlowsUp(int bad_step, float bad, bool in_reward)
      : Env("BlowsUp", Box(3, -10.0f, 10.0f), Discrete(2)),
        bad_step_(bad_step),
        bad_(bad),
        in_reward_(in_reward) {}

 protected:
  void do_reset(std::optional<std::uint64_t>, ObservationRef<Eigen::VectorXf> out) override {
    out.setZero();
  }
  StepStatus do_step(const int&, ObservationRef<Eigen::VectorXf> out) override {
    out.setConstant(0.5f);
    const bool bad = ++steps_ == bad_step_;
    if (bad && !in_reward_) out[1] = bad_;
    return {bad && in_reward_ ? double(bad_) : 1.0, steps_ % 4 == 0, false};
  }

 private:
  int bad_step_, steps_ = 0;
  float bad_;
  bool in_reward_;
};

VectorEnv<int> two_that_blow_up(int bad_step, float bad, bool in_reward, AutoReset mode) {
  std::vector<std::unique_ptr<VectorEnv<int>::Single>> envs;
  envs.push_back(std::make_unique<BlowsUp>(1000, 0.0f, false));  // env 0 stays finite
  envs.push_back(std::make_unique<BlowsUp>(bad_step, bad, in_reward));
  VectorEnv<int> vec(std::move(envs), mode);
  vec.reset(0);
  return vec;
}

TEST(VectorEnv_Unit, ANonFiniteObservationOrRewardIsRefusedNamingItsEnvAndStep) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  for (const AutoReset mode : {AutoReset::kNextStep, AutoReset::kSameStep}) {
    for (const auto& [value, in_reward, quantity] :
         {std::tuple{nan, false, "observation[1] of env 1"},
          std::tuple{-inf, false, "observation[1] of env 1"},
          std::tuple{inf, true, "the reward of env 1"}}) {
      auto vec = two_that_blow_up(6, value, in_reward, mode);  // step 6: after an autoreset
      int steps = 0;
      try {
        for (; steps < 10; ++steps) vec.step({0, 1});
        ADD_FAILURE() << quantity << " went through";
      } catch (const NonFiniteStep& bad) {
        EXPECT_EQ(bad.quantity(), quantity);
        EXPECT_TRUE(in_reward ? std::isinf(bad.value()) : !std::isfinite(bad.value()));
        // Five steps of both envs before it (autoreset steps are not env steps),
        // and env 0's in the step that broke.
        EXPECT_EQ(bad.env_step(), 11);
        EXPECT_EQ(steps, mode == AutoReset::kNextStep ? 6 : 5);
        EXPECT_NE(std::string(bad.what()).find(quantity), std::string::npos) << bad.what();
      }
    }
  }
}

}  // namespace
}  // namespace rl
