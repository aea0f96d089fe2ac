#pragma once
// MountainCar's frame as Gymnasium 1.0 draws it (mountain_car.py, render), for
// every variant: 600 x 400 pixels, the world from -1.2 to 0.6 across; the
// hill y = 0.45 sin(3x) + 0.55 as a black line; a black 40 x 20 car 10
// pixels above it, tilted by cos(3x) radians, with grey (128, 128, 128)
// wheels of radius 8; at the goal a black pole 50 pixels high with a yellow
// (204, 204, 0) flag.

#include "envs/classic_control/flipped_picture.hpp"

namespace rl {

constexpr int kMountainCarWidth = 600, kMountainCarHeight = 400;

/// Draws the car at `position` and the flag at `goal_position` on `picture`
/// (kMountainCarWidth x kMountainCarHeight).
void draw_mountain_car(FlippedPicture& picture, double position, double goal_position);
/// Pixels per unit of position.
double mountain_car_scale();

}  // namespace rl
