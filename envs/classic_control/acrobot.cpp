#include "envs/classic_control/acrobot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <istream>
#include <limits>
#include <ostream>
#include <stdexcept>

#include "rl/serialize.hpp"

namespace rl {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTorques[] = {-1.0, 0.0, 1.0};

Box observation_box() {
  Eigen::VectorXf high(6);
  high << 1, 1, 1, 1, static_cast<float>(Acrobot::kMaxVelocity1),
      static_cast<float>(Acrobot::kMaxVelocity2);
  return Box(-high, high);
}

/// Gymnasium's wrap: whole turns added or taken until x is in [low, high].
double wrap(double x, double low, double high) {
  const double turn = high - low;
  while (x > high) x -= turn;
  while (x < low) x += turn;
  return x;
}

using State = std::array<double, 4>;

State plus(const State& y, double h, const State& k) {
  return {y[0] + h * k[0], y[1] + h * k[1], y[2] + h * k[2], y[3] + h * k[3]};
}

}  // namespace

State acrobot_derivatives(const State& s, double torque) {
  constexpr double m1 = 1.0, m2 = 1.0, l1 = 1.0, lc1 = 0.5, lc2 = 0.5, i1 = 1.0, i2 = 1.0;
  constexpr double g = 9.8;
  const double theta1 = s[0], theta2 = s[1], dtheta1 = s[2], dtheta2 = s[3];
  // Gymnasium's expressions, term by term in its order (so they round alike).
  const double d1 =
      m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2 * std::cos(theta2)) + i1 + i2;
  const double d2 = m2 * (lc2 * lc2 + l1 * lc2 * std::cos(theta2)) + i2;
  const double phi2 = m2 * lc2 * g * std::cos(theta1 + theta2 - kPi / 2.0);
  const double phi1 = -m2 * l1 * lc2 * (dtheta2 * dtheta2) * std::sin(theta2) -
                      2 * m2 * l1 * lc2 * dtheta2 * dtheta1 * std::sin(theta2) +
                      (m1 * lc1 + m2 * l1) * g * std::cos(theta1 - kPi / 2) + phi2;
  const double ddtheta2 =
      (torque + d2 / d1 * phi1 - m2 * l1 * lc2 * (dtheta1 * dtheta1) * std::sin(theta2) - phi2) /
      (m2 * lc2 * lc2 + i2 - d2 * d2 / d1);
  const double ddtheta1 = -(d2 * ddtheta2 + phi1) / d1;
  return {dtheta1, dtheta2, ddtheta1, ddtheta2};
}

Acrobot::Acrobot(AcrobotParams params)
    : Env("Acrobot-v1", observation_box(), Discrete(3)), params_(params) {
  if (!(params_.torque_noise_max >= 0) || !std::isfinite(params_.torque_noise_max)) {
    throw std::invalid_argument("Acrobot-v1: torque_noise_max must be finite and >= 0");
  }
}

void Acrobot::observe(Eigen::Ref<Eigen::VectorXf> out) const {
  out << static_cast<float>(std::cos(state_[0])), static_cast<float>(std::sin(state_[0])),
      static_cast<float>(std::cos(state_[1])), static_cast<float>(std::sin(state_[1])),
      static_cast<float>(state_[2]), static_cast<float>(state_[3]);
}

bool Acrobot::tip_above_bar() const {
  return -std::cos(state_[0]) - std::cos(state_[1] + state_[0]) > 1.0;
}

void Acrobot::do_reset(std::optional<std::uint64_t> seed, Eigen::Ref<Eigen::VectorXf> out) {
  // uniform(low=-0.1, high=0.1, size=(4,)).astype(np.float32)
  auto& rng = rng_.reset(seed);
  for (double& value : state_) value = static_cast<float>(rng.uniform(-0.1, 0.1));
  observe(out);
}

StepStatus Acrobot::do_step(const int& action, Eigen::Ref<Eigen::VectorXf> out) {
  double torque = kTorques[action];
  if (params_.torque_noise_max > 0) {
    torque += rng_->uniform(-params_.torque_noise_max, params_.torque_noise_max);
  }
  // One classical RK4 step over [0, dt], as Gymnasium's rk4 with t = [0, dt].
  const State& y = state_;
  const double h = kDt, half = kDt / 2.0;
  const State k1 = acrobot_derivatives(y, torque);
  const State k2 = acrobot_derivatives(plus(y, half, k1), torque);
  const State k3 = acrobot_derivatives(plus(y, half, k2), torque);
  const State k4 = acrobot_derivatives(plus(y, h, k3), torque);
  State next;
  for (std::size_t i = 0; i < 4; ++i) {
    next[i] = y[i] + h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
  next[0] = wrap(next[0], -kPi, kPi);
  next[1] = wrap(next[1], -kPi, kPi);
  next[2] = std::min(std::max(next[2], -kMaxVelocity1), kMaxVelocity1);
  next[3] = std::min(std::max(next[3], -kMaxVelocity2), kMaxVelocity2);
  state_ = next;
  const bool terminated = tip_above_bar();
  observe(out);
  return {terminated ? 0.0 : -1.0, terminated, false};
}

void Acrobot::set_state(const std::vector<double>& state) {
  if (state.size() != 4) {
    throw std::invalid_argument(
        fmt::format("{}: state is [theta1, theta2, theta1_dot, theta2_dot], got {} values", name(),
                    state.size()));
  }
  for (double v : state) {
    if (!std::isfinite(v)) throw std::invalid_argument(name() + ": state must be finite");
  }
  std::copy(state.begin(), state.end(), state_.begin());
}

void Acrobot::save_state(std::ostream& out) const {
  out << "acrobot ";
  for (double v : state_) write_exact(out, v);
  rng_.save(out);
  out << '\n';
}

void Acrobot::load_state(std::istream& in) {
  std::string tag;
  in >> tag;
  for (double& v : state_) v = read_exact(in);
  rng_.load(in);
  if (!in || tag != "acrobot") throw std::runtime_error(name() + ": malformed saved state");
}

}  // namespace rl
