// Every env that draws itself: Gymnasium's frame sizes, through the
// registry's wrappers, the parts where Gymnasium puts them, and a frame that
// changes when the state does.
#include <gtest/gtest.h>

#include <cmath>

#include "envs/registry.hpp"
#include "rl/render/canvas.hpp"

namespace rl {
namespace {

struct Expected {
  const char* id;
  int width, height;
  std::vector<double> state, other_state;
  Kwargs kwargs = {};
};

class EnvRender_Unit : public ::testing::TestWithParam<Expected> {};

TEST_P(EnvRender_Unit, DrawsAFrameOfGymnasiumsSizeThatFollowsTheState) {
  const Expected& expected = GetParam();
  auto env = make(expected.id, expected.kwargs);
  env->reset_flat(0);
  env->set_state(expected.state);
  const RgbFrame first = env->render();
  EXPECT_EQ(first.width, expected.width);
  EXPECT_EQ(first.height, expected.height);
  ASSERT_EQ(first.pixels.size(), static_cast<std::size_t>(first.width * first.height * 3));
  env->set_state(expected.other_state);
  const RgbFrame second = env->render();
  EXPECT_NE(first.pixels, second.pixels) << "the frame did not follow the state";
  env->set_state(expected.state);
  EXPECT_EQ(env->render().pixels, first.pixels) << "the same state drew another frame";
}

INSTANTIATE_TEST_SUITE_P(
    Envs, EnvRender_Unit,
    ::testing::Values(
        Expected{"CartPole-v1", 600, 400, {0, 0, 0, 0}, {1, 0, 0.1, 0}},
        Expected{"MountainCar-v0", 600, 400, {-0.5, 0}, {0.2, 0}},
        Expected{"MountainCarContinuous-v0", 600, 400, {-0.5, 0}, {-1, 0}},
        Expected{"WindyMountainCar-v0", 600, 400, {-0.5, 0, 0}, {-0.5, 0, 0.1}},
        Expected{"Pendulum-v1", 500, 500, {0, 0}, {1, 0}},
        Expected{"Acrobot-v1", 500, 500, {0, 0, 0, 0}, {0.5, 0.5, 0, 0}},
        Expected{"FrozenLake-v1", 256, 256, {0}, {5}},
        Expected{"FrozenLake8x8-v1", 512, 512, {0}, {9}},
        Expected{"FrozenLake-v1", 512, 512, {0}, {11}, {{"map_name", "random"}, {"size", "10"}}},
        Expected{"WorkshopStockTrading-v0", 600, 400, {0, 10000, 0}, {500, 100, 40}},
        Expected{"StockTrading-v0", 600, 400, {12, 0, 1}, {400, 1, 2.5}}),
    [](const auto& test) {
      std::string name = std::string(test.param.id) + (test.param.kwargs.empty() ? "" : "_random");
      for (char& c : name) c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
      return name;
    });

bool near(const RgbFrame& frame, int x, int y, Color color) {
  const std::uint8_t* p = frame.at(x, y);
  return std::abs(p[0] - color.r) < 8 && std::abs(p[1] - color.g) < 8 &&
         std::abs(p[2] - color.b) < 8;
}

TEST(EnvRenderParts_Unit, EachPartIsWhereGymnasiumDrawsIt) {
  // CartPole at rest in the middle: the cart centred 100 pixels up (row 300),
  // the upright pole (202, 152, 101) above its axle, the track through it.
  auto cart_pole = make("CartPole-v1");
  cart_pole->reset_flat(0);
  cart_pole->set_state({0, 0, 0, 0});
  RgbFrame frame = cart_pole->render();
  EXPECT_TRUE(near(frame, 300, 300, colors::kBlack));
  EXPECT_TRUE(near(frame, 300, 400 - 100 - 8 - 60, {202, 152, 101}));
  EXPECT_TRUE(near(frame, 20, 299, colors::kBlack));  // pygame's row 100, flipped
  EXPECT_TRUE(near(frame, 20, 250, colors::kWhite));
  EXPECT_EQ(cart_pole->render_fps(), 50);  // Gymnasium's metadata, through the wrappers

  // Pendulum upright: the rod (204, 77, 77) straight up from the centre.
  auto pendulum = make("Pendulum-v1");
  pendulum->reset_flat(0);
  pendulum->set_state({0, 0});
  frame = pendulum->render();
  EXPECT_TRUE(near(frame, 250, 250 - 60, {204, 77, 77}));
  EXPECT_TRUE(near(frame, 250, 250 + 60, colors::kWhite));

  // Acrobot hanging: both links (0, 204, 204) straight down.
  auto acrobot = make("Acrobot-v1");
  acrobot->reset_flat(0);
  acrobot->set_state({0, 0, 0, 0});
  frame = acrobot->render();
  EXPECT_TRUE(near(frame, 250, 250 + 60, {0, 204, 204}));
  EXPECT_TRUE(near(frame, 250, 250 + 170, {0, 204, 204}));
  EXPECT_TRUE(near(frame, 250, 250 - 60, colors::kWhite));

  // MountainCar: the yellow flag near the goal's x (0.5 -> 566 pixels).
  auto car = make("MountainCar-v0");
  car->reset_flat(0);
  frame = car->render();
  const double hill = 0.45 * std::sin(1.5) + 0.55;
  EXPECT_TRUE(near(frame, 566 + 8, 400 - static_cast<int>(hill * 600 / 1.8) - 45, {204, 204, 0}));

  // FrozenLake: the player on the start tile, a hole's centre dark.
  auto lake = make("FrozenLake-v1");
  lake->reset_flat(0);
  frame = lake->render();
  EXPECT_TRUE(near(frame, 32 - 10, 32, {40, 150, 60}));
  EXPECT_TRUE(near(frame, 64 + 32, 64 + 32, {30, 60, 110}));  // the hole at (1, 1)
  EXPECT_EQ(lake->render_fps(), 4);
}

int reddish_pixels(const RgbFrame& frame) {
  int count = 0;
  for (int y = 0; y < frame.height; ++y) {
    for (int x = 0; x < frame.width; ++x) {
      const std::uint8_t* p = frame.at(x, y);
      count += p[0] > 150 && p[1] < 140 && p[2] < 140 && p[0] > p[1] + 60;
    }
  }
  return count;
}

TEST(EnvRenderParts_Unit, LunarLanderShowsTheLanderItsSkyAndItsFlames) {
  auto lander = make("LunarLander-v3");
  lander->reset_flat(5);
  // Falling for a second and a half: it starts at the top edge, pushed up.
  Eigen::VectorXf falling;
  for (int t = 0; t < 75; ++t) falling = lander->step_flat(Eigen::VectorXf::Zero(1)).observation;
  RgbFrame frame = lander->render();
  ASSERT_EQ(frame.width, 600);
  ASSERT_EQ(frame.height, 400);
  // The hull's centre, from the observation: x relative to the pad in half
  // widths, y above the legs' resting height in half heights.
  const double x = (falling[0] + 1) * 300, y = falling[1] * 200 + 400.0 / 4 + 18;
  ASSERT_LT(y, 380) << "still at the top edge";
  EXPECT_TRUE(near(frame, static_cast<int>(x), 400 - static_cast<int>(y), {128, 102, 230}));
  EXPECT_TRUE(near(frame, 5, 5, colors::kBlack));      // the sky
  EXPECT_TRUE(near(frame, 300, 395, colors::kWhite));  // the ground
  EXPECT_EQ(reddish_pixels(frame), 0);
  lander->step_flat(Eigen::VectorXf::Constant(1, 2));  // the main engine
  EXPECT_GT(reddish_pixels(lander->render()), 10);
  lander->reset_flat(6);
  EXPECT_NE(lander->render().pixels, frame.pixels);
}

TEST(EnvRenderParts_Unit, TheTradingChartFillsItsBarWithTheShareHeld) {
  auto trading = make("WorkshopStockTrading-v0");
  trading->reset_flat(0);
  constexpr Color kHeld{44, 160, 44}, kCash{200, 200, 200};
  // The bar spans y 48-360 beside the chart: the bottom fills first.
  const RgbFrame flat = trading->render();
  EXPECT_TRUE(near(flat, 571, 350, kCash));
  EXPECT_TRUE(near(flat, 571, 60, kCash));
  trading->set_state({10, 0, 100});  // everything in shares
  const RgbFrame all_in = trading->render();
  EXPECT_TRUE(near(all_in, 571, 350, kHeld));
  EXPECT_TRUE(near(all_in, 571, 60, kHeld));
  const double price = trading->reset_flat(0)[0];  // the observation starts with the price
  trading->set_state({0, 100 * price, 100});       // half the value in shares
  const RgbFrame half = trading->render();
  EXPECT_TRUE(near(half, 571, 350, kHeld));
  EXPECT_TRUE(near(half, 571, 60, kCash));
}

}  // namespace
}  // namespace rl
