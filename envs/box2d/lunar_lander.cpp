#include "envs/box2d/lunar_lander.hpp"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "rl/serialize.hpp"

namespace rl {
namespace {

// Gymnasium's constants (pixels unless noted; SCALE pixels per metre).
constexpr double kFps = 50;
constexpr double kScale = 30.0;
constexpr double kMainEnginePower = 13.0;
constexpr double kSideEnginePower = 0.6;
constexpr double kInitialRandom = 1000.0;
constexpr double kLegAway = 20, kLegDown = 18, kLegWidth = 2, kLegHeight = 8;
constexpr double kLegSpringTorque = 40;
constexpr double kSideEngineHeight = 14, kSideEngineAway = 12, kMainEngineY = 4;
constexpr double kViewportW = 600, kViewportH = 400;
constexpr double kWorldW = kViewportW / kScale, kWorldH = kViewportH / kScale;  // metres
constexpr int kChunks = 11;
constexpr double kPadY = kWorldH / 4;
constexpr std::uint16_t kGroundCategory = 0x0001, kHullCategory = 0x0010, kLegCategory = 0x0020;
constexpr double kPi = 3.14159265358979323846;

Box observation_box() {
  Eigen::VectorXf high(8);
  high << 2.5f, 2.5f, 10.f, 10.f, static_cast<float>(2 * kPi), 10.f, 1.f, 1.f;
  Eigen::VectorXf low = -high;
  low[6] = low[7] = 0.f;
  return Box(low, high);
}

double wind_wave(int t) { return std::tanh(std::sin(0.02 * t) + std::sin(kPi * 0.01 * t)); }

}  // namespace

// Box2D's objects and the contact listener that sets the game-over and
// leg-contact flags, as Gymnasium's ContactDetector does.
struct LunarLanderWorld::Bodies : b2ContactListener {
  explicit Bodies(double gravity) : world(b2Vec2(0.0f, static_cast<float>(gravity))) {
    world.SetContactListener(this);
  }
  void BeginContact(b2Contact* contact) override { touch(contact, true); }
  void EndContact(b2Contact* contact) override { touch(contact, false); }
  void touch(b2Contact* contact, bool begins) {
    const b2Body* a = contact->GetFixtureA()->GetBody();
    const b2Body* b = contact->GetFixtureB()->GetBody();
    if (begins && (a == hull || b == hull)) game_over = true;
    for (int i = 0; i < 2; ++i) {
      if (a == legs[i] || b == legs[i]) leg_contact[i] = begins;
    }
  }

