#include "rl/replay_buffer.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "rl/n_step.hpp"

namespace rl {
namespace {

void add_numbered(ReplayBuffer& buffer, int k, bool terminated = false, bool truncated = false) {
  const float obs[2] = {float(k), float(-k)};
  const float next[2] = {float(k + 1), float(-k - 1)};
  buffer.add(obs, k % 3, float(k), next, terminated, truncated, 0.99f);
}

TEST(ReplayBuffer_Unit, OverwritesItsOldestRecord) {
  ReplayBuffer buffer(3, 2, 0);
  for (int k = 0; k < 5; ++k) add_numbered(buffer, k);
  EXPECT_EQ(buffer.size(), 3);
  EXPECT_EQ(buffer.position(), 2);
  // Records 0 and 1 were overwritten by 3 and 4, in that order.
  EXPECT_EQ(buffer.reward_at(0), 3.0f);
  EXPECT_EQ(buffer.reward_at(1), 4.0f);
  EXPECT_EQ(buffer.reward_at(2), 2.0f);
}

TEST(ReplayBuffer_Unit, SamplesOnlyStoredTransitionsWithMatchingFields) {
  ReplayBuffer buffer(100, 2, 1);
  for (int k = 0; k < 10; ++k) add_numbered(buffer, k, /*terminated=*/k == 4, /*truncated=*/k == 7);
  const auto batch = buffer.sample(500);
  std::set<int> seen;
  for (int b = 0; b < 500; ++b) {
    const float reward = batch.rewards[b].item<float>();
    const int k = static_cast<int>(reward);
    seen.insert(k);
    ASSERT_GE(k, 0);
    ASSERT_LT(k, 10);
    EXPECT_EQ(batch.observations[b][0].item<float>(), reward);
    EXPECT_EQ(batch.next_observations[b][1].item<float>(), -reward - 1);
    EXPECT_EQ(batch.actions[b].item<std::int64_t>(), k % 3);
    EXPECT_EQ(batch.terminated[b].item<float>(), k == 4 ? 1.0f : 0.0f)
        << "truncation (k = 7) must not read as termination";
    EXPECT_FLOAT_EQ(batch.discounts[b].item<float>(), 0.99f);
  }
  EXPECT_EQ(seen.size(), 10u) << "uniform sampling reaches every record";
  EXPECT_TRUE(buffer.truncated_at(7));
}

TEST(ReplayBuffer_Unit, SaveAndLoadRestoreContentsAndSampling) {
  const auto path =
      std::filesystem::temp_directory_path() / ("rl_replay_" + std::to_string(::getpid()) + ".pt");
  ReplayBuffer a(8, 2, 5);
  for (int k = 0; k < 6; ++k) add_numbered(a, k);
  a.save(path);
  ReplayBuffer b(8, 2, 99);
  b.load(path);
  EXPECT_EQ(b.size(), 6);
  EXPECT_EQ(b.position(), 6);
  EXPECT_TRUE(torch::equal(a.sample(16).rewards, b.sample(16).rewards)) << "same generator state";
  ReplayBuffer wrong(4, 2, 0);
  EXPECT_THROW(wrong.load(path), std::runtime_error);
}

TEST(ReplayBuffer_Unit, RejectsBadUse) {
  EXPECT_THROW(ReplayBuffer(0, 2, 0), std::invalid_argument);
  ReplayBuffer empty(4, 2, 0);
  EXPECT_THROW(empty.sample(1), std::logic_error);
}

// gamma 0.5, n 2: transition t leaves with r_t + 0.5 r_{t+1} and discount 0.25.
TEST(NStep_Unit, DiscountedSumsAndEpisodeEnds) {
  NStepAccumulator acc(1, 2, 0.5, 1);
  std::vector<NStepTransition> out;
  std::vector<float> firsts, nexts;
  auto sink = [&](const NStepTransition& t) {
    out.push_back(t);
    firsts.push_back(*t.observation);
    nexts.push_back(*t.next_observation);
  };
  const float o[5] = {0, 1, 2, 3, 4};
  acc.add(0, &o[0], 0, 1.0f, &o[1], false, false, sink);
  EXPECT_TRUE(out.empty()) << "held back until two steps are known";
  acc.add(0, &o[1], 1, 2.0f, &o[2], false, false, sink);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_FLOAT_EQ(out[0].reward, 1.0f + 0.5f * 2.0f);
  EXPECT_FLOAT_EQ(out[0].discount, 0.25f);
  EXPECT_EQ(firsts[0], 0.0f);
  EXPECT_EQ(nexts[0], 2.0f);
  // A truncation flushes what is held, still bootstrapping from the final observation.
  acc.add(0, &o[2], 0, 4.0f, &o[3], false, /*truncated=*/true, sink);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_FLOAT_EQ(out[1].reward, 2.0f + 0.5f * 4.0f);
  EXPECT_FLOAT_EQ(out[2].reward, 4.0f);
  EXPECT_FLOAT_EQ(out[2].discount, 0.5f);
  EXPECT_FALSE(out[2].terminated);
  EXPECT_TRUE(out[2].truncated);
  EXPECT_EQ(nexts[2], 3.0f);
  // A termination flushes too, and marks every flushed transition terminal.
  acc.add(0, &o[3], 0, 1.0f, &o[4], true, false, sink);
  ASSERT_EQ(out.size(), 4u);
  EXPECT_TRUE(out[3].terminated);
}

}  // namespace
}  // namespace rl

namespace rl {
namespace {

TEST(PrioritizedReplay_Unit, SamplesInProportionToPriorityAndWeighsBack) {
  ReplayBuffer buffer(4, 2, 3, PrioritizedReplay{true, /*alpha=*/1.0, /*epsilon=*/1e-9});
  for (int k = 0; k < 4; ++k) add_numbered(buffer, k);
  // Priorities 1, 1, 2, 4 (|TD error| + epsilon, alpha 1): probabilities 1/8, 1/8, 2/8, 4/8.
  buffer.update_priorities({0, 1, 2, 3}, torch::tensor({1.0, -1.0, 2.0, 4.0}));
  EXPECT_NEAR(buffer.probability(3), 0.5, 1e-9);
  std::vector<int> counts(4, 0);
  const auto batch = buffer.sample(8000, /*beta=*/1.0);
  for (auto i : batch.indices) ++counts[static_cast<std::size_t>(i)];
  EXPECT_NEAR(counts[0], 1000, 120);
  EXPECT_NEAR(counts[2], 2000, 150);
  EXPECT_NEAR(counts[3], 4000, 150);
  // beta 1: weight (N P)^-1 normalised by the largest, so the rarest gets 1.
  for (int b = 0; b < 8000; ++b) {
    const auto i = batch.indices[static_cast<std::size_t>(b)];
    const double expected = (4 * buffer.probability(0)) / (4 * buffer.probability(i));
    ASSERT_NEAR(batch.weights[b].item<float>(), expected, 1e-5);
  }
}

TEST(PrioritizedReplay_Unit, NewTransitionsGetTheHighestPriority) {
  ReplayBuffer buffer(8, 2, 4, PrioritizedReplay{true, 1.0, 1e-9});
  add_numbered(buffer, 0);
  buffer.update_priorities({0}, torch::tensor({5.0}));
  add_numbered(buffer, 1);
  EXPECT_NEAR(buffer.probability(1), 0.5, 1e-9);
  const ReplayBuffer uniform(8, 2, 4);
  EXPECT_FALSE(uniform.prioritized());
}

}  // namespace
}  // namespace rl
