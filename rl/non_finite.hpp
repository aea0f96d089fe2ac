#pragma once
// A NaN or an infinity where an env hands the learner a number (an observation,
// a reward): an env bug or a simulation that blew up, which nothing can learn
// from. rl::VectorEnv checks every step and reset and throws NonFiniteStep;
// rl::TrainingRun catches it, stops the run at that step with a diagnostic
// naming the quantity, and ships the last policy whose numbers were finite
// (as SB3's VecCheckNan raises, but part of every run).

#include <cstdint>
#include <stdexcept>
#include <string>

namespace rl {

class NonFiniteStep : public std::runtime_error {
 public:
  /// `quantity` names what and where, e.g. "observation[2] of env 3".
  NonFiniteStep(std::string quantity, double value, std::int64_t env_step)
      : std::runtime_error(quantity + " became " + std::to_string(value) + " at env step " +
                           std::to_string(env_step)),
        quantity_(std::move(quantity)),
        value_(value),
        env_step_(env_step) {}

  const std::string& quantity() const { return quantity_; }
  double value() const { return value_; }
  /// Env steps taken before the one that gave it (what VectorEnv::total_steps() said).
  std::int64_t env_step() const { return env_step_; }

 private:
  std::string quantity_;
  double value_;
  std::int64_t env_step_;
};

}  // namespace rl
