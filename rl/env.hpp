#pragma once
// The environment interface, with Gymnasium's semantics in C++ spelling:
// `reset(seed)` returns the first observation; `step(action)` returns the next
// observation, the reward, and `terminated` (the MDP reached a terminal state) and
// `truncated` (the episode was cut short, e.g. by a time limit) kept apart.
//
// Two layers:
// - `Env<Obs, Act>` is typed (`int` for Discrete, `Eigen::VectorXf` for Box, and for
//   actions also `Eigen::VectorXi` for MultiDiscrete). Concrete envs derive from it
//   and implement `do_reset` / `do_step`; agents are written against it. A Box
//   observation of shape (C, H, W) is still one flat vector, in row-major order.
// - `AnyEnv` is its untyped face, the one the registry returns and generic tools
//   (the `rl_env` inspector, checkers) use: observations and actions as flat float
//   vectors, a discrete value as a vector of one element, a multi-discrete one as a
//   vector of its integers.
//
// The base class enforces the episode protocol for every env: `step()` before the
// first `reset()` or after the episode ended, and an action outside the action
// space, throw instead of silently continuing.

#include <Eigen/Core>
#include <iosfwd>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "rl/render/rgb_frame.hpp"
#include "rl/spaces.hpp"
#include "rl/tabular_model.hpp"

namespace rl {

/// What a step reports besides the observation.
struct StepStatus {
  double reward = 0.0;
  bool terminated = false;
  bool truncated = false;

  bool done() const { return terminated || truncated; }
};

/// What `step()` returns.
template <class Obs>
struct StepResult {
  Obs observation;
  double reward = 0.0;
  bool terminated = false;
  bool truncated = false;

  bool done() const { return terminated || truncated; }
};

/// Where an env writes an observation: an `int&`, or an `Eigen::Ref` that views a
/// vector or a row of a caller's buffer (a vector env's contiguous batch), so
/// stepping allocates nothing.
template <class Obs>
using ObservationRef =
    std::conditional_t<std::is_same_v<Obs, int>, int&, Eigen::Ref<Eigen::VectorXf>>;

/// `step()` was called before `reset()` or after the episode had ended.
class ResetNeeded : public std::logic_error {
  using std::logic_error::logic_error;
};

/// The env does not offer what was asked (physical state, model, ...).
class NotSupported : public std::logic_error {
  using std::logic_error::logic_error;
};

/// The untyped face of every env.
class AnyEnv {
 public:
  virtual ~AnyEnv() = default;

  /// Human-readable name used in messages: the registered ID when made through the
  /// registry, else the class's own name.
  const std::string& name() const { return name_; }
  void set_name(std::string name) { name_ = std::move(name); }

  const Space& observation_space() const { return observation_space_; }
  const Space& action_space() const { return action_space_; }

  virtual Eigen::VectorXf reset_flat(std::optional<std::uint64_t> seed) = 0;
  virtual StepResult<Eigen::VectorXf> step_flat(const Eigen::VectorXf& action) = 0;

  /// The physical state (Gymnasium's `env.unwrapped.state`), for tests and replays.
  virtual std::vector<double> state() const { throw unsupported("state()"); }
  /// Overwrites the physical state after a reset; throws if `state` is invalid.
  virtual void set_state(const std::vector<double>& /*state*/) { throw unsupported("set_state()"); }
  /// The env now as a picture (Gymnasium's render_mode="rgb_array", its frame
  /// size and colours where it has a twin); drawn only when asked. Throws
  /// NotSupported for an env that does not draw.
  virtual RgbFrame render() const { throw unsupported("render()"); }
  /// Frames a second a video of the env plays at (Gymnasium's
  /// metadata["render_fps"]).
  virtual int render_fps() const { return 30; }
  /// The full transition model, for envs that have one (FrozenLake); else nullptr.
  virtual const TabularModel* model() const { return nullptr; }
  /// The episode limit a TimeLimit wrapper imposes, if any.
  virtual std::optional<int> max_episode_steps() const { return std::nullopt; }
  /// The innermost env, under all wrappers (Gymnasium's `env.unwrapped`).
  virtual const AnyEnv& unwrapped() const { return *this; }

  /// True once an episode has ended and until the next reset.
  bool needs_reset() const { return needs_reset_; }

  /// Writes everything that decides what the env does next (physical state,
  /// generator, counters, the episode protocol), so that load() continues it
  /// exactly: what checkpoints of a training run need. Throws NotSupported for
  /// envs that do not implement save_state().
  void save(std::ostream& out) const;
  /// Restores what save() wrote; throws std::runtime_error if it is malformed.
  void load(std::istream& in);

 protected:
  AnyEnv(std::string name, Space observation_space, Space action_space)
      : name_(std::move(name)),
        observation_space_(std::move(observation_space)),
        action_space_(std::move(action_space)) {}

  NotSupported unsupported(const std::string& what) const {
    return NotSupported(name_ + " does not support " + what);
  }

  /// The env's own part of save() / load().
  virtual void save_state(std::ostream& /*out*/) const { throw unsupported("save()"); }
  virtual void load_state(std::istream& /*in*/) { throw unsupported("load()"); }

  // The episode protocol, shared by both layers.
  void begin_episode() { needs_reset_ = false, has_reset_ = true; }
  void check_can_step() const;
  void end_episode_if(bool done) { needs_reset_ = needs_reset_ || done; }

