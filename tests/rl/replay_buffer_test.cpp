#include "rl/replay_buffer.hpp"

#include <gtest/gtest.h>
#include <torch/serialize.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <string>

#include "rl/n_step.hpp"
#include "tests/support/scratch.hpp"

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
  const auto path = testing::scratch_path("replay_buffer_test", "replay.pt");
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

namespace rl {
namespace {

// Image-shaped records: observation k holds k * 100 + j at flat index j, the next
// one its negation; action k is (k, k + 0.25, k + 0.5, ...); reward k.
constexpr int kChannels = 2, kHeight = 3, kWidth = 4, kPixels = kChannels * kHeight * kWidth;
const std::vector<int> kImage{kChannels, kHeight, kWidth};

torch::Tensor image_of(int k, float sign = 1.0f) {
  return sign * (torch::arange(kPixels, torch::kFloat32) + 100.0f * k)
                    .reshape({kChannels, kHeight, kWidth});
}

torch::Tensor action_of(int k, int dims) {
  return torch::arange(dims, torch::kFloat32) * 0.25f + static_cast<float>(k);
}

void add_image(ReplayBuffer& buffer, int k) {
  const torch::Tensor obs = image_of(k), next = image_of(k, -1.0f);
  const torch::Tensor action = action_of(k, buffer.action_dims());
  buffer.add(obs.data_ptr<float>(), action.data_ptr<float>(), float(k), next.data_ptr<float>(),
             /*terminated=*/k % 4 == 3, /*truncated=*/false, 0.9f);
}

// Every row of `batch` is exactly the record its reward names.
void expect_rows_exact(const ReplayBatch& batch, int dims) {
  for (std::int64_t b = 0; b < batch.rewards.size(0); ++b) {
    const int k = static_cast<int>(batch.rewards[b].item<float>());
    ASSERT_TRUE(torch::equal(batch.observations[b], image_of(k))) << "record " << k;
    ASSERT_TRUE(torch::equal(batch.next_observations[b], image_of(k, -1.0f))) << "record " << k;
    ASSERT_TRUE(torch::equal(batch.actions[b], action_of(k, dims))) << "record " << k;
    ASSERT_EQ(batch.terminated[b].item<float>(), k % 4 == 3 ? 1.0f : 0.0f);
  }
}

// The message of the exception of type E that `f` throws, or a note that it threw none.
template <class E>
std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const E& error) {
    return error.what();
  }
  return "(nothing thrown)";
}

