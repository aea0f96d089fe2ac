#pragma once
// Level-Based Foraging, as lbforaging 2.0.0 defines it (Christianos, Schäfer
// and Albrecht; the ForagingEnv of github.com/semitable/lb-foraging, commit
// 79f383b, "v2.0.0-10"): players with levels collect food with levels on a
// grid; a food is collected when the players next to it that choose LOAD have
// levels summing to at least its level.
//
// reset(seed), with lbforaging's draws from numpy's default_rng(seed):
//   players: permutation(players) of the level bounds (drawn, though equal
//     bounds make it moot); then each player in turn draws row =
//     integers(0, rows), col = integers(0, cols) until the cell is empty, at
//     most 1,000 times, then its level integers(min, max + 1) (no draw when
//     min == max). A cell is empty when no player stands on it, and that
//     includes the positions players held at the end of the previous episode:
//     as in lbforaging, reset(seed) reproduces its start on a fresh env (or
//     after the same previous episode), not on any env.
//   food: the level cap is max_food_level, or else the sum of the three
//     lowest player levels; with force_coop every food gets the cap, else a
//     level integers(min_food_level, cap + 1). permutation(max_num_food) is
//     drawn; then up to 1,000 attempts draw row = integers(1, rows - 1), col =
//     integers(1, cols - 1) (never the border), rejecting a cell with food in
//     its 3x3 neighbourhood or within 2 cells along its row or column (foods
//     end at least 3 apart) or with a player on it. Fewer foods may fit.
// step(actions): 0 NONE, 1 NORTH (row - 1), 2 SOUTH, 3 WEST (col - 1), 4 EAST,
//   5 LOAD. An action that is not valid (a move off the grid or onto food;
//   LOAD with no food beside) becomes NONE. Everyone moves at once: a cell
//   claimed by two or more players (a player standing still claims its own)
//   is taken by none of them; swaps succeed, and a chain can leave two players
//   on one cell, as in lbforaging. Then each group of loaders around a food
//   collects it if their levels sum to at least its level: each gets
//   level_i x food / (sum of levels x total food level spawned) (with
//   normalize_reward; else level_i x food), so a cleared field pays 1 in all;
//   a failed group gets -penalty each. lbforaging pops loaders from a Python
//   set; here they go in index order, which gives the same result in every
//   reachable state (no cell touches two foods).
// End: lbforaging reports terminated = true both when the field is cleared and
//   at max_episode_steps (50); truncated is never set. truncate_at_limit=true
//   reports the limit as truncated instead, as Gymnasium's TimeLimit does (a
//   learner should bootstrap there). Stepping after the end is ResetNeeded
//   here (lbforaging keeps counting).
// Observation of each agent (float32; lbforaging's vector observation):
//   max_num_food triples (row, col, level) of the food it sees, row-major,
//   then (row, col, level) of itself and of the other players it sees in index
//   order, packed, the unused slots (-1, -1, 0). Coordinates are relative to
//   (max(r - sight, 0), max(c - sight, 0)) for the observer at (r, c). Food is
//   seen inside the window clipped to the grid; players within 0 .. 2 x sight
//   of that origin on both axes (lbforaging's test, which is not clipped: near
//   the top and left edges a player sees further than it is seen).
//   observe_agent_levels=false drops the players' levels.
// Global state: every food slot and every player (row, col, level), absolute,
// in index order. Action masks: the valid actions.

#include <optional>
#include <vector>

#include "rl/multi_agent_env.hpp"
#include "rl/numpy/generator.hpp"

namespace rl {

struct ForagingParams {
  int players = 2;
  int min_player_level = 1, max_player_level = 2;
  int rows = 8, cols = 8;
  int min_food_level = 1;
  std::optional<int> max_food_level;  ///< nullopt: the sum of the three lowest player levels
  int max_num_food = 2;
  int sight = 8;
  int max_episode_steps = 50;
  bool force_coop = false;
  bool normalize_reward = true;
  bool observe_agent_levels = true;
  double penalty = 0.0;
  bool truncate_at_limit = false;

  /// Throws std::invalid_argument naming the bad value.
  void validate() const;
};

class LevelBasedForaging final : public MultiAgentEnv {
 public:
  enum Action { kNone = 0, kNorth = 1, kSouth = 2, kWest = 3, kEast = 4, kLoad = 5 };

  explicit LevelBasedForaging(ForagingParams params = {});

  const ForagingParams& params() const { return params_; }
  /// Food level at a cell (0: none).
  int food(int row, int col) const { return field_[cell(row, col)]; }
  int player_row(int i) const { return rows_of_players_[static_cast<std::size_t>(i)]; }
  int player_col(int i) const { return cols_of_players_[static_cast<std::size_t>(i)]; }
  int player_level(int i) const { return levels_[static_cast<std::size_t>(i)]; }
  /// The total food level at the last reset (the rewards' normaliser).
  int food_spawned() const { return food_spawned_; }

  Eigen::VectorXf global_state() const override;
  ActionMasks action_masks() const override;
  /// [row, col, level of each player, then the field's food levels row-major].
  /// lbforaging's picture (envs/multi_agent/grid_picture.hpp): food with
  /// its level, players with theirs.
  RgbFrame render() const override;
  std::vector<double> state() const override;
  void set_state(const std::vector<double>& state) override;

 protected:
  void do_reset(std::optional<std::uint64_t> seed, Observations& out) override;
  bool do_step(const std::vector<int>& actions, Observations& out,
               Eigen::VectorXd& rewards) override;
  void save_state(std::ostream& out) const override;
  void load_state(std::istream& in) override;

 private:
  std::size_t cell(int row, int col) const {
    return static_cast<std::size_t>(row * params_.cols + col);
  }
  bool occupied(int row, int col) const;
  void spawn_players(numpy::Generator& rng);
  void spawn_food(numpy::Generator& rng);
  bool valid(int player, int action) const;
  bool next_to_food(int row, int col) const;
  void observe(Observations& out) const;
  /// food_cells_ from the field.
  void index_food();

  ForagingParams params_;
  std::vector<int> field_;
  std::vector<int> food_cells_;  ///< the cells with food, row-major: what observations list
  std::vector<int> rows_of_players_, cols_of_players_, levels_;  ///< -1: never placed
  int food_spawned_ = 0;
  int current_step_ = 0;
  numpy::EnvRandom random_;
};

}  // namespace rl
