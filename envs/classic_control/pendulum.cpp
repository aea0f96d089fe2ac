#include "envs/classic_control/pendulum.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <istream>
#include <ostream>
#include <stdexcept>

#include "rl/serialize.hpp"

namespace rl {
namespace {

constexpr double kPi = 3.14159265358979323846;

Box observation_box() {
  Eigen::VectorXf high(3);
  high << 1.0f, 1.0f, static_cast<float>(Pendulum::kMaxSpeed);
  return Box(-high, high);
}

}  // namespace

double normalize_angle(double x) {
  // Python's float %: fmod, moved into the divisor's sign.
  const double period = 2 * kPi;
  double r = std::fmod(x + kPi, period);
  if (r != 0 && r < 0) r += period;
  return r - kPi;
}

Pendulum::Pendulum(PendulumParams params)
    : Env("Pendulum-v1", observation_box(),
          Box(1, static_cast<float>(-kMaxTorque), static_cast<float>(kMaxTorque))),
      params_(params) {
  if (!std::isfinite(params_.g)) throw std::invalid_argument("Pendulum-v1: g must be finite");
}

void Pendulum::observe(Eigen::Ref<Eigen::VectorXf> out) const {
  out << static_cast<float>(std::cos(theta_)), static_cast<float>(std::sin(theta_)),
      static_cast<float>(theta_dot_);
}

void Pendulum::do_reset(std::optional<std::uint64_t> seed, Eigen::Ref<Eigen::VectorXf> out) {
  // np_random.uniform(low=-high, high=high) with high = [pi, 1]: element by element.
  auto& rng = rng_.reset(seed);
  theta_ = rng.uniform(-kPi, kPi);
  theta_dot_ = rng.uniform(-1.0, 1.0);
  observe(out);
}

StepStatus Pendulum::do_step(const Eigen::VectorXf& action, Eigen::Ref<Eigen::VectorXf> out) {
  // The float32 torque, clipped, then in double as numpy 1.x promotes it.
  const double u = static_cast<double>(
      std::clamp(action[0], static_cast<float>(-kMaxTorque), static_cast<float>(kMaxTorque)));
  const double angle = normalize_angle(theta_);
  const double cost = angle * angle + 0.1 * theta_dot_ * theta_dot_ + 0.001 * (u * u);
  double theta_dot = theta_dot_ + (3 * params_.g / (2 * kLength) * std::sin(theta_) +
                                   3.0 / (kMass * kLength * kLength) * u) *
                                      kDt;
  theta_dot = std::clamp(theta_dot, -kMaxSpeed, kMaxSpeed);
  theta_ = theta_ + theta_dot * kDt;
  theta_dot_ = theta_dot;
  observe(out);
  return {-cost, false, false};
}

void Pendulum::set_state(const std::vector<double>& state) {
  if (state.size() != 2) {
    throw std::invalid_argument(
        fmt::format("{}: state is [theta, theta_dot], got {} values", name(), state.size()));
  }
  if (!std::isfinite(state[0]) || !std::isfinite(state[1])) {
    throw std::invalid_argument(name() + ": state must be finite");
  }
  theta_ = state[0];
  theta_dot_ = state[1];
}

void Pendulum::save_state(std::ostream& out) const {
  out << "pendulum ";
  write_exact(out, theta_);
  write_exact(out, theta_dot_);
  rng_.save(out);
  out << '\n';
}

void Pendulum::load_state(std::istream& in) {
  std::string tag;
  in >> tag;
  theta_ = read_exact(in);
  theta_dot_ = read_exact(in);
  rng_.load(in);
  if (!in || tag != "pendulum") throw std::runtime_error(name() + ": malformed saved state");
}

}  // namespace rl
