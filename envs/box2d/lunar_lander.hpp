#pragma once
// LunarLander-v3, discrete and continuous, following Gymnasium 1.2
// (gymnasium/envs/box2d/lunar_lander.py, by Oleg Klimov), on Box2D 2.4.1.
//
// A lander starts at the top centre of a 20 x 13.3 world with a random push
// (force uniform in [-1000, 1000]^2 for one step) and must come to rest on the
// pad between x = 8 and x = 12 at height 3.33. The moon's surface is 10 edges
// whose 11 heights are drawn uniformly in [0, H/2] from the seed, the five
// around the pad set to the pad's height, then smoothed by 0.33 * (three
// neighbours) (Gymnasium's constant: heights end 1% low).
//
// Actions: discrete 0 nothing, 1 left engine, 2 main engine, 3 right engine;
// continuous [main, lateral] in [-1, 1]^2 (clipped): main > 0 fires the main
// engine at 50-100% (throttle (main + 1) / 2), |lateral| > 0.5 fires the side
// engine on that side at |lateral| clipped to [0.5, 1]. Every step draws two
// dispersions uniform in [-1, 1] / SCALE that move the impulse points. Impulses:
// main 13 * power, side 0.6 * power, at Gymnasium's points (its side-engine
// point uses 17 / SCALE up the body axis where SIDE_ENGINE_HEIGHT is 14: kept).
//
// Observation (float32): x and y relative to the pad, scaled by half the world;
// velocities scaled likewise per frame; angle; 20 * angular velocity / FPS; leg
// contacts 0/1. Reward: the change of
//   shaping = -100 |(x, y)| - 100 |(vx, vy)| - 100 |angle| + 10 left + 10 right,
// minus 0.3 per frame of main engine (times throttle) and 0.03 of side engine;
// then -100 and terminated if the hull touches the ground or |x| >= 1, and +100
// and terminated if the hull has come to rest (Box2D puts it to sleep). The
// registered limit is 1000 steps (reward threshold 200). Reset takes one no-op
// step, as Gymnasium's does, so the first observation has already moved.
//
// Keywords: continuous, gravity (in (-12, 0), default -10), enable_wind,
// wind_power (15), turbulence_power (1.5). Wind, when on and no leg touches the
// ground: a force tanh(sin(0.02 t) + sin(0.01 pi t)) * wind_power along x and a
// torque of the same form times turbulence_power, each with its own t that
// starts at an integer drawn uniformly in [-9999, 9999) at every reset (v3) and
// counts steps.
//
// Where this differs from Gymnasium (pybox2d 2.3.10): Box2D 2.4.1's revolute
// joint solves its limits apart from its anchor (2.3 solved them as one
// block), so while a leg rests on its limit the two drift apart, by about
// 1e-5 in the observation over 20 steps in the air and 1e-4 over 80, and
// after touchdown more. Measured side by side with Gymnasium 1.2's env: with
// the joint limits off in both, they agree to 1e-7 for 80 steps of engines
// and dispersions, so the world, bodies, fixtures, masses, filters, motors,
// iterations (180 velocity, 60 position at 50 FPS) and draws are the same.
// Each leg joint's reference angle is the leg's starting tilt (+-0.05), as
// pybox2d sets it when it is not given. A fresh world is built at every
// reset (v3's fix for state leaking between episodes).
// Engine particles are decoration and not simulated. Every random draw is
// Gymnasium's, in its order, from numpy's default_rng(seed) (self.np_random):
// the terrain's 12 heights, the push, the wind's two offsets when it is on, and
// the two dispersions of every step; so reset(seed) builds Gymnasium's terrain
// and push for the same seed, and a reset without a seed continues the stream.

#include <Eigen/Core>
#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "rl/env.hpp"
#include "rl/numpy/generator.hpp"

namespace rl {

struct LunarLanderParams {
  double gravity = -10.0;
  bool enable_wind = false;
  double wind_power = 15.0;
  double turbulence_power = 1.5;
};

/// Engine commands after the action has been decoded.
struct LunarLanderThrust {
  double main_power = 0.0;  ///< 0, or 0.5-1
  double side_power = 0.0;  ///< 0, or 0.5-1
  int side_direction = 0;   ///< -1 left engine, +1 right engine
};

/// The Box2D world both action versions share: terrain, hull, legs, engines,
/// contacts, reward and termination.
class LunarLanderWorld {
 public:
  explicit LunarLanderWorld(LunarLanderParams params);
  ~LunarLanderWorld();
  LunarLanderWorld(const LunarLanderWorld&) = delete;
  LunarLanderWorld& operator=(const LunarLanderWorld&) = delete;

