#pragma once
// CoopGoal-v0: the workshop's bonus exercise. Agents (two by default) and a
// goal on a grid; the agents must stand on the goal at the same time.
//
// Grid: `size` x `size` free cells, or a `map` of rows joined by '/', with
// '.' free and '#' a wall ("...../.#.#./....."). reset(seed) draws, from
// numpy's default_rng(seed) (Gymnasium's np_random), the goal among the free
// cells, then each agent in turn among the free cells that are neither the
// goal nor taken: each an integers(0, n) index into those cells in row-major
// order. Agents may share a cell (they must, on the goal).
//
// Actions: 0 up, 1 down, 2 left, 3 right ("move in 4 directions"), and with
// stay=true a fifth, 4 stay. A move into a wall or off the grid leaves the
// agent where it is. All agents move at once.
//
// Rewards (`reward`):
//   team        every agent gets goal_reward (1) when all agents stand on the
//               goal together, and nothing before: they must coordinate.
//   individual  each agent gets goal_reward the first time it stands on the
//               goal in the episode (and at the end, if it never did before).
// Either way the episode terminates when all agents stand on the goal
// together, and each step costs every agent step_penalty (0). Registered limit:
// 50 steps.
//
// Observation of agent i (6 values with two agents): its own row and column,
// then every other agent's (in agent order), then the goal's, each divided by
// the grid's last row or column index so it lies in [0, 1]. With
// partial=true only agent_0 sees the goal and the others: every other agent
// knows only where it is itself, and sees -1 in every other place (it must
// be told, or search). The global state is the positions of all agents and
// of the goal, scaled the same way.

#include <optional>
#include <string>
#include <vector>

#include "rl/multi_agent_env.hpp"
#include "rl/numpy/generator.hpp"

namespace rl {

struct CoopGoalParams {
  int size = 5;
  std::string map;  ///< rows joined by '/'; empty: size x size free cells
  int agents = 2;
  bool stay = false;
  bool team_reward = true;  ///< false: "individual"
  double goal_reward = 1.0;
  double step_penalty = 0.0;
  bool partial = false;

  /// Throws std::invalid_argument naming the bad value.
  void validate() const;
};

class CoopGoal final : public MultiAgentEnv {
 public:
  enum Action { kUp = 0, kDown = 1, kLeft = 2, kRight = 3, kStay = 4 };

  explicit CoopGoal(CoopGoalParams params = {});

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  bool wall(int row, int col) const;
  /// Cells as row * cols + col.
  int goal() const { return goal_; }
  const std::vector<int>& positions() const { return positions_; }
  /// Whether every agent stands on the goal.
  bool all_on_goal() const;

  Eigen::VectorXf global_state() const override;
  /// The grid (envs/multi_agent/grid_picture.hpp): walls dark, the goal a
  /// flag, each agent a disc.
  RgbFrame render() const override;
  /// [row_0, col_0, ..., goal_row, goal_col, paid_0, ...] (paid: the
  /// individual reward already given).
  std::vector<double> state() const override;
  void set_state(const std::vector<double>& state) override;

 protected:
  void do_reset(std::optional<std::uint64_t> seed, Observations& out) override;
  bool do_step(const std::vector<int>& actions, Observations& out,
               Eigen::VectorXd& rewards) override;
  void save_state(std::ostream& out) const override;
  void load_state(std::istream& in) override;

 private:
  void observe(Observations& out) const;
  /// A cell's row and column, each over its last index, into out[0], out[1].
  void put_cell(int cell, float* out) const;

  CoopGoalParams params_;
  int rows_ = 0, cols_ = 0;
  std::vector<std::uint8_t> walls_;
  std::vector<int> free_cells_;
  int goal_ = 0;
  std::vector<int> positions_;
  std::vector<std::uint8_t> paid_;
  numpy::EnvRandom random_;
};

}  // namespace rl
