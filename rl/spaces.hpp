#pragma once
// Observation and action spaces, as Gymnasium's `Discrete`, `MultiDiscrete`, `Box`,
// `Dict` and `Tuple`, and action masks for envs where some actions are illegal.
//
// `Space` is the variant of the leaf spaces (Discrete, MultiDiscrete, Box): one
// env's observations or actions. The composites `Dict` and `Tuple` are separate
// types that hold leaf spaces, not members of `Space`. Why not a recursive
// variant: the typed `Env<Obs, Act>` needs one concrete C++ type per space, which
// a nested space does not have; every `std::get<Box>` and `std::visit` in the
// project would have to handle composites it cannot use; and what multi-agent
// envs need (PettingZoo's parallel API: one observation and one action space per
// agent) is exactly one level of composite, keyed by agent name.

#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <utility>
#include <variant>
#include <vector>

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

/// A vector of independent discrete values: element i is in
/// {start[i], ..., start[i] + nvec[i] - 1} (Gymnasium's MultiDiscrete with a
/// one-dimensional nvec). Values are Eigen::VectorXi.
struct MultiDiscrete {
  /// `nvec` counts per element, each positive; `start` defaults to all zeros.
  explicit MultiDiscrete(std::vector<int> nvec, std::vector<int> start = {});

  /// The number of elements.
  int size() const { return static_cast<int>(nvec.size()); }
  bool contains(const Eigen::VectorXi& value) const;
  /// Each element uniform in its own range.
  Eigen::VectorXi sample(Rng& rng) const;

  Eigen::VectorXi nvec;   ///< how many values each element takes
  Eigen::VectorXi start;  ///< the smallest value of each element
};

/// A box in R^d with per-dimension bounds; infinite bounds are allowed. Values are
/// float32, as Gymnasium's default Box dtype, and always a flat Eigen::VectorXf:
/// a box of shape (C, H, W) holds C * H * W values in row-major order, so element
/// (c, h, w) is at index (c * H + h) * W + w (as numpy and torch lay them out).
struct Box {
  Box(Eigen::VectorXf low, Eigen::VectorXf high);
  /// The same bounds on all `size` dimensions; shape (size,).
  Box(int size, float low, float high);
  /// A box of `shape` (e.g. {4, 10, 10}) with the same bounds everywhere.
  Box(std::vector<int> shape, float low, float high);
  /// A box of `shape` with per-element bounds, flat in row-major order; their
  /// size must be the product of `shape`.
  Box(std::vector<int> shape, Eigen::VectorXf low, Eigen::VectorXf high);

  /// The number of values (the product of `shape`).
  int size() const { return static_cast<int>(low.size()); }
  bool contains(const Eigen::VectorXf& value) const;
  /// Uniform where both bounds are finite, shifted exponential where one is, and
  /// standard normal where neither is (Gymnasium's Box.sample rules).
  Eigen::VectorXf sample(Rng& rng) const;

  Eigen::VectorXf low;     ///< lower bounds, flat row-major, -inf where unbounded
  Eigen::VectorXf high;    ///< upper bounds, flat row-major, +inf where unbounded
  std::vector<int> shape;  ///< dimensions, outermost first: {size} for a vector
};

/// One env's observations or actions.
using Space = std::variant<Discrete, MultiDiscrete, Box>;

/// A value of any Space: int (Discrete), Eigen::VectorXi (MultiDiscrete) or
/// Eigen::VectorXf (Box).
using SpaceValue = std::variant<int, Eigen::VectorXi, Eigen::VectorXf>;

/// True if `value` is of the space's value type and inside it.
bool contains(const Space& space, const SpaceValue& value);
/// A random value of the space (the space's own sample()).
SpaceValue sample(const Space& space, Rng& rng);