  /// A new world from `rng`, then Gymnasium's no-op first step into `out`.
  void reset(numpy::Generator& rng, Eigen::Ref<Eigen::VectorXf> out);
  StepStatus step(const LunarLanderThrust& thrust, numpy::Generator& rng,
                  Eigen::Ref<Eigen::VectorXf> out);

  /// The 11 smoothed surface heights of this episode (for tests and plots).
  const std::vector<double>& terrain() const { return terrain_; }
  /// Each leg's joint angle (Box2D's GetJointAngle: measured from the leg's
  /// starting tilt), left leg first, as Gymnasium's legs[i].joint.angle.
  std::array<double, 2> leg_joint_angles() const;
  const LunarLanderParams& params() const { return params_; }

  /// One engine firing in the last step: where its impulse acted (metres),
  /// the direction its exhaust leaves in, and its power (0.5-1).
  struct Flame {
    double x, y, dx, dy, power;
  };
  /// Each part of the lander (the hull, then the legs) as its polygon's
  /// corners in metres, for pictures.
  std::vector<std::vector<std::array<double, 2>>> lander_parts() const;
  const std::vector<Flame>& flames() const { return flames_; }
  /// Gymnasium's frame (envs/box2d/lunar_lander_render.cpp).
  RgbFrame render() const;

  /// Box2D's state cannot be written out, but an episode is a function of the
  /// generator's state at its reset and the thrusts since: save() writes those,
  /// load() rebuilds the world and replays them, checking that the replay
  /// leaves the generator where `rng` (loaded already) was when saved.
  void save(std::ostream& out) const;
  void load(std::istream& in, numpy::EnvRandom& rng);

 private:
  struct Bodies;
  LunarLanderParams params_;
  std::unique_ptr<Bodies> bodies_;
  std::vector<double> terrain_;
  std::vector<Flame> flames_;
  double previous_shaping_ = 0.0;
  bool has_previous_shaping_ = false;
  int wind_step_ = 0;
  int torque_step_ = 0;
  // The episode so far, for save() and load().
  bool built_ = false;
  std::optional<numpy::Generator> rng_at_reset_;
  std::vector<LunarLanderThrust> thrusts_;
};

/// LunarLander-v3: actions 0-3.
class LunarLander final : public Env<Eigen::VectorXf, int> {
 public:
  explicit LunarLander(LunarLanderParams params = {});
  const LunarLanderWorld& world() const { return world_; }
  RgbFrame render() const override { return world_.render(); }
  int render_fps() const override { return 50; }

 protected:
  void save_state(std::ostream& out) const override;
  void load_state(std::istream& in) override;
  void do_reset(std::optional<std::uint64_t> seed, Eigen::Ref<Eigen::VectorXf> out) override;
  StepStatus do_step(const int& action, Eigen::Ref<Eigen::VectorXf> out) override;

 private:
  LunarLanderWorld world_;
  numpy::EnvRandom rng_;  ///< Gymnasium's np_random
};

/// LunarLander-v3 with continuous=true: actions [main, lateral] in [-1, 1]^2.
class LunarLanderContinuous final : public Env<Eigen::VectorXf, Eigen::VectorXf> {
 public:
  explicit LunarLanderContinuous(LunarLanderParams params = {});
  const LunarLanderWorld& world() const { return world_; }
  RgbFrame render() const override { return world_.render(); }
  int render_fps() const override { return 50; }

 protected:
  void save_state(std::ostream& out) const override;
  void load_state(std::istream& in) override;
  void do_reset(std::optional<std::uint64_t> seed, Eigen::Ref<Eigen::VectorXf> out) override;
  StepStatus do_step(const Eigen::VectorXf& action, Eigen::Ref<Eigen::VectorXf> out) override;

 private:
  LunarLanderWorld world_;
  numpy::EnvRandom rng_;  ///< Gymnasium's np_random
};

/// The heuristic controller from Gymnasium's file (its `heuristic`): points the
/// lander at the pad, hovers in proportion to the horizontal offset, and only
/// slows the fall once a leg touches. Discrete and continuous forms.
int lunar_lander_heuristic(const float* observation);
Eigen::Vector2f lunar_lander_heuristic_continuous(const float* observation);

}  // namespace rl
