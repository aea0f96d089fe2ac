#include "envs/classic_control/mountain_car.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <istream>
#include <ostream>

#include "envs/classic_control/mountain_car_picture.hpp"
#include "rl/serialize.hpp"

namespace rl {
namespace mountain_car {

State advance(State state, double thrust, bool stop_at_left_wall) {
  state.velocity += thrust - kGravity * std::cos(3 * state.position);
  state.velocity = std::clamp(state.velocity, -kMaxSpeed, kMaxSpeed);
  state.position = std::clamp(state.position + state.velocity, kMinPosition, kMaxPosition);
  if (stop_at_left_wall && state.position == kMinPosition && state.velocity < 0) {
    state.velocity = 0;
  }
  return state;
}

Box observation_box() {
  Eigen::VectorXf low(2), high(2);
  low << static_cast<float>(kMinPosition), static_cast<float>(-kMaxSpeed);
  high << static_cast<float>(kMaxPosition), static_cast<float>(kMaxSpeed);
  return Box(low, high);
}

}  // namespace mountain_car

template <class Act>
MountainCarBase<Act>::MountainCarBase(std::string name, Space action_space, double goal_position,
                                      double goal_velocity)
    : Env<Eigen::VectorXf, Act>(std::move(name), mountain_car::observation_box(),
                                std::move(action_space)),
      goal_position_(goal_position),
      goal_velocity_(goal_velocity) {}

template <class Act>
void MountainCarBase<Act>::do_reset(std::optional<std::uint64_t> seed,
                                    Eigen::Ref<Eigen::VectorXf> out) {
  state_ = {rng_.reset(seed).uniform(-0.6, -0.4), 0.0};
  out << static_cast<float>(state_.position), static_cast<float>(state_.velocity);
}

template <class Act>
bool MountainCarBase<Act>::move(double thrust, Eigen::Ref<Eigen::VectorXf> out) {
  state_ = mountain_car::advance(state_, thrust, /*stop_at_left_wall=*/true);
  out << static_cast<float>(state_.position), static_cast<float>(state_.velocity);
  return state_.position >= goal_position_ && state_.velocity >= goal_velocity_;
}

template <class Act>
RgbFrame MountainCarBase<Act>::render() const {
  FlippedPicture picture(kMountainCarWidth, kMountainCarHeight);
  draw_mountain_car(picture, state_.position, goal_position_);
  return picture.frame();
}

template <class Act>
void MountainCarBase<Act>::set_state(const std::vector<double>& state) {
  if (state.size() != 2) {
    throw std::invalid_argument(fmt::format("{}: state is [position, velocity], got {} values",
                                            this->name(), state.size()));
  }
  if (!std::isfinite(state[0]) || !std::isfinite(state[1])) {
    throw std::invalid_argument(this->name() + ": state must be finite");
  }
  state_ = {state[0], state[1]};
}

template <class Act>
void MountainCarBase<Act>::save_state(std::ostream& out) const {
  out << "mountain_car ";
  write_exact(out, state_.position);
  write_exact(out, state_.velocity);
  rng_.save(out);
  out << '\n';
}

template <class Act>
void MountainCarBase<Act>::load_state(std::istream& in) {
  std::string tag;
  in >> tag;
  state_.position = read_exact(in);
  state_.velocity = read_exact(in);
  rng_.load(in);
  if (tag != "mountain_car") in.setstate(std::ios::failbit);
}

template class MountainCarBase<int>;
template class MountainCarBase<Eigen::VectorXf>;

MountainCar::MountainCar(double goal_velocity)
    : MountainCarBase("MountainCar", Discrete(3), kGoalPosition, goal_velocity) {}

StepStatus MountainCar::do_step(const int& action, Eigen::Ref<Eigen::VectorXf> out) {
  const bool terminated = move(mountain_car::kForce * (action - 1), out);
  return {-1.0, terminated, false};
}

namespace {
Box unit_action_box() { return Box(1, -1.0f, 1.0f); }
}  // namespace

MountainCarContinuous::MountainCarContinuous(double goal_velocity)
    : MountainCarBase("MountainCarContinuous", unit_action_box(), kGoalPosition, goal_velocity) {}

StepStatus MountainCarContinuous::do_step(const Eigen::VectorXf& action,
                                          Eigen::Ref<Eigen::VectorXf> out) {
  const double throttle = std::clamp(static_cast<double>(action[0]), -1.0, 1.0);
  const bool terminated = move(mountain_car::kPower * throttle, out);
  const double reward = (terminated ? 100.0 : 0.0) - 0.1 * throttle * throttle;
  return {reward, terminated, false};
}

}  // namespace rl