bool mentions(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(ReplayBuffer_Unit, ImageObservationsAndContinuousActionsComeBackExactly) {
  ReplayBuffer buffer(16, kImage, ActionSpec::continuous(3), 2);
  EXPECT_EQ(buffer.observation_size(), kPixels);
  EXPECT_EQ(buffer.observation_shape(), kImage);
  EXPECT_EQ(buffer.action_dims(), 3);
  for (int k = 0; k < 10; ++k) add_image(buffer, k);
  const ReplayBatch batch = buffer.sample(400);
  EXPECT_EQ(batch.observations.sizes(), (std::vector<std::int64_t>{400, 2, 3, 4}));
  EXPECT_EQ(batch.next_observations.sizes(), (std::vector<std::int64_t>{400, 2, 3, 4}));
  EXPECT_EQ(batch.actions.sizes(), (std::vector<std::int64_t>{400, 3}));
  EXPECT_EQ(batch.actions.scalar_type(), torch::kFloat32);
  expect_rows_exact(batch, 3);
  std::set<float> seen;
  for (std::int64_t b = 0; b < 400; ++b) seen.insert(batch.rewards[b].item<float>());
  EXPECT_EQ(seen.size(), 10u) << "every stored record is reachable";
}

TEST(ReplayBuffer_Unit, ShapedBufferOverwritesItsOldestRecord) {
  ReplayBuffer buffer(3, kImage, ActionSpec::continuous(2), 3);
  for (int k = 0; k < 5; ++k) add_image(buffer, k);
  EXPECT_EQ(buffer.size(), 3);
  EXPECT_EQ(buffer.position(), 2);
  EXPECT_EQ(buffer.reward_at(0), 3.0f);
  EXPECT_EQ(buffer.reward_at(1), 4.0f);
  EXPECT_EQ(buffer.reward_at(2), 2.0f);
  const ReplayBatch batch = buffer.sample(200);
  expect_rows_exact(batch, 2);
  for (std::size_t b = 0; b < batch.indices.size(); ++b) {
    const float reward = batch.rewards[static_cast<std::int64_t>(b)].item<float>();
    ASSERT_GE(reward, 2.0f) << "records 0 and 1 were overwritten";
    ASSERT_EQ(reward, buffer.reward_at(batch.indices[b])) << "indices say where rows came from";
  }
}

TEST(ReplayBuffer_Unit, MultiDiscreteActionsAreInt64Rows) {
  ReplayBuffer buffer(8, {2}, ActionSpec::multi_discrete(2), 4);
  const float obs[2] = {0, 1};
  const Eigen::Vector2i from_eigen(3, -1);
  buffer.add(obs, from_eigen.data(), 0.0f, obs, false, false, 0.9f);
  const std::int64_t from_int64[2] = {7, 5};
  buffer.add(obs, from_int64, 1.0f, obs, false, false, 0.9f);
  const ReplayBatch batch = buffer.sample(50);
  EXPECT_EQ(batch.actions.scalar_type(), torch::kInt64);
  EXPECT_EQ(batch.actions.sizes(), (std::vector<std::int64_t>{50, 2}));
  for (std::int64_t b = 0; b < 50; ++b) {
    const bool first = batch.rewards[b].item<float>() == 0.0f;
    ASSERT_EQ(batch.actions[b][0].item<std::int64_t>(), first ? 3 : 7);
    ASSERT_EQ(batch.actions[b][1].item<std::int64_t>(), first ? -1 : 5);
  }
  EXPECT_EQ(ActionSpec::for_space(MultiDiscrete({4, 4, 2})), ActionSpec::multi_discrete(3));
  EXPECT_EQ(ActionSpec::for_space(Box({2, 3}, -1.0f, 1.0f)), ActionSpec::continuous(6));
  EXPECT_EQ(ActionSpec::for_space(Discrete(5)), ActionSpec::discrete());
}

TEST(ReplayBuffer_Unit, ActionsOfTheWrongKindAreRejected) {
  ReplayBuffer continuous(4, {2}, ActionSpec::continuous(3), 0);
  const float obs[2] = {0, 0};
  const float action[3] = {0, 0, 0};
  const int ints[3] = {0, 0, 0};
  EXPECT_TRUE(mentions(message_of<std::invalid_argument>(
                           [&] { continuous.add(obs, 1, 0.0f, obs, false, false, 0.9f); }),
                       "continuous (3 dims)"));
  EXPECT_THROW(continuous.add(obs, ints, 0.0f, obs, false, false, 0.9f), std::invalid_argument);
  ReplayBuffer discrete(4, 2, 0);
  EXPECT_THROW(discrete.add(obs, action, 0.0f, obs, false, false, 0.9f), std::invalid_argument);
  EXPECT_EQ(discrete.size(), 0) << "a rejected add stores nothing";
  discrete.add(obs, 0, 0.0f, obs, false, false, 0.9f);  // a literal 0 is still action 0
  EXPECT_EQ(discrete.size(), 1);
}

TEST(ReplayBuffer_Unit, RejectsBadShapesAndActionSizes) {
  auto invalid = [](const std::function<void()>& f) {
    return message_of<std::invalid_argument>(f);
  };
  EXPECT_TRUE(mentions(invalid([] {
                         ReplayBuffer(4, {2, 0, 3}, ActionSpec::discrete(), 0);
                       }),
                       "(2, 0, 3)"));
  EXPECT_TRUE(
      mentions(invalid([] { ReplayBuffer(4, {-5}, ActionSpec::discrete(), 0); }), "size -5"));
  EXPECT_TRUE(
      mentions(invalid([] { ReplayBuffer(4, {}, ActionSpec::discrete(), 0); }), "no dimensions"));
  EXPECT_TRUE(
      mentions(invalid([] { ReplayBuffer(4, {2}, ActionSpec::continuous(0), 0); }), "0 dims"));
  EXPECT_TRUE(mentions(invalid([] {
                         ReplayBuffer(4, {2}, {ActionSpec::Kind::kDiscrete, 2}, 0);
                       }),
                       "2 dims"));
  EXPECT_TRUE(mentions(invalid([] { ReplayBuffer(-1, kImage, ActionSpec::discrete(), 0); }), "-1"));
  EXPECT_TRUE(mentions(invalid([] { ReplayBuffer(4, -2, 0); }), "-2"));
}

TEST(ReplayBuffer_Unit, ShapedContinuousPrioritizedBufferSurvivesSaveAndLoad) {
  const auto path = testing::scratch_path("rl_torch_tests", "replay_image.pt");
  const PrioritizedReplay prioritized{true, 0.7, 1e-6};
  ReplayBuffer a(6, kImage, ActionSpec::continuous(3), 5, prioritized);
  for (int k = 0; k < 8; ++k) add_image(a, k);
  a.update_priorities({0, 2, 5}, torch::tensor({3.0, 0.5, 2.0}));
  a.save(path);
  ReplayBuffer b(6, kImage, ActionSpec::continuous(3), 99, prioritized);
  b.load(path);
  EXPECT_EQ(b.size(), 6);
  EXPECT_EQ(b.position(), 2);
  for (std::int64_t i = 0; i < 6; ++i) {
    EXPECT_EQ(b.probability(i), a.probability(i));
    EXPECT_EQ(b.reward_at(i), a.reward_at(i));
  }
  const ReplayBatch x = a.sample(32, 0.4), y = b.sample(32, 0.4);
  EXPECT_EQ(x.indices, y.indices) << "same generator state";
  EXPECT_TRUE(torch::equal(x.observations, y.observations));
  EXPECT_TRUE(torch::equal(x.next_observations, y.next_observations));
  EXPECT_TRUE(torch::equal(x.actions, y.actions));
  EXPECT_TRUE(torch::equal(x.weights, y.weights));
  expect_rows_exact(y, 3);
  // New records after a load still go where the saved buffer would have put them.
  add_image(a, 8);
  add_image(b, 8);
  EXPECT_EQ(b.reward_at(2), 8.0f);
  EXPECT_EQ(b.probability(2), a.probability(2));
}

TEST(ReplayBuffer_Unit, LoadNamesTheFileAndWhatDiffers) {
  const auto path = testing::scratch_path("rl_torch_tests", "replay_mismatch.pt");
  ReplayBuffer saved(6, kImage, ActionSpec::continuous(3), 5);
  add_image(saved, 0);
  saved.save(path);
  auto load_error = [&](ReplayBuffer buffer) {
    return message_of<std::runtime_error>([&] { buffer.load(path); });
  };
  const std::string flat = load_error(ReplayBuffer(6, kPixels, 0));
  EXPECT_TRUE(mentions(flat, path.string())) << flat;
  EXPECT_TRUE(mentions(flat, "observations (2, 3, 4), continuous (3 dims)")) << flat;
  EXPECT_TRUE(mentions(flat, "observations (24,), discrete")) << flat;
  const std::string dims = load_error(ReplayBuffer(6, kImage, ActionSpec::continuous(2), 0));
  EXPECT_TRUE(mentions(dims, "continuous (2 dims)")) << dims;
  const std::string shape = load_error(ReplayBuffer(6, {4, 3, 2}, ActionSpec::continuous(3), 0));
  EXPECT_TRUE(mentions(shape, "(4, 3, 2)")) << shape;
  const std::string capacity = load_error(ReplayBuffer(7, kImage, ActionSpec::continuous(3), 0));
  EXPECT_TRUE(mentions(capacity, "capacity 7")) << capacity;
  const std::string priorities = load_error(
      ReplayBuffer(6, kImage, ActionSpec::continuous(3), 0, PrioritizedReplay{true, 0.6, 1e-6}));
  EXPECT_TRUE(mentions(priorities, "prioritized replay off")) << priorities;
}

// Writes what save() wrote before files had a format entry (flat observations,
// discrete actions), column for column.
void save_format_1(const std::filesystem::path& path, std::int64_t capacity, int obs_size,
                   const torch::Tensor& format = {}) {
  torch::serialize::OutputArchive archive;
  const auto floats = torch::TensorOptions().dtype(torch::kFloat32);
  archive.write("observations",
                torch::arange(capacity * obs_size, floats).reshape({capacity, obs_size}));
  archive.write("next_observations",
                -torch::arange(capacity * obs_size, floats).reshape({capacity, obs_size}));
  archive.write("actions", torch::arange(capacity, torch::kInt64));
  archive.write("rewards", torch::arange(capacity, floats) * 10.0f);
  archive.write("terminated", torch::zeros({capacity}, floats));
  archive.write("truncated", torch::zeros({capacity}, floats));
  archive.write("discounts", torch::full({capacity}, 0.99f, floats));
  archive.write("size", torch::tensor(capacity - 1));
  archive.write("priorities", torch::tensor(std::vector<double>{}, torch::kFloat64));
  archive.write("max_priority", torch::tensor(1.0, torch::kFloat64));
  archive.write("position", torch::tensor(capacity - 1));
  std::ostringstream rng_state;
  rng_state << Rng(17);
  const std::string text = rng_state.str();
  archive.write("rng", torch::from_blob(const_cast<char*>(text.data()),
                                        {static_cast<std::int64_t>(text.size())}, torch::kInt8)
                           .clone());
  if (format.defined()) archive.write("format", format);
  archive.save_to(path.string());
}

TEST(ReplayBuffer_Unit, LoadsFilesSavedBeforeFormatVersions) {
  const auto path = testing::scratch_path("rl_torch_tests", "replay_format_1.pt");
  save_format_1(path, 4, 2);
  ReplayBuffer buffer(4, 2, 0);
  buffer.load(path);
  EXPECT_EQ(buffer.size(), 3);
  EXPECT_EQ(buffer.position(), 3);
  const ReplayBatch batch = buffer.sample(100);
  for (std::int64_t b = 0; b < 100; ++b) {
    const std::int64_t i = batch.indices[static_cast<std::size_t>(b)];
    ASSERT_LT(i, 3);
    ASSERT_EQ(batch.actions[b].item<std::int64_t>(), i);
    ASSERT_EQ(batch.rewards[b].item<float>(), 10.0f * i);
    ASSERT_EQ(batch.observations[b][1].item<float>(), 2.0f * i + 1);
  }
  // The generator came from the file: a buffer seeded 17 draws the same indices.
  ReplayBuffer seeded(4, 2, 17);
  seeded.load(path);
  ReplayBuffer fresh(4, 2, 17);
  for (int k = 0; k < 3; ++k) {
    const float obs[2] = {0, 0};
    fresh.add(obs, k, 0.0f, obs, false, false, 0.99f);
  }
  EXPECT_EQ(seeded.sample(20).indices, fresh.sample(20).indices);

  const std::string continuous = message_of<std::runtime_error>(
      [&] { ReplayBuffer(4, {2}, ActionSpec::continuous(2), 0).load(path); });
  EXPECT_TRUE(mentions(continuous, "observations (2,), discrete actions")) << continuous;

  const auto future = testing::scratch_path("rl_torch_tests", "replay_format_99.pt");
  save_format_1(future, 4, 2, torch::tensor(std::int64_t{99}));
  const std::string version =
      message_of<std::runtime_error>([&] { ReplayBuffer(4, 2, 0).load(future); });
  EXPECT_TRUE(mentions(version, "format 99")) << version;
  EXPECT_TRUE(mentions(version, future.string())) << version;
}

TEST(PrioritizedReplay_Unit, WorksForImageObservationsAndContinuousActions) {
  ReplayBuffer buffer(4, kImage, ActionSpec::continuous(2), 3,
                      PrioritizedReplay{true, /*alpha=*/1.0, /*epsilon=*/1e-9});
  for (int k = 0; k < 4; ++k) add_image(buffer, k);
  buffer.update_priorities({0, 1, 2, 3}, torch::tensor({1.0, -1.0, 2.0, 4.0}));
  const ReplayBatch batch = buffer.sample(8000, /*beta=*/1.0);
  std::vector<int> counts(4, 0);
  for (auto i : batch.indices) ++counts[static_cast<std::size_t>(i)];
  EXPECT_NEAR(counts[0], 1000, 120);
  EXPECT_NEAR(counts[2], 2000, 150);
  EXPECT_NEAR(counts[3], 4000, 150);
  for (std::size_t b = 0; b < batch.indices.size(); ++b) {
    ASSERT_EQ(batch.rewards[static_cast<std::int64_t>(b)].item<float>(), float(batch.indices[b]));
    const double expected =
        (4 * buffer.probability(0)) / (4 * buffer.probability(batch.indices[b]));
    ASSERT_NEAR(batch.weights[static_cast<std::int64_t>(b)].item<float>(), expected, 1e-5);
  }
  expect_rows_exact(batch, 2);
}

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kUnderAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kUnderAddressSanitizer = true;
#else
constexpr bool kUnderAddressSanitizer = false;
#endif
#else
constexpr bool kUnderAddressSanitizer = false;
#endif

/// This process's resident memory, in bytes.
std::size_t resident_bytes() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stoull(line.substr(6)) * 1024;
  }
  return 0;
}

