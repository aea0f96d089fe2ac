#include "envs/classic_control/windy_mountain_car.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <istream>
#include <ostream>

#include "rl/serialize.hpp"

namespace rl {

void WindyMountainCarParams::validate() const {
  if (!(wind_strength >= 0) || !std::isfinite(wind_strength)) {
    throw std::invalid_argument(
        fmt::format("WindyMountainCar: wind_strength must be >= 0, got {}", wind_strength));
  }
  if (!(gust_persistence >= 0 && gust_persistence < 1)) {
    throw std::invalid_argument(fmt::format(
        "WindyMountainCar: gust_persistence must be in [0, 1), got {}", gust_persistence));
  }
}

namespace {

Box observation_box(bool observe_wind) {
  const Box car = mountain_car::observation_box();
  if (!observe_wind) return car;
  Eigen::VectorXf low(3), high(3);
  const float unbounded = std::numeric_limits<float>::infinity();
  low << car.low, -unbounded;
  high << car.high, unbounded;
  return Box(low, high);
}

}  // namespace

WindyMountainCar::WindyMountainCar(WindyMountainCarParams params)
    : Env("WindyMountainCar", observation_box(params.observe_wind), Discrete(3)),
      params_((params.validate(), params)) {}

void WindyMountainCar::next_wind() {
  const double rho = params_.gust_persistence;
  wind_ = rho * wind_ + std::sqrt(1 - rho * rho) * params_.wind_strength * standard_normal(rng_);
}

void WindyMountainCar::write_observation(Eigen::Ref<Eigen::VectorXf> out) const {
  out[0] = static_cast<float>(car_.position);
  out[1] = static_cast<float>(car_.velocity);
  if (params_.observe_wind) out[2] = static_cast<float>(wind_);
}

void WindyMountainCar::do_reset(std::optional<std::uint64_t> seed,
                                Eigen::Ref<Eigen::VectorXf> out) {
  if (seed || !seeded_) rng_.seed(seed ? *seed : entropy_seed()), seeded_ = true;
  const double position = params_.random_start ? -0.6 + 0.2 * uniform01(rng_) : kStartPosition;
  car_ = {position, 0.0};
  wind_ = 0;
  next_wind();  // the wind's stationary distribution: N(0, wind_strength)
  write_observation(out);
}

StepStatus WindyMountainCar::do_step(const int& action, Eigen::Ref<Eigen::VectorXf> out) {
  using namespace mountain_car;
  const double push = kForce * (action - 1);
  next_wind();
  double wind_velocity = 0;  // how much the wind changes the velocity this step
  if (params_.wind == WindyMountainCarParams::Wind::kVelocity) {
    car_ = advance(car_, push, /*stop_at_left_wall=*/false);
    wind_velocity = wind_;
    car_.velocity = std::clamp(car_.velocity + wind_, -kMaxSpeed, kMaxSpeed);
    car_.position = std::clamp(car_.position + car_.velocity, kMinPosition, kMaxPosition);
  } else {
    wind_velocity = kForce * wind_;
    car_ = advance(car_, push + wind_velocity, /*stop_at_left_wall=*/true);
  }
  write_observation(out);

  const bool terminated = car_.position >= kGoalPosition;
  double reward = -1.0;
  if (params_.reward == WindyMountainCarParams::Reward::kProgress) {
    reward = (car_.position - kMinPosition) / (kMaxPosition - kMinPosition) -
             0.1 * std::abs(wind_velocity) + (terminated ? 10.0 : 0.0);
  }
  return {reward, terminated, false};
}

std::vector<double> WindyMountainCar::state() const {
  return {car_.position, car_.velocity, wind_};
}

void WindyMountainCar::set_state(const std::vector<double>& state) {
  if (state.size() != 3) {
    throw std::invalid_argument(fmt::format(
        "WindyMountainCar: state is [position, velocity, wind], got {} values", state.size()));
  }
  for (double value : state) {
    if (!std::isfinite(value))
      throw std::invalid_argument("WindyMountainCar: state must be finite");
  }
  car_ = {state[0], state[1]};
  wind_ = state[2];
}

void WindyMountainCar::save_state(std::ostream& out) const {
  out << "windy_mountain_car ";
  for (double value : state()) write_exact(out, value);
  out << seeded_ << ' ' << rng_ << '\n';
}

void WindyMountainCar::load_state(std::istream& in) {
  std::string tag;
  in >> tag;
  car_.position = read_exact(in);
  car_.velocity = read_exact(in);
  wind_ = read_exact(in);
  in >> seeded_ >> rng_;
  if (tag != "windy_mountain_car") in.setstate(std::ios::failbit);
}

}  // namespace rl
