// The rollout buffer: step-major rows, GAE over what was recorded, selection.
#include "rl/rollout_buffer.hpp"

#include <gtest/gtest.h>

namespace rl {
namespace {

TEST(RolloutBuffer_Unit, RecordsStepMajorAndComputesGaeOverIt) {
  // 2 steps of 2 envs; env 0 terminates at step 0, env 1 is cut by the time
  // limit at step 1 with a final value of 10. gamma 0.5, lambda 1.
  RolloutBuffer buffer(2, 2, 3, 0);
  EXPECT_EQ(buffer.rows(), 4);
  for (int t = 0; t < 2; ++t) {
    const auto obs = torch::full({2, 3}, float(t));
    buffer.record_policy(t, obs, torch::tensor({t, 1 - t}, torch::kLong), torch::zeros({2}));
    const float rewards[2] = {1.0f, 1.0f};
    buffer.record_rewards(t, rewards);
  }
  buffer.record_done(0, 0, true, false);
  buffer.record_done(1, 1, false, true);
  // V = 1 for env 0 and 2 for env 1 at both steps, and after the last.
  buffer.record_values(torch::tensor({1.0f, 2.0f, 1.0f, 2.0f}), torch::tensor({1.0f, 2.0f}));
  EXPECT_TRUE(torch::equal(buffer.next_values(0), torch::tensor({1.0f, 2.0f})))
      << "step 0 reached step 1's observations";
  buffer.next_values(1)[1] = 10.0f;  // env 1's final observation
  EXPECT_THROW(buffer.record_values(torch::zeros({3}), torch::zeros({2})), std::invalid_argument);
  buffer.compute_advantages(0.5, 1.0);
  const auto all = buffer.all();
  // Env 0: step 0 terminal, A = 1 - 1 = 0; step 1 (new episode), A = 1 + 0.5 * 1 - 1 = 0.5.
  // Env 1: step 1, A = 1 + 0.5 * 10 - 2 = 4; step 0, delta = 1 + 0.5 * 2 - 2 = 0, A = 0 + 0.5 * 4.
  EXPECT_TRUE(torch::allclose(all.advantages, torch::tensor({0.0f, 2.0f, 0.5f, 4.0f})))
      << all.advantages;
  EXPECT_TRUE(torch::allclose(all.returns, all.advantages + all.values));
  EXPECT_EQ(all.observations[2][0].item<float>(), 1.0f) << "row 2 is step 1, env 0";

  const auto picked = buffer.select(torch::tensor({3, 0}, torch::kLong));
  EXPECT_EQ(picked.actions[0].item<std::int64_t>(), 0);
  EXPECT_EQ(picked.actions[1].item<std::int64_t>(), 0);
  EXPECT_FLOAT_EQ(picked.advantages[0].item<float>(), 4.0f);
}

TEST(RolloutBuffer_Unit, ContinuousActionsAreRowsOfFloats) {
  RolloutBuffer buffer(3, 2, 4, 2);
  EXPECT_EQ(buffer.all().actions.sizes(), (torch::IntArrayRef{6, 2}));
  EXPECT_EQ(buffer.all().actions.scalar_type(), torch::kFloat32);
  EXPECT_THROW(RolloutBuffer(0, 2, 4, 2), std::invalid_argument);
}

}  // namespace
}  // namespace rl
