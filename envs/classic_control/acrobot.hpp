#pragma once
// Acrobot-v1, following Gymnasium 1.2 (gymnasium/envs/classic_control/
// acrobot.py), after Sutton (1996) and Sutton & Barto's book: two links hang
// from a pivot, and a torque of -1, 0 or +1 at the joint between them must
// swing the tip above the bar (-cos th1 - cos(th1 + th2) > 1).
//
// The "book" dynamics (Gymnasium's default), integrated by one classical RK4
// step over dt = 0.2 with the torque held: masses, lengths and moments of
// inertia 1, centres of mass at 0.5, g = 9.8. After the step the angles wrap to
// [-pi, pi] and the speeds are bounded by 4 pi and 9 pi. The reward is -1 per
// step, 0 on the step that reaches the goal, which terminates; the registry
// truncates at 500 steps (reward threshold -100). With torque_noise_max > 0 a
// uniform noise in [-max, max] is added to the torque from the env's stream.
//
// reset(seed) draws the four state values uniformly in [-0.1, 0.1] from
// numpy's default_rng(seed), as float32, as Gymnasium does, so it gives
// Gymnasium's first observation. Observation (float32): [cos th1, sin th1,
// cos th2, sin th2, th1_dot, th2_dot]. sin and cos are the C library's, as
// numpy's are on machines without AVX-512 (with it, numpy's SVML versions can
// differ in the last bit, and so can Gymnasium's trajectory).

#include <Eigen/Core>
#include <array>
#include <optional>

#include "rl/env.hpp"
#include "rl/numpy/generator.hpp"

namespace rl {

struct AcrobotParams {
  double torque_noise_max = 0.0;
};

class Acrobot final : public Env<Eigen::VectorXf, int> {
 public:
  static constexpr double kDt = 0.2;
  static constexpr double kMaxVelocity1 = 4 * 3.14159265358979323846;
  static constexpr double kMaxVelocity2 = 9 * 3.14159265358979323846;

  explicit Acrobot(AcrobotParams params = {});

  /// [theta1, theta2, theta1_dot, theta2_dot].
  /// Gymnasium's picture (500 x 500: the two links, their joints, the line to swing above).
  RgbFrame render() const override;
  int render_fps() const override { return 15; }
  std::vector<double> state() const override { return {state_.begin(), state_.end()}; }
  void set_state(const std::vector<double>& state) override;

 protected:
  void do_reset(std::optional<std::uint64_t> seed, Eigen::Ref<Eigen::VectorXf> out) override;
  StepStatus do_step(const int& action, Eigen::Ref<Eigen::VectorXf> out) override;
  void save_state(std::ostream& out) const override;
  void load_state(std::istream& in) override;

 private:
  bool tip_above_bar() const;
  void observe(Eigen::Ref<Eigen::VectorXf> out) const;

  AcrobotParams params_;
  std::array<double, 4> state_{};
  numpy::EnvRandom rng_;  ///< Gymnasium's np_random
};

/// The book dynamics: d/dt of [th1, th2, th1_dot, th2_dot] under `torque`.
std::array<double, 4> acrobot_derivatives(const std::array<double, 4>& s, double torque);

}  // namespace rl
