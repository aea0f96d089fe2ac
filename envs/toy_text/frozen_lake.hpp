#pragma once
// FrozenLake-v1, following Gymnasium 1.2 (gymnasium/envs/toy_text/frozen_lake.py).
//
// Cross a frozen lake from S to G without falling into a hole H. Tiles: S start,
// F frozen, H hole, G goal. Actions 0 Left, 1 Down, 2 Right, 3 Up; a move into the
// edge leaves the position unchanged. The observation is row * ncol + col.
// Reaching G or H terminates; G and H are absorbing in the model.
// Slippery ice: the intended direction happens with probability `success_rate`
// (1/3 by default), each perpendicular direction with (1 - success_rate) / 2.
// Reward is reward_schedule[0] on entering G, [1] on entering H, [2] on entering a
// frozen tile (S counts as frozen); Gymnasium's default (1, 0, 0).
// Registered limits: FrozenLake-v1 100 steps (any map), FrozenLake8x8-v1 200 steps.
// Randomness is drawn as Gymnasium draws it, from numpy's default_rng(seed): one
// random() per reset and one per step (categorical_sample, even on ice that
// does not slip), so reset(seed) and a seeded episode's slides equal
// Gymnasium's; a reset without a seed continues the stream.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "rl/env.hpp"
#include "rl/numpy/generator.hpp"
#include "rl/random.hpp"

namespace rl {

/// What defines a lake. The map rows are strings of S, F, H and G.
struct FrozenLakeParams {
  std::vector<std::string> desc;    ///< map rows, all the same length
  bool is_slippery = true;          ///< slide sideways on the ice
  double success_rate = 1.0 / 3.0;  ///< probability of the intended move when slippery
  std::array<double, 3> reward_schedule{1.0, 0.0, 0.0};  ///< rewards for entering G, H, F

  /// Throws std::invalid_argument naming what is wrong with the map or a value.
  void validate() const;
};

class FrozenLake final : public DiscreteEnv {
 public:
  static constexpr int kLeft = 0;
  static constexpr int kDown = 1;
  static constexpr int kRight = 2;
  static constexpr int kUp = 3;
  static constexpr int kNumActions = 4;

  /// Gymnasium's MAPS["4x4"] and MAPS["8x8"].
  static const std::vector<std::string>& map_4x4();
  static const std::vector<std::string>& map_8x8();

  explicit FrozenLake(FrozenLakeParams params);

  const FrozenLakeParams& params() const { return params_; }
  int rows() const { return static_cast<int>(params_.desc.size()); }
  int cols() const { return static_cast<int>(params_.desc.front().size()); }
  char tile(int state) const { return params_.desc[state / cols()][state % cols()]; }

  const TabularModel* model() const override { return &model_; }
  /// The physical state is the position index: {s}.
  /// Gymnasium's picture (64-pixel tiles, at most 512 pixels a side: ice, holes, the goal, the
  /// start, the player).
  RgbFrame render() const override;
  int render_fps() const override { return 4; }
  std::vector<double> state() const override { return {static_cast<double>(position_)}; }
  void set_state(const std::vector<double>& state) override;

 protected:
  void save_state(std::ostream& out) const override;
  void load_state(std::istream& in) override;
  void do_reset(std::optional<std::uint64_t> seed, int& out) override;
  StepStatus do_step(const int& action, int& out) override;

 private:
  FrozenLakeParams params_;
  TabularModel model_;
  numpy::EnvRandom rng_;  ///< Gymnasium's np_random
  int position_ = 0;
};

/// The largest side of a random map (65,536 tiles: as many states for a Q-table).
inline constexpr int kMaxRandomMapSize = 256;
/// How many tiles generate_random_map draws at most, over all its redraws,
/// before it gives up on a `p` too low to leave a path: 78,125 maps of 8 x 8,
/// where p = 0.3 leaves a path about once in 10,000.
inline constexpr std::int64_t kMaxRandomMapTiles = 5'000'000;

/// A random square map of side `size` whose tiles are frozen with probability `p`,
/// redrawn until a path leads from S (top left) to G (bottom right), as Gymnasium's
/// generate_random_map(size, p, seed) draws it from numpy's default_rng(seed).
/// Gymnasium draws for as long as it takes; this throws std::invalid_argument
/// naming size and p once kMaxRandomMapTiles tiles gave no path (p = 0.8 on
/// 8 x 8 needs a handful of draws), and for a size outside 2 to kMaxRandomMapSize.
std::vector<std::string> generate_random_map(int size, double p, numpy::Generator& rng);

/// True if G can be reached from the top-left tile through non-hole tiles.
bool has_path_to_goal(const std::vector<std::string>& desc);

}  // namespace rl