TEST(ReplayBuffer_Unit, ItsMemoryIsItsCapacityTimesATransitionAllocatedOnceAndNeverMore) {
  // 84-float observations, a discrete action: 2 * 84 * 4 + 8 + 4 * 4 = 696 bytes.
  constexpr std::int64_t kCapacity = 100'000;
  (void)torch::zeros({1024});  // LibTorch's own first allocations, outside the measure
  const double before = static_cast<double>(resident_bytes());
  ReplayBuffer buffer(kCapacity, 84, 1);
  EXPECT_EQ(buffer.transition_bytes(), 696u);
  EXPECT_EQ(buffer.bytes(), kCapacity * buffer.transition_bytes());
  const double made = static_cast<double>(resident_bytes());
  // Filled twice over (so every record is overwritten once): not a byte more.
  std::vector<float> observation(84, 0.5f), next(84, -0.5f);
  for (std::int64_t k = 0; k < 2 * kCapacity; ++k) {
    observation[0] = static_cast<float>(k);
    buffer.add(observation.data(), k % 4, 1.0f, next.data(), k % 100 == 0, false, 0.99f);
  }
  const double filled = static_cast<double>(resident_bytes());
  const double expected = static_cast<double>(buffer.bytes());
  if (kUnderAddressSanitizer) {
    // Its shadow memory and allocator grow as the buffer is touched, so
    // resident memory says nothing of the buffer's own here.
    std::printf("resident memory not compared under AddressSanitizer\n");
  } else {
    EXPECT_GT(made - before, 0.95 * expected) << "allocated lazily?";
    EXPECT_LT(made - before, 1.1 * expected);
    EXPECT_LT(filled - made, 0.02 * expected) << "adding transitions allocated memory";
  }

  // The other layouts: float actions, several int64s, and the sum tree.
  EXPECT_EQ(ReplayBuffer(10, {3, 2}, ActionSpec::continuous(2), 1).transition_bytes(),
            2 * 6 * 4 + 2 * 4 + 16u);
  EXPECT_EQ(ReplayBuffer(10, {5}, ActionSpec::multi_discrete(3), 1).transition_bytes(),
            2 * 5 * 4 + 3 * 8 + 16u);
  PrioritizedReplay prioritized;
  prioritized.enabled = true;
  const ReplayBuffer tree(1000, 4, 1, prioritized);
  EXPECT_EQ(tree.bytes(), 1000 * tree.transition_bytes() + 2 * 1024 * sizeof(double));
}

}  // namespace
}  // namespace rl
