#include "rl/schedule.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "rl/config.hpp"

namespace rl {

double Schedule::value(std::int64_t steps, std::int64_t episodes, double progress) const {
  const double t =
      unit == "progress" ? progress : static_cast<double>(unit == "step" ? steps : episodes);
  if (kind == "exponential") {
    const double v = start * std::pow(decay, t);
    return start >= end ? std::max(end, v) : std::min(end, v);
  }
  if (kind == "linear") return start + (end - start) * std::min(1.0, t / duration);
  return start;
}

void Schedule::validate(const std::string& name) const {
  auto fail = [&](const std::string& field, const std::string& problem) {
    throw std::invalid_argument(fmt::format("{}.{} {}", name, field, problem));
  };
  if (kind != "constant" && kind != "exponential" && kind != "linear") {
    fail("kind", fmt::format("= '{}' is not one of constant, exponential, linear", kind));
  }
  if (unit != "step" && unit != "episode" && unit != "progress") {
    fail("unit", fmt::format("= '{}' is not one of step, episode, progress", unit));
  }
  if (!std::isfinite(start)) fail("start", "must be finite");
  if (!std::isfinite(end)) fail("end", "must be finite");
  if (kind == "exponential" && !(decay > 0.0)) {
    fail("decay", fmt::format("= {} must be positive", decay));
  }
  if (kind == "linear" && !(duration > 0.0)) {
    fail("duration", fmt::format("= {} must be positive", duration));
  }
}

Schedule Schedule::constant(double value) {
  return {"constant", "episode", value, value, 1.0, 1.0};
}

Schedule Schedule::exponential(double start, double end, double decay, std::string unit) {
  return {"exponential", std::move(unit), start, end, decay, 1.0};
}

Schedule Schedule::linear(double start, double end, double duration, std::string unit) {
  return {"linear", std::move(unit), start, end, 1.0, duration};
}

void validate_step_size(const Schedule& rate, const std::string& name, bool counts_episodes) {
  rate.validate(name);
  if (!(rate.start > 0) || !(rate.end >= 0)) {
    throw std::invalid_argument(fmt::format(
        "{} must start above 0 and end at 0 or above, got {} to {}", name, rate.start, rate.end));
  }
  if (!counts_episodes && !rate.is_constant() && rate.unit == "episode") {
    throw std::invalid_argument(
        name + ".unit must be step or progress: this learner counts env steps, not episodes");
  }
}

void bind_schedule(Config& config, const std::string& prefix, Schedule* schedule) {
  config.bind_choice(prefix + ".kind", &schedule->kind, {"constant", "exponential", "linear"},
                     "how the value moves");
  config.bind_shorthand(
      prefix, [schedule](double value) { *schedule = Schedule::constant(value); },
      "a constant value (or the keys below)");
  config.bind_choice(prefix + ".unit", &schedule->unit, {"step", "episode", "progress"},
                     "what t counts (progress: 0 to 1 over the run)");
  config.bind(prefix + ".start", &schedule->start, "value at t = 0");
  config.bind(prefix + ".end", &schedule->end, "value it settles at");
  config.bind(prefix + ".decay", &schedule->decay, "exponential: factor per unit of t");
  config.bind(prefix + ".duration", &schedule->duration, "linear: units of t from start to end");
}

}  // namespace rl
