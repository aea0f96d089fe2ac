#include "rl/spaces.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

namespace rl {
namespace {

// The message of the std::invalid_argument that `make` throws, or a note that it
// threw none.
std::string invalid_argument_from(const std::function<void()>& make) {
  try {
    make();
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "(no std::invalid_argument thrown)";
}

// EXPECT that `make` throws std::invalid_argument whose message contains `part`.
#define EXPECT_INVALID(make, part)                                          \
  do {                                                                      \
    const std::string message = invalid_argument_from([&] { (make); });     \
    EXPECT_NE(message.find(part), std::string::npos)                        \
        << "expected a message containing '" << (part) << "': " << message; \
  } while (false)

TEST(Discrete_Unit, ContainsExactlyItsRange) {
  const Discrete space(4, /*start=*/2);
  EXPECT_FALSE(space.contains(1));
  EXPECT_TRUE(space.contains(2));
  EXPECT_TRUE(space.contains(5));
  EXPECT_FALSE(space.contains(6));
}

TEST(Discrete_Unit, SamplesEveryValueAboutEquallyOften) {
  const Discrete space(4);
  Rng rng(1);
  std::vector<int> counts(4, 0);
  for (int i = 0; i < 40000; ++i) {
    const int value = space.sample(rng);
    ASSERT_TRUE(space.contains(value));
    ++counts[value];
  }
  for (int c : counts) EXPECT_NEAR(c, 10000, 400);
}

TEST(Discrete_Unit, RejectsNonPositiveSize) {
  EXPECT_THROW(Discrete(0), std::invalid_argument);
  EXPECT_THROW(Discrete(-3), std::invalid_argument);
}

TEST(Box_Unit, ContainsChecksSizeBoundsAndNan) {
  const Box box(Eigen::Vector2f(-1, 0), Eigen::Vector2f(1, 2));
  EXPECT_TRUE(box.contains(Eigen::Vector2f(0, 2)));
  EXPECT_FALSE(box.contains(Eigen::Vector2f(0, 2.01f)));
  EXPECT_FALSE(box.contains(Eigen::Vector3f(0, 0, 0)));
  EXPECT_FALSE(box.contains(Eigen::Vector2f(std::nanf(""), 1)));
}

TEST(Box_Unit, SamplesStayInsideBoundedAndHalfBoundedDimensions) {
  const float inf = std::numeric_limits<float>::infinity();
  const Box box(Eigen::Vector3f(-1, 0, -inf), Eigen::Vector3f(1, inf, inf));
  Rng rng(2);
  double mean_bounded = 0;
  for (int i = 0; i < 10000; ++i) {
    const auto x = box.sample(rng);
    ASSERT_TRUE(box.contains(x));
    ASSERT_GE(x[1], 0.0f);
    mean_bounded += x[0] / 10000.0;
  }
  EXPECT_NEAR(mean_bounded, 0.0, 0.05);
}

TEST(Box_Unit, RejectsInvertedOrMismatchedBounds) {
  EXPECT_THROW(Box(Eigen::Vector2f(1, 0), Eigen::Vector2f(0, 1)), std::invalid_argument);
  EXPECT_THROW(Box(Eigen::Vector2f(0, 0), Eigen::Vector3f(1, 1, 1)), std::invalid_argument);
}

TEST(Box_Unit, RejectsNonPositiveSizes) {
  EXPECT_INVALID(Box(-3, 0.0f, 1.0f), "-3");
  EXPECT_INVALID(Box(0, 0.0f, 1.0f), "got 0");
}

TEST(Box_Unit, VectorBoxesHaveAOneDimensionalShape) {
  EXPECT_EQ(Box(3, 0.0f, 1.0f).shape, std::vector<int>{3});
  EXPECT_EQ(Box(Eigen::Vector2f(-1, 0), Eigen::Vector2f(1, 2)).shape, std::vector<int>{2});
}

TEST(Box_Unit, ShapedBoxHoldsTheProductOfItsShapeInRowMajorOrder) {
  const Box image({4, 10, 10}, 0.0f, 1.0f);
  EXPECT_EQ(image.size(), 400);
  EXPECT_EQ(image.shape, (std::vector<int>{4, 10, 10}));
  Eigen::VectorXf value = Eigen::VectorXf::Constant(400, 0.5f);
  EXPECT_TRUE(image.contains(value));
  value[(3 * 10 + 9) * 10 + 9] = 1.5f;  // element (3, 9, 9), the last one
  EXPECT_FALSE(image.contains(value));
  EXPECT_FALSE(image.contains(Eigen::VectorXf::Constant(399, 0.5f)));

  // Per-element bounds in row-major order: row 1 of a (2, 3) box is [0, 2].
  Eigen::VectorXf low(6), high(6);
  low << -1, -1, -1, 0, 0, 0;
  high << 1, 1, 1, 2, 2, 2;
  const Box rows({2, 3}, low, high);
  Rng rng(7);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::VectorXf x = rows.sample(rng);
    ASSERT_TRUE(rows.contains(x));
    ASSERT_GE(x.tail(3).minCoeff(), 0.0f);
  }
}

TEST(Box_Unit, RejectsShapesThatDoNotMatchTheBounds) {
  EXPECT_INVALID(Box({2, 3}, Eigen::VectorXf::Zero(5), Eigen::VectorXf::Ones(5)), "(2, 3)");
  EXPECT_INVALID(Box({2, 3}, Eigen::VectorXf::Zero(5), Eigen::VectorXf::Ones(5)), "6 elements");
  EXPECT_INVALID(Box({4, -10, 10}, 0.0f, 1.0f), "-10");
  EXPECT_INVALID(Box({4, 0, 10}, 0.0f, 1.0f), "size 0");
  EXPECT_INVALID(Box(std::vector<int>{}, 0.0f, 1.0f), "at least one dimension");
}

TEST(Box_Unit, DescribesAndSerialisesItsShapeAsGymnasiumDoes) {
  const Space image = Box({4, 10, 10}, 0.0f, 1.0f);
  EXPECT_EQ(describe(image), "Box(0.0, 1.0, (4, 10, 10), float32)");
  EXPECT_EQ(to_json(image)["shape"], nlohmann::json({4, 10, 10}));
  EXPECT_EQ(to_json(image)["low"].size(), 400u) << "bounds are flat, row-major";
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_EQ(describe(Space(Box(4, -inf, inf))), "Box(-inf, inf, (4,), float32)");
  EXPECT_EQ(describe(Space(Box(Eigen::Vector2f(-1, 0), Eigen::Vector2f(1, 2.5f)))),
            "Box([-1.0 0.0], [1.0 2.5], (2,), float32)");
  EXPECT_EQ(to_json(Space(Box(3, 0.0f, 1.0f)))["shape"], nlohmann::json({3}));
}

TEST(MultiDiscrete_Unit, ContainsExactlyItsRanges) {
  const MultiDiscrete space({3, 2}, /*start=*/{1, -1});
  EXPECT_EQ(space.size(), 2);
  EXPECT_TRUE(space.contains(Eigen::Vector2i(1, -1)));
  EXPECT_TRUE(space.contains(Eigen::Vector2i(3, 0)));
  EXPECT_FALSE(space.contains(Eigen::Vector2i(4, 0)));
  EXPECT_FALSE(space.contains(Eigen::Vector2i(0, 0)));
  EXPECT_FALSE(space.contains(Eigen::Vector2i(1, 1)));
  EXPECT_FALSE(space.contains(Eigen::Vector3i(1, 0, 0)));
  EXPECT_EQ(MultiDiscrete({5, 5}).start, Eigen::Vector2i(0, 0)) << "start defaults to zeros";
}

TEST(MultiDiscrete_Unit, SamplesStayInsideAndReachEveryValue) {
  const MultiDiscrete space({3, 1, 4}, {0, 7, -2});
  Rng rng(3);
  std::vector<std::set<int>> seen(3);
  for (int i = 0; i < 5000; ++i) {
    const Eigen::VectorXi x = space.sample(rng);
    ASSERT_TRUE(space.contains(x)) << x.transpose();
    for (int d = 0; d < 3; ++d) seen[static_cast<std::size_t>(d)].insert(x[d]);
  }
  EXPECT_EQ(seen[0], (std::set<int>{0, 1, 2}));
  EXPECT_EQ(seen[1], (std::set<int>{7}));
  EXPECT_EQ(seen[2], (std::set<int>{-2, -1, 0, 1}));
}

TEST(MultiDiscrete_Unit, RejectsBadConstruction) {
  EXPECT_INVALID(MultiDiscrete({3, 0}), "element 1 = 0");
  EXPECT_INVALID(MultiDiscrete({3, -2}), "element 1 = -2");
  EXPECT_INVALID(MultiDiscrete({}), "empty");
  EXPECT_INVALID(MultiDiscrete({3, 2}, {0, 0, 0}), "start [0, 0, 0]");
}

TEST(MultiDiscrete_Unit, DescribesAndSerialisesAsGymnasiumDoes) {
  EXPECT_EQ(describe(Space(MultiDiscrete({3, 2}))), "MultiDiscrete([3 2])");
  EXPECT_EQ(describe(Space(MultiDiscrete({3, 2}, {1, 0}))), "MultiDiscrete([3 2], start=[1 0])");
  const auto json = to_json(Space(MultiDiscrete({3, 2}, {1, 0})));
  EXPECT_EQ(json["type"], "MultiDiscrete");
  EXPECT_EQ(json["nvec"], nlohmann::json({3, 2}));
  EXPECT_EQ(json["start"], nlohmann::json({1, 0}));
  EXPECT_EQ(json["shape"], nlohmann::json({2}));
}

TEST(Spaces_Unit, GenericContainsAndSampleCheckTheValueType) {
  const Space discrete = Discrete(3);
  const Space multi = MultiDiscrete({2, 2});
  const Space box = Box(2, 0.0f, 1.0f);
  Rng rng(4);
  for (const Space* space : {&discrete, &multi, &box}) {
    for (int i = 0; i < 200; ++i) ASSERT_TRUE(contains(*space, sample(*space, rng)));
  }
  EXPECT_TRUE(contains(discrete, SpaceValue(2)));
  EXPECT_FALSE(contains(discrete, SpaceValue(3)));
  EXPECT_FALSE(contains(discrete, SpaceValue(Eigen::VectorXf(Eigen::VectorXf::Zero(1)))))
      << "a float vector is not a Discrete value";
  EXPECT_FALSE(contains(box, SpaceValue(Eigen::VectorXi(Eigen::VectorXi::Zero(2)))));
  EXPECT_TRUE(contains(multi, SpaceValue(Eigen::VectorXi(Eigen::VectorXi::Ones(2)))));
}

// Two agents of a Level-Based-Foraging-like env: a grid observation each and six
// actions each.
Dict two_agents() {
  return Dict({{"agent_0", Box({3, 5, 5}, 0.0f, 1.0f)}, {"agent_1", Discrete(6)}});
}

TEST(Dict_Unit, KeepsItsKeysInOrderAndFindsThem) {
  const Dict spaces = two_agents();
  EXPECT_EQ(spaces.size(), 2);
  EXPECT_EQ(spaces.keys(), (std::vector<std::string>{"agent_0", "agent_1"}));
  EXPECT_EQ(spaces.index_of("agent_1"), 1);
  EXPECT_EQ(discrete_size(spaces.at("agent_1"), "agent_1 actions"), 6);
  EXPECT_EQ(std::get<Box>(spaces.at("agent_0")).shape, (std::vector<int>{3, 5, 5}));
  EXPECT_INVALID(spaces.at("agent_7"), "agent_7");
  // Order as given, not sorted.
  EXPECT_EQ(Dict({{"b", Discrete(2)}, {"a", Discrete(2)}}).keys()[0], "b");
}

TEST(Dict_Unit, SamplesStayInsideAndContainsChecksEveryEntry) {
  const Dict spaces = two_agents();
  Rng rng(5);
  for (int i = 0; i < 500; ++i) ASSERT_TRUE(spaces.contains(spaces.sample(rng)));
  std::vector<SpaceValue> values = spaces.sample(rng);
  values[1] = 6;
  EXPECT_FALSE(spaces.contains(values)) << "6 is outside Discrete(6)";
  values[1] = 5;
  EXPECT_TRUE(spaces.contains(values));
  values.pop_back();
  EXPECT_FALSE(spaces.contains(values)) << "one value per key";
}

TEST(Dict_Unit, RejectsEmptyDuplicateAndBlankKeys) {
  EXPECT_INVALID(Dict({}), "at least one");
  EXPECT_INVALID(Dict({{"a", Discrete(2)}, {"a", Discrete(3)}}), "'a' appears twice");
  EXPECT_INVALID(Dict({{"", Discrete(2)}}), "empty key");
}

TEST(Dict_Unit, DescribesAndSerialisesInOrder) {
  EXPECT_EQ(describe(Dict({{"agent_0", Discrete(6)}, {"agent_1", MultiDiscrete({2, 2})}})),
            "Dict('agent_0': Discrete(6), 'agent_1': MultiDiscrete([2 2]))");
  const auto json = to_json(Dict({{"z", Discrete(6)}, {"a", Box(2, 0.0f, 1.0f)}}));
  EXPECT_EQ(json["type"], "Dict");
  EXPECT_EQ(json["keys"], nlohmann::json({"z", "a"}));
  EXPECT_EQ(json["spaces"]["z"]["n"], 6);
  EXPECT_EQ(json["spaces"]["a"]["type"], "Box");
}

TEST(Tuple_Unit, SamplesContainsDescribeAndJson) {
  const Tuple spaces({Discrete(2), Box({2, 2}, -1.0f, 1.0f)});
  Rng rng(6);
  for (int i = 0; i < 500; ++i) ASSERT_TRUE(spaces.contains(spaces.sample(rng)));
  EXPECT_FALSE(
      spaces.contains({SpaceValue(2), SpaceValue(Eigen::VectorXf(Eigen::VectorXf::Zero(4)))}));
  EXPECT_TRUE(
      spaces.contains({SpaceValue(1), SpaceValue(Eigen::VectorXf(Eigen::VectorXf::Zero(4)))}));
  EXPECT_FALSE(spaces.contains({SpaceValue(1)}));
  EXPECT_EQ(describe(spaces), "Tuple(Discrete(2), Box(-1.0, 1.0, (2, 2), float32))");
  const auto json = to_json(spaces);
  EXPECT_EQ(json["type"], "Tuple");
  EXPECT_EQ(json["spaces"][1]["shape"], nlohmann::json({2, 2}));
  EXPECT_INVALID(Tuple({}), "at least one");
}

TEST(ActionMask_Unit, SamplesOnlyLegalActionsAndReachesAllOfThem) {
  const Discrete space(6, /*start=*/1);
  ActionMask mask(space, {1, 0, 0, 1, 0, 1});  // values 1, 4 and 6 legal
  EXPECT_EQ(mask.num_legal(), 3);
  EXPECT_TRUE(mask.legal(4));
  EXPECT_FALSE(mask.legal(2));
  EXPECT_FALSE(mask.legal(0)) << "outside the space";
  EXPECT_FALSE(mask.legal(7)) << "outside the space";
  Rng rng(8);
  std::map<int, int> counts;
  for (int i = 0; i < 6000; ++i) {
    const int action = mask.sample(rng);
    ASSERT_TRUE(mask.legal(action)) << action;
    ++counts[action];
  }
  ASSERT_EQ(counts.size(), 3u);
  for (const auto& [action, count] : counts) EXPECT_NEAR(count, 2000, 200) << action;

  mask.set(4, false);
  mask.set(6, false);
  for (int i = 0; i < 100; ++i) ASSERT_EQ(mask.sample(rng), 1) << "the only legal value";
  EXPECT_INVALID(mask.set(7, true), "value 7");
}

TEST(ActionMask_Unit, ThrowsWhenNoActionIsLegal) {
  ActionMask mask(Discrete(3));
  EXPECT_EQ(mask.num_legal(), 3) << "everything legal by default";
  for (int a = 0; a < 3; ++a) mask.set(a, false);
  EXPECT_FALSE(mask.any());
  Rng rng(9);
  EXPECT_INVALID(mask.sample(rng), "Discrete(3)");
}

TEST(ActionMask_Unit, RejectsMalformedFlags) {
  EXPECT_INVALID(ActionMask(Discrete(3), {1, 0}), "2 flags");
  EXPECT_INVALID(ActionMask(Discrete(2), {1, 2}), "flag 1 is 2");
  EXPECT_EQ(ActionMask(Discrete(2), {0, 1}).flags(), (std::vector<std::uint8_t>{0, 1}));
}

TEST(Spaces_Unit, DescribeAndJson) {
  EXPECT_EQ(describe(Space(Discrete(16))), "Discrete(16)");
  const auto json = to_json(Space(Box(2, -1.0f, std::numeric_limits<float>::infinity())));
  EXPECT_EQ(json["type"], "Box");
  EXPECT_EQ(json["shape"][0], 2);
  EXPECT_TRUE(json["high"][0].is_null());
  EXPECT_EQ(discrete_size(Space(Discrete(5)), "x"), 5);
  EXPECT_THROW(discrete_size(Space(Box(1, 0, 1)), "observations"), std::invalid_argument);
}

}  // namespace
}  // namespace rl