/// "Discrete(16)", "MultiDiscrete([3 2])" or "Box(0.0, 1.0, (4, 10, 10), float32)",
/// as Gymnasium prints them, for messages.
std::string describe(const Space& space);
/// {"type": "Discrete", "n": 16, "start": 0}, {"type": "MultiDiscrete", "nvec":
/// [3, 2], "start": [0, 0], ...} or {"type": "Box", "shape": [4, 10, 10], "low":
/// [...], ...} (bounds flat, row-major; infinite bounds as null).
nlohmann::json to_json(const Space& space);

/// The size of a Discrete space; throws std::invalid_argument naming `what` otherwise.
int discrete_size(const Space& space, const std::string& what);

/// Spaces keyed by name, in the order given (Gymnasium's Dict built from a list of
/// pairs): one space per agent of a multi-agent env, keyed by agent name. A value
/// is one SpaceValue per key, in the same order.
struct Dict {
  /// At least one entry; names non-empty and distinct.
  explicit Dict(std::vector<std::pair<std::string, Space>> spaces);

  int size() const { return static_cast<int>(spaces.size()); }
  /// The space named `key`; throws std::invalid_argument naming it and the keys.
  const Space& at(const std::string& key) const;
  /// The position of `key`; throws std::invalid_argument naming it and the keys.
  int index_of(const std::string& key) const;
  std::vector<std::string> keys() const;
  bool contains(const std::vector<SpaceValue>& values) const;
  std::vector<SpaceValue> sample(Rng& rng) const;

  std::vector<std::pair<std::string, Space>> spaces;  ///< (name, space), in order
};

/// Spaces by position (Gymnasium's Tuple). A value is one SpaceValue per space.
struct Tuple {
  /// At least one space.
  explicit Tuple(std::vector<Space> spaces);

  int size() const { return static_cast<int>(spaces.size()); }
  bool contains(const std::vector<SpaceValue>& values) const;
  std::vector<SpaceValue> sample(Rng& rng) const;

  std::vector<Space> spaces;  ///< in order
};

/// "Dict('agent_0': Discrete(6), 'agent_1': Discrete(6))", as Gymnasium prints it.
std::string describe(const Dict& space);
/// {"type": "Dict", "keys": [...in order...], "spaces": {key: space, ...}}.
nlohmann::json to_json(const Dict& space);
/// "Tuple(Discrete(2), Box(...))".
std::string describe(const Tuple& space);
/// {"type": "Tuple", "spaces": [...]}.
nlohmann::json to_json(const Tuple& space);

/// Which values of a Discrete space are legal now: the `action_mask` that
/// PettingZoo envs return with each observation and Gymnasium's
/// `Discrete.sample(mask=...)` takes. Flags are one byte per value (1 = legal),
/// contiguous, so that a batch of masks becomes a tensor without a copy.
class ActionMask {
 public:
  /// Every value of `space` legal.
  explicit ActionMask(const Discrete& space);
  /// `legal[i]` (0 or 1) for value space.start + i; throws std::invalid_argument
  /// unless there is one flag per value, each 0 or 1.
  ActionMask(const Discrete& space, std::vector<std::uint8_t> legal);

  const Discrete& space() const { return space_; }
  /// False for illegal values and for values outside the space.
  bool legal(int value) const {
    return space_.contains(value) && legal_[static_cast<std::size_t>(value - space_.start)] != 0;
  }
  /// Makes `value` legal or not; throws std::invalid_argument outside the space.
  void set(int value, bool legal);
  int num_legal() const;
  bool any() const { return num_legal() > 0; }
  /// A legal value, uniformly among the legal ones; throws std::invalid_argument
  /// (naming the space) when none is legal. Gymnasium returns `start` then, which
  /// would hand an illegal action to the env.
  int sample(Rng& rng) const;
  /// One flag per value, in order.
  const std::vector<std::uint8_t>& flags() const { return legal_; }

 private:
  Discrete space_;
  std::vector<std::uint8_t> legal_;
};

}  // namespace rl
