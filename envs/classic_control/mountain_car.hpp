#pragma once
// MountainCar-v0 and MountainCarContinuous-v0, following Gymnasium 1.2
// (gymnasium/envs/classic_control/mountain_car.py and continuous_mountain_car.py),
// after Moore, "Efficient Memory-based Learning for Robot Control" (1990).
//
// A car in a valley, position in [-1.2, 0.6], velocity in [-0.07, 0.07], too
// weak to drive up the right hill directly: it must swing back and forth. Each
// step, with thrust u,
//
//   velocity += u - 0.0025 cos(3 position),  clipped to [-0.07, 0.07]
//   position += velocity,                     clipped to [-1.2, 0.6]
//   at the left wall (position == -1.2) a leftward velocity becomes 0.
//
// MountainCar-v0: actions 0 (push left), 1 (none), 2 (push right), u = 0.001 (a - 1);
// reward -1 per step; terminates when position >= 0.5 and velocity >=
// goal_velocity; 200 steps (solved at -110).
// MountainCarContinuous-v0: action a in [-1, 1], u = 0.0015 a; reward -0.1 a^2
// per step, +100 on the terminating one; the goal is position >= 0.45 (and
// velocity >= goal_velocity); 999 steps (solved at 90).
// Both start at position uniform in [-0.6, -0.4] with velocity 0, drawn as
// Gymnasium draws it (np_random.uniform from numpy's default_rng(seed)), so
// reset(seed) gives Gymnasium's first observation; a reset without a seed
// continues the stream. The physics runs in double, as Gymnasium's;
// observations are float32.

#include <Eigen/Core>
#include <optional>

#include "rl/env.hpp"
#include "rl/numpy/generator.hpp"
#include "rl/random.hpp"

namespace rl {

/// The valley's constants and update rule, shared by every Mountain Car.
namespace mountain_car {
inline constexpr double kMinPosition = -1.2;
inline constexpr double kMaxPosition = 0.6;
inline constexpr double kMaxSpeed = 0.07;
inline constexpr double kGravity = 0.0025;
inline constexpr double kForce = 0.001;   ///< MountainCar-v0's push
inline constexpr double kPower = 0.0015;  ///< MountainCarContinuous-v0's full throttle

struct State {
  double position = 0;
  double velocity = 0;
};

/// One step of the rule above with thrust `thrust` (velocity units);
/// `stop_at_left_wall` applies the wall rule.
State advance(State state, double thrust, bool stop_at_left_wall);

/// Box [-1.2, 0.6] x [-0.07, 0.07].
Box observation_box();
}  // namespace mountain_car

/// What the two Gymnasium variants share: the state, seeding, the start
/// distribution, state()/set_state() and checkpoints.
template <class Act>
class MountainCarBase : public Env<Eigen::VectorXf, Act> {
 public:
  /// Gymnasium's picture (600 x 400: the hill, the car, the flag at the goal).
  RgbFrame render() const override;
  std::vector<double> state() const override { return {state_.position, state_.velocity}; }
  void set_state(const std::vector<double>& state) override;

 protected:
  MountainCarBase(std::string name, Space action_space, double goal_position, double goal_velocity);
  void save_state(std::ostream& out) const override;
  void load_state(std::istream& in) override;
  void do_reset(std::optional<std::uint64_t> seed, Eigen::Ref<Eigen::VectorXf> out) override;
  /// Advances with `thrust`, writes the observation, and says whether the goal is reached.
  bool move(double thrust, Eigen::Ref<Eigen::VectorXf> out);

 private:
  mountain_car::State state_;
  double goal_position_;
  double goal_velocity_;
  numpy::EnvRandom rng_;  ///< Gymnasium's np_random
};

class MountainCar final : public MountainCarBase<int> {
 public:
  static constexpr double kGoalPosition = 0.5;
  explicit MountainCar(double goal_velocity = 0.0);

 protected:
  StepStatus do_step(const int& action, Eigen::Ref<Eigen::VectorXf> out) override;
};

class MountainCarContinuous final : public MountainCarBase<Eigen::VectorXf> {
 public:
  static constexpr double kGoalPosition = 0.45;
  explicit MountainCarContinuous(double goal_velocity = 0.0);

 protected:
  StepStatus do_step(const Eigen::VectorXf& action, Eigen::Ref<Eigen::VectorXf> out) override;
};

}  // namespace rl

namespace rl {

/// The classic hand-written policy: push in the direction the car moves
/// (right when standing still). Solves MountainCar-v0 in about 100-120 steps
/// from any start; a baseline for the windy variants.
inline int mountain_car_heuristic(const Eigen::VectorXf& observation) {
  return observation[1] >= 0 ? 2 : 0;
}

}  // namespace rl
