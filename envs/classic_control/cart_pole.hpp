#pragma once
// CartPole-v1 and CartPole-v0, following Gymnasium 1.2
// (gymnasium/envs/classic_control/cartpole.py), after Barto, Sutton & Anderson,
// "Neuronlike adaptive elements that can solve difficult learning control
// problems" (1983).
//
// A pole on a cart; push the cart left (0) or right (1) with 10 N. Observation
// [x, x_dot, theta, theta_dot] as float32; the physics runs in double, as
// Gymnasium's does. Reward 1 for every step, the terminating one included
// (`sutton_barto_reward=true`: 0 per step and -1 on termination). Terminates when
// |x| > 2.4 or |theta| > 12 degrees. The first state is uniform in
// [-0.05, 0.05]^4, drawn as Gymnasium draws it (np_random.uniform(size=4) from
// numpy's default_rng(seed)), so reset(seed) gives Gymnasium's first
// observation; a reset without a seed continues the stream.
// Registered limits: CartPole-v1 500 steps (threshold 475), CartPole-v0 200 (195).

#include <array>

#include "rl/env.hpp"
#include "rl/numpy/generator.hpp"

namespace rl {

/// The physical constants (Gymnasium's attribute names in comments).
struct CartPoleParams {
  double gravity = 9.8;        ///< m/s^2 (gravity)
  double cart_mass = 1.0;      ///< kg (masscart)
  double pole_mass = 0.1;      ///< kg (masspole)
  double half_length = 0.5;    ///< m, half the pole's length (length)
  double force = 10.0;         ///< N per push (force_mag)
  double tau = 0.02;           ///< s between updates (tau)
  bool semi_implicit = false;  ///< kinematics_integrator "semi-implicit euler" instead of "euler"
  bool sutton_barto_reward = false;
};

class CartPole final : public Env<Eigen::VectorXf, int> {
 public:
  static constexpr double kThetaThreshold = 12 * 2 * 3.14159265358979323846 / 360;  ///< rad
  static constexpr double kXThreshold = 2.4;                                        ///< m

  explicit CartPole(CartPoleParams params = {});

  /// {x, x_dot, theta, theta_dot} in double.
  /// Gymnasium's picture (600 x 400: the track, the cart, the pole).
  RgbFrame render() const override;
  int render_fps() const override { return 50; }
  std::vector<double> state() const override { return {state_.begin(), state_.end()}; }
  void set_state(const std::vector<double>& state) override;

 protected:
  void save_state(std::ostream& out) const override;
  void load_state(std::istream& in) override;
  void do_reset(std::optional<std::uint64_t> seed, Eigen::Ref<Eigen::VectorXf> out) override;
  StepStatus do_step(const int& action, Eigen::Ref<Eigen::VectorXf> out) override;

 private:
  void write_observation(Eigen::Ref<Eigen::VectorXf> out) const;

  CartPoleParams params_;
  std::array<double, 4> state_{};
  numpy::EnvRandom rng_;  ///< Gymnasium's np_random
};

}  // namespace rl
