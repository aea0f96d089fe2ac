#pragma once
// Observation and action spaces, as Gymnasium's `Discrete` and `Box`.

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <variant>

#include "rl/random.hpp"

namespace rl {

/// The integers {start, ..., start + n - 1}.
struct Discrete {
  explicit Discrete(int n, int start = 0);

  bool contains(int value) const { return value >= start && value < start + n; }
  int sample(Rng& rng) const { return start + uniform_int(rng, n); }

  int n;
  int start;
};

/// A box in R^d with per-dimension bounds; infinite bounds are allowed. Values are
/// float32, as Gymnasium's default Box dtype.
struct Box {
  Box(Eigen::VectorXf low, Eigen::VectorXf high);
  /// The same bounds on all `size` dimensions.
  Box(int size, float low, float high);

  int size() const { return static_cast<int>(low.size()); }
  bool contains(const Eigen::VectorXf& value) const;
  /// Uniform where both bounds are finite, shifted exponential where one is, and
  /// standard normal where neither is (Gymnasium's Box.sample rules).
  Eigen::VectorXf sample(Rng& rng) const;

  Eigen::VectorXf low;
  Eigen::VectorXf high;
};

using Space = std::variant<Discrete, Box>;

/// "Discrete(16)" or "Box(4)" with bounds, for messages.
std::string describe(const Space& space);
/// {"type": "Discrete", "n": 16, "start": 0} or {"type": "Box", "shape": [4], "low": [...], ...}.
nlohmann::json to_json(const Space& space);

/// The size of a Discrete space; throws std::invalid_argument naming `what` otherwise.
int discrete_size(const Space& space, const std::string& what);

}  // namespace rl
