#pragma once
// Pendulum-v1, following Gymnasium 1.2 (gymnasium/envs/classic_control/
// pendulum.py): swing a pendulum up and keep it upright with a limited torque.
//
// State (theta, theta_dot), theta = 0 upright. Each step, with the torque u
// clipped to [-2, 2]:
//   cost        = normalize(theta)^2 + 0.1 theta_dot^2 + 0.001 u^2
//   theta_dot' = clip(theta_dot + (3 g / (2 l) sin(theta) + 3 / (m l^2) u) dt, -8, 8)
//   theta'     = theta + theta_dot' dt
// with g = 10 (the keyword g), m = l = 1, dt = 0.05 and normalize(x) =
// ((x + pi) mod 2 pi) - pi; the reward is -cost; nothing terminates (the
// registry's limit of 200 steps truncates). Observation (float32):
// [cos theta, sin theta, theta_dot]. reset(seed) draws theta in [-pi, pi] and
// theta_dot in [-1, 1] as Gymnasium does (np_random.uniform from numpy's
// default_rng(seed)), so it gives Gymnasium's first observation. The torque is
// float32, as Gymnasium's Box action is, and enters the arithmetic as a double,
// as numpy 1.x promotes a float32 scalar times a Python float (checked against
// Debian 12's numpy 1.24); numpy 2's rules (NEP 50) keep u^2 and 3 u in
// float32, so under numpy 2 Gymnasium's rewards can differ in the last bits.
// sin and cos are the C library's, as numpy's are on machines without AVX-512
// (with it, numpy's SVML versions can differ in the last bit).

#include <Eigen/Core>
#include <optional>

#include "rl/env.hpp"
#include "rl/numpy/generator.hpp"

namespace rl {

struct PendulumParams {
  double g = 10.0;  ///< gravity (Gymnasium's keyword g)
};

class Pendulum final : public Env<Eigen::VectorXf, Eigen::VectorXf> {
 public:
  static constexpr double kMaxSpeed = 8.0;
  static constexpr double kMaxTorque = 2.0;
  static constexpr double kDt = 0.05;
  static constexpr double kMass = 1.0;
  static constexpr double kLength = 1.0;

  explicit Pendulum(PendulumParams params = {});

  /// [theta, theta_dot].
  /// Gymnasium's picture (500 x 500: the rod from its pivot).
  RgbFrame render() const override;
  std::vector<double> state() const override { return {theta_, theta_dot_}; }
  void set_state(const std::vector<double>& state) override;

 protected:
  void do_reset(std::optional<std::uint64_t> seed, Eigen::Ref<Eigen::VectorXf> out) override;
  StepStatus do_step(const Eigen::VectorXf& action, Eigen::Ref<Eigen::VectorXf> out) override;
  void save_state(std::ostream& out) const override;
  void load_state(std::istream& in) override;

 private:
  void observe(Eigen::Ref<Eigen::VectorXf> out) const;

  PendulumParams params_;
  double theta_ = 0, theta_dot_ = 0;
  numpy::EnvRandom rng_;  ///< Gymnasium's np_random
};

/// ((x + pi) mod 2 pi) - pi, with Python's modulo (the result takes the
/// divisor's sign): an angle in [-pi, pi).
double normalize_angle(double x);

}  // namespace rl
