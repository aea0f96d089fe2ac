// CartPole-v1's frame as Gymnasium 1.0 draws it (cartpole.py, render): 600 x
// 400 pixels; the world 2 x_threshold (4.8 m) wide; a black 50 x 30 cart
// centred 100 pixels up, on a black track line at that height; the pole
// (202, 152, 101), 10 pixels wide and scale x 2 x half_length long, from an
// axle (129, 132, 203) a quarter of the cart's height above its top.
#include "envs/classic_control/cart_pole.hpp"
#include "envs/classic_control/flipped_picture.hpp"

namespace rl {

RgbFrame CartPole::render() const {
  constexpr int kWidth = 600, kHeight = 400;
  constexpr double kScale = kWidth / (2 * kXThreshold);
  constexpr double kPoleWidth = 10, kCartWidth = 50, kCartHeight = 30, kCartY = 100;
  constexpr double kAxleOffset = kCartHeight / 4;
  const double pole_length = kScale * 2 * params_.half_length;
  const double cart_x = state_[0] * kScale + kWidth / 2.0;

  FlippedPicture picture(kWidth, kHeight);
  const double l = -kCartWidth / 2, r = kCartWidth / 2, t = kCartHeight / 2, b = -kCartHeight / 2;
  picture.polygon({{l + cart_x, b + kCartY},
                   {l + cart_x, t + kCartY},
                   {r + cart_x, t + kCartY},
                   {r + cart_x, b + kCartY}},
                  colors::kBlack);
  const double half = kPoleWidth / 2;
  picture.polygon(
      rotated(
          {{-half, -half}, {-half, pole_length - half}, {half, pole_length - half}, {half, -half}},
          -state_[2], {cart_x, kCartY + kAxleOffset}),
      {202, 152, 101});
  picture.circle(cart_x, kCartY + kAxleOffset, half, {129, 132, 203});
  picture.line(0, kCartY, kWidth, kCartY, colors::kBlack);
  return picture.frame();
}

}  // namespace rl