 private:
  std::string name_;
  Space observation_space_;
  Space action_space_;
  bool needs_reset_ = true;
  bool has_reset_ = false;
};

/// The typed env. `Obs` is `int` (Discrete) or `Eigen::VectorXf` (Box, any shape);
/// `Act` is `int` (Discrete), `Eigen::VectorXi` (MultiDiscrete) or `Eigen::VectorXf`
/// (Box).
template <class Obs, class Act>
class Env : public AnyEnv {
  static_assert(std::is_same_v<Obs, int> || std::is_same_v<Obs, Eigen::VectorXf>,
                "observations are int (Discrete) or Eigen::VectorXf (Box)");
  static_assert(std::is_same_v<Act, int> || std::is_same_v<Act, Eigen::VectorXi> ||
                    std::is_same_v<Act, Eigen::VectorXf>,
                "actions are int (Discrete), Eigen::VectorXi (MultiDiscrete) or "
                "Eigen::VectorXf (Box)");

 public:
  using Observation = Obs;
  using Action = Act;
  using Step = StepResult<Obs>;

  /// Starts an episode. With a seed, the env's generator is reseeded first (so the
  /// same seed gives the same episode); without one it continues its stream.
  Obs reset(std::optional<std::uint64_t> seed = std::nullopt) {
    Obs first = blank_observation();
    reset(seed, first);
    return first;
  }
  /// As reset(seed), writing the first observation into `out`.
  void reset(std::optional<std::uint64_t> seed, ObservationRef<Obs> out) {
    do_reset(seed, out);
    begin_episode();
  }

  /// Applies `action`. Throws ResetNeeded before the first reset or after the
  /// episode ended, and std::invalid_argument for an action outside the space (a
  /// Discrete or MultiDiscrete value out of range; a Box action of the wrong size
  /// or not finite: in-range is not required, as Gymnasium's envs clip).
  Step step(const Act& action) {
    Step result{blank_observation()};
    const StepStatus status = step(action, result.observation);
    result.reward = status.reward;
    result.terminated = status.terminated;
    result.truncated = status.truncated;
    return result;
  }
  /// As step(action), writing the observation into `out`: the allocation-free path.
  StepStatus step(const Act& action, ObservationRef<Obs> out) {
    check_can_step();
    check_action(action);
    const StepStatus status = do_step(action, out);
    end_episode_if(status.done());
    return status;
  }

  Eigen::VectorXf reset_flat(std::optional<std::uint64_t> seed) final { return flat(reset(seed)); }
  StepResult<Eigen::VectorXf> step_flat(const Eigen::VectorXf& action) final {
    Step result = step(typed_action(action));
    return {flat(result.observation), result.reward, result.terminated, result.truncated};
  }

  /// An observation of the right shape (0, or a vector of the Box's size).
  Obs blank_observation() const;

 protected:
  using AnyEnv::AnyEnv;

  /// Starts an episode (see reset) and writes the first observation into `out`.
  virtual void do_reset(std::optional<std::uint64_t> seed, ObservationRef<Obs> out) = 0;
  /// Applies a valid action in a running episode and writes the observation into `out`.
  virtual StepStatus do_step(const Act& action, ObservationRef<Obs> out) = 0;

 private:
  void check_action(const Act& action) const;
  /// The action type does not match the action space: a bug in the env's constructor.
  std::logic_error mismatched_action_space(const std::string& type) const;
  static Eigen::VectorXf flat(const Obs& obs);
  Act typed_action(const Eigen::VectorXf& action) const;
};

/// A wrapper forwards everything to the env it owns; subclasses change what they
/// need (see TimeLimit and EpisodeStatistics).
template <class Obs, class Act>
class Wrapper : public Env<Obs, Act> {
 public:
  explicit Wrapper(std::unique_ptr<Env<Obs, Act>> inner)
      : Env<Obs, Act>(checked(inner).name(), checked(inner).observation_space(),
                      checked(inner).action_space()),
        inner_(std::move(inner)) {}
  /// A wrapper that changes the observations' space (normalisation, say).
  Wrapper(std::unique_ptr<Env<Obs, Act>>&& inner, Space observation_space)
      : Env<Obs, Act>(checked(inner).name(), std::move(observation_space),
                      checked(inner).action_space()),
        inner_(std::move(inner)) {}

  Env<Obs, Act>& inner() { return *inner_; }
  const Env<Obs, Act>& inner() const { return *inner_; }

  std::vector<double> state() const override { return inner_->state(); }
  void set_state(const std::vector<double>& state) override { inner_->set_state(state); }
  RgbFrame render() const override { return inner_->render(); }
  int render_fps() const override { return inner_->render_fps(); }
  const TabularModel* model() const override { return inner_->model(); }
  std::optional<int> max_episode_steps() const override { return inner_->max_episode_steps(); }
  const AnyEnv& unwrapped() const override { return inner_->unwrapped(); }

 protected:
  void save_state(std::ostream& out) const override { inner_->save(out); }
  void load_state(std::istream& in) override { inner_->load(in); }
  void do_reset(std::optional<std::uint64_t> seed, ObservationRef<Obs> out) override {
    inner_->reset(seed, out);
  }
  StepStatus do_step(const Act& action, ObservationRef<Obs> out) override {
    return inner_->step(action, out);
  }

 private:
  static const Env<Obs, Act>& checked(const std::unique_ptr<Env<Obs, Act>>& env) {
    if (!env) throw std::invalid_argument("Wrapper: the wrapped env is null");
    return *env;
  }

  std::unique_ptr<Env<Obs, Act>> inner_;
};

using DiscreteEnv = Env<int, int>;

}  // namespace rl

#include "rl/env_impl.hpp"
