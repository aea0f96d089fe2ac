#pragma once
// Schedules for exploration rates and learning rates: a value that moves from
// `start` toward `end` as steps or episodes go by.
//
//   constant     start, always
//   exponential  max(end, start * decay^t)    (min(end, ...) when growing)
//   linear       start + (end - start) * min(1, t / duration)
//
// t counts env steps, episodes, or the run's progress from 0 to 1 (`unit`:
// step, episode, progress; a learning rate annealed over the whole run is
// linear in progress with duration 1, whatever the run's length). The workshop
// decays epsilon by 0.995 per *step*, which reaches 0.01 after 919 steps: a few
// FrozenLake episodes.
//
// In a config a schedule is a group of keys (`epsilon.kind`, `epsilon.start`,
// ...), or one number for a constant (`learning_rate: 3e-4`).

#include <cstdint>
#include <string>

namespace rl {

class Config;

struct Schedule {
  std::string kind = "constant";  ///< constant | exponential | linear
  std::string unit = "episode";   ///< step | episode | progress: what t counts
  double start = 1.0;             ///< value at t = 0
  double end = 1.0;               ///< floor (or ceiling) the value settles at
  double decay = 1.0;             ///< exponential: factor per unit of t, e.g. 0.995
  double duration = 1.0;          ///< linear: units of t from start to end, e.g. 10000

  /// The value after `steps` env steps and `episodes` episodes, `progress`
  /// (0 to 1) of the way through the run.
  double value(std::int64_t steps, std::int64_t episodes, double progress = 0.0) const;
  /// Whether the value never moves.
  bool is_constant() const { return kind == "constant" || start == end; }
  /// Throws std::invalid_argument naming `name` and the bad field.
  void validate(const std::string& name) const;

  static Schedule constant(double value);
  static Schedule exponential(double start, double end, double decay, std::string unit);
  static Schedule linear(double start, double end, double duration, std::string unit);
};

/// Checks a step size's schedule: valid, starting above 0 and ending at 0 or
/// above; and, for a learner that does not count episodes (`counts_episodes`
/// false), not counted in episodes, which would never move it. Throws
/// std::invalid_argument naming `name`.
void validate_step_size(const Schedule& rate, const std::string& name, bool counts_episodes);

/// Binds the fields of `schedule` as `<prefix>.kind`, `<prefix>.start`, ...,
/// and `<prefix>` itself as the shorthand for a constant.
void bind_schedule(Config& config, const std::string& prefix, Schedule* schedule);

}  // namespace rl
