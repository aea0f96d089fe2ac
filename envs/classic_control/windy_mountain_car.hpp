#pragma once
// WindyMountainCar-v0: the workshop's custom environment ("Exercise 4: Custom
// Environment - Mountain Car"), Mountain Car with random wind and a reward for
// progress, plus options that make it a better exercise. It is also this
// framework's worked example of a new env (see docs/write-an-env.md): a typed
// Env subclass with do_reset/do_step, its own seeded generator, state() for
// replay and save/load for checkpoints, and a registration with keywords.
//
// The workshop's rules (the defaults here), one step with action a in {0, 1, 2}:
//   1. the usual Mountain Car update with thrust 0.001 (a - 1) (mountain_car.hpp),
//      but no velocity reset at the left wall (the workshop's code has none);
//   2. wind w ~ N(0, wind_strength) is added to the velocity, the velocity is
//      clipped to +-0.07 again and the position is updated (and clipped) a second
//      time, so even without wind the car moves twice per step: it is twice as
//      fast as MountainCar-v0's;
//   3. reward (position + 1.2) / 1.8 - 0.1 |w|, plus 10 on reaching the goal;
//      terminates when position >= 0.5 (any velocity).
// The car starts at position -0.5 with velocity 0. Observation [position,
// velocity] as float32. Registered with a 200-step limit; the workshop's Python
// checks `steps >= 200` before counting the step, so its episodes end on the
// 201st step: here they end after 200, as the text says. Its wind comes from
// NumPy's global generator; here from the env's own, seeded by reset(seed).

// Why the workshop's wind is a lesson: a standard deviation of 0.05 added to a
// velocity capped at 0.07 is fifty times the engine's push (0.001), so the
// wind, not the agent, moves the car; random actions reach the goal about as
// often as any policy.
//
// Keywords beyond the workshop's `wind_strength` (default 0.1 as its class; its
// test uses 0.05):
// - wind = force: MountainCar-v0's update (one move per step, the left-wall
//   rule) with the wind as a force in units of the engine's push: thrust
//   0.001 (a - 1 + w). Then the agent's skill decides. With wind_strength 0,
//   random_start and reward = sparse this is MountainCar-v0 (whose goal test,
//   velocity >= 0 at position >= 0.5, always holds when the goal is reached). The reward's wind
//   penalty is 0.1 x the wind's velocity change (|w| in the workshop's mode, 0.001 |w| in this
//   one).
// - gust_persistence rho in [0, 1): the wind is an AR(1) (a discretised
//   Ornstein-Uhlenbeck process), w' = rho w + sqrt(1 - rho^2) wind_strength e,
//   e ~ N(0, 1), so gusts last about 1 / (1 - rho) steps and the wind's standard
//   deviation stays wind_strength; drawn from that distribution at reset.
//   0 (the default) is the workshop's independent draw per step.
// - observe_wind: append the wind of the last step to the observation (3 values).
// - reward = sparse: -1 per step, no bonus, as MountainCar-v0.
// - random_start: position uniform in [-0.6, -0.4] as MountainCar-v0.

#include <Eigen/Core>

#include "envs/classic_control/mountain_car.hpp"
#include "rl/env.hpp"
#include "rl/random.hpp"

namespace rl {

struct WindyMountainCarParams {
  enum class Wind { kVelocity, kForce };
  enum class Reward { kProgress, kSparse };

  double wind_strength = 0.1;  ///< the wind's standard deviation (velocity units, or pushes)
  Wind wind = Wind::kVelocity;
  double gust_persistence = 0.0;  ///< AR(1) coefficient of the wind, in [0, 1)
  bool observe_wind = false;
  Reward reward = Reward::kProgress;
  bool random_start = false;

  void validate() const;  ///< throws std::invalid_argument naming the bad field
};

class WindyMountainCar final : public Env<Eigen::VectorXf, int> {
 public:
  static constexpr double kGoalPosition = 0.5;
  static constexpr double kStartPosition = -0.5;

  explicit WindyMountainCar(WindyMountainCarParams params = {});

  /// {position, velocity, wind}.
  /// Gymnasium's picture (MountainCar's 600 x 400, and the last step's wind as an arrow).
  RgbFrame render() const override;
  std::vector<double> state() const override;
  void set_state(const std::vector<double>& state) override;
  const WindyMountainCarParams& params() const { return params_; }

 protected:
  void save_state(std::ostream& out) const override;
  void load_state(std::istream& in) override;
  void do_reset(std::optional<std::uint64_t> seed, Eigen::Ref<Eigen::VectorXf> out) override;
  StepStatus do_step(const int& action, Eigen::Ref<Eigen::VectorXf> out) override;

 private:
  void next_wind();
  void write_observation(Eigen::Ref<Eigen::VectorXf> out) const;

  WindyMountainCarParams params_;
  mountain_car::State car_;
  double wind_ = 0;
  Rng rng_;
  bool seeded_ = false;
};

}  // namespace rl