  b2World world;
  b2Body* hull = nullptr;
  std::array<b2Body*, 2> legs{};
  std::array<b2RevoluteJoint*, 2> joints{};
  std::array<bool, 2> leg_contact{};
  bool game_over = false;
};

LunarLanderWorld::LunarLanderWorld(LunarLanderParams params) : params_(params) {
  if (!(params.gravity > -12.0 && params.gravity < 0.0)) {
    throw std::invalid_argument("LunarLander: gravity " + std::to_string(params.gravity) +
                                " must be between -12 and 0");
  }
}

LunarLanderWorld::~LunarLanderWorld() = default;

std::vector<std::vector<std::array<double, 2>>> LunarLanderWorld::lander_parts() const {
  std::vector<std::vector<std::array<double, 2>>> parts;
  if (!bodies_) return parts;
  for (const b2Body* body : {bodies_->hull, bodies_->legs[0], bodies_->legs[1]}) {
    for (const b2Fixture* f = body->GetFixtureList(); f; f = f->GetNext()) {
      const auto* polygon = static_cast<const b2PolygonShape*>(f->GetShape());
      std::vector<std::array<double, 2>> corners;
      for (int k = 0; k < polygon->m_count; ++k) {
        const b2Vec2 corner = b2Mul(body->GetTransform(), polygon->m_vertices[k]);
        corners.push_back({corner.x, corner.y});
      }
      parts.push_back(std::move(corners));
    }
  }
  return parts;
}

void LunarLanderWorld::reset(numpy::Generator& rng, Eigen::Ref<Eigen::VectorXf> out) {
  built_ = true;
  rng_at_reset_ = rng;
  thrusts_.clear();
  bodies_ = std::make_unique<Bodies>(params_.gravity);
  b2World& world = bodies_->world;
  has_previous_shaping_ = false;

  // Terrain: 12 heights (the 12th only feeds the first smoothing through
  // Python's index -1), the pad's five flattened, each smoothed with its
  // neighbours.
  std::array<double, kChunks + 1> height{};
  for (double& h : height) h = rng.uniform(0, kWorldH / 2);
  for (int i = kChunks / 2 - 2; i <= kChunks / 2 + 2; ++i)
    height[static_cast<std::size_t>(i)] = kPadY;
  terrain_.assign(kChunks, 0.0);
  for (int i = 0; i < kChunks; ++i) {
    const double before = height[static_cast<std::size_t>(i == 0 ? kChunks : i - 1)];
    terrain_[static_cast<std::size_t>(i)] = 0.33 * (before + height[static_cast<std::size_t>(i)] +
                                                    height[static_cast<std::size_t>(i + 1)]);
  }
  b2BodyDef moon_def;
  b2Body* moon = world.CreateBody(&moon_def);
  b2EdgeShape edge;
  edge.SetTwoSided(b2Vec2(0, 0), b2Vec2(static_cast<float>(kWorldW), 0));
  b2FixtureDef bottom;  // pybox2d's defaults: density 0, friction 0.2
  bottom.shape = &edge;
  moon->CreateFixture(&bottom);
  for (int i = 0; i + 1 < kChunks; ++i) {
    const auto x = [](int k) { return static_cast<float>(kWorldW / (kChunks - 1) * k); };
    edge.SetTwoSided(
        b2Vec2(x(i), static_cast<float>(terrain_[static_cast<std::size_t>(i)])),
        b2Vec2(x(i + 1), static_cast<float>(terrain_[static_cast<std::size_t>(i + 1)])));
    b2FixtureDef surface;
    surface.shape = &edge;
    surface.density = 0.0f;
    surface.friction = 0.1f;
    moon->CreateFixture(&surface);
  }

  // Hull, with its one-step random push.
  const float start_x = static_cast<float>(kWorldW / 2), start_y = static_cast<float>(kWorldH);
  b2BodyDef hull_def;
  hull_def.type = b2_dynamicBody;
  hull_def.position.Set(start_x, start_y);
  b2Body* hull = world.CreateBody(&hull_def);
  const std::array<std::array<double, 2>, 6> hull_poly{
      {{-14, 17}, {-17, 0}, {-17, -10}, {17, -10}, {17, 0}, {14, 17}}};
  std::array<b2Vec2, 6> vertices;
  for (std::size_t k = 0; k < hull_poly.size(); ++k) {
    vertices[k].Set(static_cast<float>(hull_poly[k][0] / kScale),
                    static_cast<float>(hull_poly[k][1] / kScale));
  }
  b2PolygonShape hull_shape;
  hull_shape.Set(vertices.data(), static_cast<int>(vertices.size()));
  b2FixtureDef hull_fixture;
  hull_fixture.shape = &hull_shape;
  hull_fixture.density = 5.0f;
  hull_fixture.friction = 0.1f;
  hull_fixture.restitution = 0.0f;
  hull_fixture.filter.categoryBits = kHullCategory;
  hull_fixture.filter.maskBits = kGroundCategory;
  hull->CreateFixture(&hull_fixture);
  const double push_x = rng.uniform(-kInitialRandom, kInitialRandom);
  const double push_y = rng.uniform(-kInitialRandom, kInitialRandom);
  hull->ApplyForceToCenter(b2Vec2(static_cast<float>(push_x), static_cast<float>(push_y)), true);
  bodies_->hull = hull;

  // Legs on motorised revolute joints with limits (Gymnasium's "esoteric"
  // angles: each leg swings within 0.5 rad).
  for (int k = 0; k < 2; ++k) {
    const int side = k == 0 ? -1 : +1;
    b2BodyDef leg_def;
    leg_def.type = b2_dynamicBody;
    leg_def.position.Set(static_cast<float>(start_x - side * kLegAway / kScale), start_y);
    leg_def.angle = static_cast<float>(side * 0.05);
    b2Body* leg = world.CreateBody(&leg_def);
    b2PolygonShape leg_shape;
    leg_shape.SetAsBox(static_cast<float>(kLegWidth / kScale),
                       static_cast<float>(kLegHeight / kScale));
    b2FixtureDef leg_fixture;
    leg_fixture.shape = &leg_shape;
    leg_fixture.density = 1.0f;
    leg_fixture.restitution = 0.0f;
    leg_fixture.filter.categoryBits = kLegCategory;
    leg_fixture.filter.maskBits = kGroundCategory;
    leg->CreateFixture(&leg_fixture);

    b2RevoluteJointDef joint;
    joint.bodyA = hull;
    joint.bodyB = leg;
    // pybox2d's revoluteJointDef(bodyA=, bodyB=) sets the reference angle to
    // bodyB.angle - bodyA.angle when it is not given, and Gymnasium relies on
    // that: the joint angle (and so the limits below) is measured from the
    // leg's starting tilt. Box2D's C++ definition leaves it at 0.
    joint.referenceAngle = leg->GetAngle() - hull->GetAngle();
    joint.localAnchorA.Set(0, 0);
    joint.localAnchorB.Set(static_cast<float>(side * kLegAway / kScale),
                           static_cast<float>(kLegDown / kScale));
    joint.enableMotor = true;
    joint.enableLimit = true;
    joint.maxMotorTorque = static_cast<float>(kLegSpringTorque);
    joint.motorSpeed = static_cast<float>(0.3 * side);  // low enough not to jump back into the sky
    joint.lowerAngle = side < 0 ? 0.9f - 0.5f : -0.9f;
    joint.upperAngle = side < 0 ? 0.9f : -0.9f + 0.5f;
    bodies_->joints[static_cast<std::size_t>(k)] =
        static_cast<b2RevoluteJoint*>(world.CreateJoint(&joint));
    bodies_->legs[static_cast<std::size_t>(k)] = leg;
  }

  if (params_.enable_wind) {  // v3: fresh offsets at every reset, integers in [-9999, 9999)
    wind_step_ = static_cast<int>(rng.integers(-9999, 9999));
    torque_step_ = static_cast<int>(rng.integers(-9999, 9999));
  }
  step(LunarLanderThrust{}, rng, out);
  thrusts_.clear();  // the no-op step is part of the reset
}

std::array<double, 2> LunarLanderWorld::leg_joint_angles() const {
  if (!bodies_) throw std::logic_error("LunarLander: no episode yet (reset first)");
  return {bodies_->joints[0]->GetJointAngle(), bodies_->joints[1]->GetJointAngle()};
}

void LunarLanderWorld::save(std::ostream& out) const {
  out << "lunar_lander_world " << built_ << ' ';
  if (built_) rng_at_reset_->save(out);
  out << thrusts_.size() << '\n';
  for (const auto& thrust : thrusts_) {
    write_exact(out, thrust.main_power);
    write_exact(out, thrust.side_power);
    out << thrust.side_direction << ' ';
  }
  out << '\n';
}

void LunarLanderWorld::load(std::istream& in, numpy::EnvRandom& rng) {
  std::string tag;
  bool built = false;
  numpy::Generator at_reset(0);
  std::size_t steps = 0;
  in >> tag >> built;
  if (in && built) at_reset.load(in);
  in >> steps;
  if (!in || tag != "lunar_lander_world") {
    in.setstate(std::ios::failbit);
    return;
  }
  std::vector<LunarLanderThrust> thrusts(steps);
  for (auto& thrust : thrusts) {
    thrust.main_power = read_exact(in);
    thrust.side_power = read_exact(in);
    in >> thrust.side_direction;
  }
  if (!in || !built) return;
  Eigen::VectorXf scratch(8);
  numpy::Generator replayed = at_reset;
  reset(replayed, scratch);
  for (const auto& thrust : thrusts) step(thrust, replayed, scratch);
  if (replayed != *rng) {
    throw std::runtime_error(
        "LunarLander: replaying the saved episode did not end in its saved "
        "state (a different build of the physics?)");
  }
}

StepStatus LunarLanderWorld::step(const LunarLanderThrust& thrust, numpy::Generator& rng,
                                  Eigen::Ref<Eigen::VectorXf> out) {
  thrusts_.push_back(thrust);
  Bodies& b = *bodies_;
  b2Body& hull = *b.hull;
  if (params_.enable_wind && !(b.leg_contact[0] || b.leg_contact[1])) {
    const double wind = wind_wave(wind_step_++) * params_.wind_power;
    hull.ApplyForceToCenter(b2Vec2(static_cast<float>(wind), 0.0f), true);
    const double torque = wind_wave(torque_step_++) * params_.turbulence_power;
    hull.ApplyTorque(static_cast<float>(torque), true);
  }

  // Engines: impulses at points dispersed by two fresh uniforms per step.
  const double angle = hull.GetAngle();
  const double tip[2] = {std::sin(angle), std::cos(angle)};
  const double side[2] = {-tip[1], tip[0]};
  double dispersion[2];
  for (double& d : dispersion) d = rng.uniform(-1.0, 1.0) / kScale;
  const b2Vec2 position = hull.GetPosition();
  const auto push = [&](double ox, double oy, double point_x, double point_y, double power) {
    hull.ApplyLinearImpulse(
        b2Vec2(static_cast<float>(-ox * power), static_cast<float>(-oy * power)),
        b2Vec2(static_cast<float>(point_x), static_cast<float>(point_y)), true);
  };
  flames_.clear();
  if (thrust.main_power > 0.0) {
    const double along = kMainEngineY / kScale + 2 * dispersion[0];
    const double ox = tip[0] * along + side[0] * dispersion[1];
    const double oy = -tip[1] * along - side[1] * dispersion[1];
    push(ox, oy, position.x + ox, position.y + oy, kMainEnginePower * thrust.main_power);
    flames_.push_back({position.x + ox, position.y + oy, ox, oy, thrust.main_power});
  }
  if (thrust.side_power > 0.0) {
    const double across = 3 * dispersion[1] + thrust.side_direction * kSideEngineAway / kScale;
    const double ox = tip[0] * dispersion[0] + side[0] * across;
    const double oy = -tip[1] * dispersion[0] - side[1] * across;
    const double x = position.x + ox - tip[0] * 17 / kScale;
    const double y = position.y + oy + tip[1] * kSideEngineHeight / kScale;
    push(ox, oy, x, y, kSideEnginePower * thrust.side_power);
    flames_.push_back({x, y, ox, oy, thrust.side_power});
  }

  b.world.Step(static_cast<float>(1.0 / kFps), 6 * 30, 2 * 30);

  const b2Vec2 pos = hull.GetPosition();
  const b2Vec2 vel = hull.GetLinearVelocity();
  const double state[8] = {
      (pos.x - kWorldW / 2) / (kWorldW / 2),
      (pos.y - (kPadY + kLegDown / kScale)) / (kWorldH / 2),
      vel.x * (kWorldW / 2) / kFps,
      vel.y * (kWorldH / 2) / kFps,
      hull.GetAngle(),
      20.0 * hull.GetAngularVelocity() / kFps,
      b.leg_contact[0] ? 1.0 : 0.0,
      b.leg_contact[1] ? 1.0 : 0.0,
  };
  for (int i = 0; i < 8; ++i) out[i] = static_cast<float>(state[i]);

  const double shaping = -100 * std::hypot(state[0], state[1]) -
                         100 * std::hypot(state[2], state[3]) - 100 * std::abs(state[4]) +
                         10 * state[6] + 10 * state[7];
  double reward = has_previous_shaping_ ? shaping - previous_shaping_ : 0.0;
  previous_shaping_ = shaping;
  has_previous_shaping_ = true;
  reward -= thrust.main_power * 0.30;  // fuel
  reward -= thrust.side_power * 0.03;

  bool terminated = false;
  if (b.game_over || std::abs(state[0]) >= 1.0) {
    terminated = true;
    reward = -100;
  }
  if (!hull.IsAwake()) {
    terminated = true;
    reward = +100;
  }
  return {reward, terminated, false};
}

// --- the two action versions ------------------------------------------------------

LunarLander::LunarLander(LunarLanderParams params)
    : Env("LunarLander", observation_box(), Discrete(4)), world_(params) {}

void LunarLander::do_reset(std::optional<std::uint64_t> seed, Eigen::Ref<Eigen::VectorXf> out) {
  world_.reset(rng_.reset(seed), out);
}

StepStatus LunarLander::do_step(const int& action, Eigen::Ref<Eigen::VectorXf> out) {
  LunarLanderThrust thrust;
  if (action == 2) thrust.main_power = 1.0;
  if (action == 1 || action == 3) {
    thrust.side_power = 1.0;
    thrust.side_direction = action - 2;
  }
  return world_.step(thrust, *rng_, out);
}

namespace {

// What both action versions checkpoint: their generator and the episode.
void save_lander(std::ostream& out, const numpy::EnvRandom& rng, const LunarLanderWorld& world) {
  out << "lunar_lander ";
  rng.save(out);
  out << '\n';
  world.save(out);
}

void load_lander(std::istream& in, numpy::EnvRandom& rng, LunarLanderWorld& world) {
  std::string tag;
  in >> tag;
  if (tag != "lunar_lander") in.setstate(std::ios::failbit);
  if (!in) return;
  rng.load(in);
  world.load(in, rng);
}

}  // namespace

void LunarLander::save_state(std::ostream& out) const { save_lander(out, rng_, world_); }
void LunarLander::load_state(std::istream& in) { load_lander(in, rng_, world_); }
void LunarLanderContinuous::save_state(std::ostream& out) const { save_lander(out, rng_, world_); }
void LunarLanderContinuous::load_state(std::istream& in) { load_lander(in, rng_, world_); }

LunarLanderContinuous::LunarLanderContinuous(LunarLanderParams params)
    : Env("LunarLanderContinuous", observation_box(),
          Box(Eigen::VectorXf::Constant(2, -1.f), Eigen::VectorXf::Constant(2, 1.f))),
      world_(params) {}

void LunarLanderContinuous::do_reset(std::optional<std::uint64_t> seed,
                                     Eigen::Ref<Eigen::VectorXf> out) {
  world_.reset(rng_.reset(seed), out);
}

StepStatus LunarLanderContinuous::do_step(const Eigen::VectorXf& action,
                                          Eigen::Ref<Eigen::VectorXf> out) {
  const double main = std::clamp(static_cast<double>(action[0]), -1.0, 1.0);
  const double lateral = std::clamp(static_cast<double>(action[1]), -1.0, 1.0);
  LunarLanderThrust thrust;
  if (main > 0.0) thrust.main_power = (main + 1.0) * 0.5;
  if (std::abs(lateral) > 0.5) {
    thrust.side_power = std::abs(lateral);
    thrust.side_direction = lateral > 0 ? 1 : -1;
  }
  return world_.step(thrust, *rng_, out);
}

// --- the heuristic ----------------------------------------------------------------

namespace {
struct HeuristicTargets {
  double angle_todo;
  double hover_todo;
};
HeuristicTargets heuristic_targets(const float* s) {
  const double angle_target = std::clamp(s[0] * 0.5 + s[2] * 1.0, -0.4, 0.4);  // towards the pad
  const double hover_target = 0.55 * std::abs(s[0]);  // higher when further off
  HeuristicTargets t{(angle_target - s[4]) * 0.5 - s[5] * 1.0,
                     (hover_target - s[1]) * 0.5 - s[3] * 0.5};
  if (s[6] > 0 || s[7] > 0) t = {0.0, -s[3] * 0.5};  // legs down: only slow the fall
  return t;
}
}  // namespace

int lunar_lander_heuristic(const float* observation) {
  const auto [angle_todo, hover_todo] = heuristic_targets(observation);
  if (hover_todo > std::abs(angle_todo) && hover_todo > 0.05) return 2;
  if (angle_todo < -0.05) return 3;
  if (angle_todo > 0.05) return 1;
  return 0;
}

Eigen::Vector2f lunar_lander_heuristic_continuous(const float* observation) {
  const auto [angle_todo, hover_todo] = heuristic_targets(observation);
  return {static_cast<float>(std::clamp(hover_todo * 20 - 1, -1.0, 1.0)),
          static_cast<float>(std::clamp(-angle_todo * 20, -1.0, 1.0))};
}

}  // namespace rl
