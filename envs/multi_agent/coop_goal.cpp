#include "envs/multi_agent/coop_goal.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <istream>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "envs/multi_agent/grid_picture.hpp"

namespace rl {
namespace {

/// The rows of a map, or size x size free cells.
std::vector<std::string> grid_rows(const CoopGoalParams& params) {
  if (params.map.empty()) {
    return std::vector<std::string>(static_cast<std::size_t>(params.size),
                                    std::string(static_cast<std::size_t>(params.size), '.'));
  }
  std::vector<std::string> rows;
  std::stringstream stream(params.map);
  for (std::string row; std::getline(stream, row, '/');) rows.push_back(row);
  return rows;
}

int observation_size(const CoopGoalParams& params) { return 2 * params.agents + 2; }

}  // namespace

void CoopGoalParams::validate() const {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("CoopGoal-v0: " + what);
  };
  require(agents >= 1 && agents <= 8, fmt::format("agents must be 1 to 8, got {}", agents));
  require(size >= 2 && size <= 64, fmt::format("size must be 2 to 64, got {}", size));
  require(step_penalty >= 0, "step_penalty must be >= 0");
  if (map.empty()) {
    require(size * size >= agents + 1,
            fmt::format("a {}x{} grid has no room for the goal and {} agents", size, size, agents));
    return;
  }
  const auto rows = grid_rows(*this);
  require(rows.size() >= 1 && !rows.front().empty(), "map has no rows");
  int free = 0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    require(rows[r].size() == rows.front().size(),
            fmt::format("map row {} has {} cells, row 0 has {}", r, rows[r].size(),
                        rows.front().size()));
    for (char c : rows[r]) {
      require(c == '.' || c == '#',
              fmt::format("map row {} has '{}': cells are '.' (free) or '#' (wall)", r, c));
      free += c == '.';
    }
  }
  require(rows.size() * rows.front().size() >= 2, "map needs at least two cells");
  require(
      free >= agents + 1,
      fmt::format("map has {} free cells, fewer than the goal and {} agents need", free, agents));
}

CoopGoal::CoopGoal(CoopGoalParams params)
    : MultiAgentEnv("CoopGoal-v0", (params.validate(), params.agents),
                    Box(observation_size(params), -1.0f, 1.0f), params.stay ? 5 : 4,
                    Box(observation_size(params), 0.0f, 1.0f)),
      params_(std::move(params)) {
  const auto grid = grid_rows(params_);
  rows_ = static_cast<int>(grid.size());
  cols_ = static_cast<int>(grid.front().size());
  walls_.assign(static_cast<std::size_t>(rows_ * cols_), 0);
  for (int r = 0; r < rows_; ++r) {
    for (int c = 0; c < cols_; ++c) {
      const bool is_wall = grid[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] == '#';
      walls_[static_cast<std::size_t>(r * cols_ + c)] = is_wall;
      if (!is_wall) free_cells_.push_back(r * cols_ + c);
    }
  }
  positions_.assign(static_cast<std::size_t>(params_.agents), free_cells_.front());
  paid_.assign(static_cast<std::size_t>(params_.agents), 0);
}

bool CoopGoal::wall(int row, int col) const {
  return row < 0 || col < 0 || row >= rows_ || col >= cols_ ||
         walls_[static_cast<std::size_t>(row * cols_ + col)];
}

bool CoopGoal::all_on_goal() const {
  return std::all_of(positions_.begin(), positions_.end(), [&](int p) { return p == goal_; });
}

void CoopGoal::do_reset(std::optional<std::uint64_t> seed, Observations& out) {
  numpy::Generator& rng = random_.reset(seed);
  std::vector<int> open = free_cells_;
  const auto take = [&] {
    const auto index =
        static_cast<std::size_t>(rng.integers(0, static_cast<std::int64_t>(open.size())));
    const int cell = open[index];
    open.erase(open.begin() + static_cast<std::ptrdiff_t>(index));
    return cell;
  };
  goal_ = take();
  for (auto& position : positions_) position = take();
  std::fill(paid_.begin(), paid_.end(), 0);
  observe(out);
}

bool CoopGoal::do_step(const std::vector<int>& actions, Observations& out,
                       Eigen::VectorXd& rewards) {
  static constexpr int kRowStep[] = {-1, 1, 0, 0, 0};
  static constexpr int kColStep[] = {0, 0, -1, 1, 0};
  for (std::size_t i = 0; i < positions_.size(); ++i) {
    const int row = positions_[i] / cols_ + kRowStep[actions[i]];
    const int col = positions_[i] % cols_ + kColStep[actions[i]];
    if (!wall(row, col)) positions_[i] = row * cols_ + col;
  }
  const bool together = all_on_goal();
  for (std::size_t i = 0; i < positions_.size(); ++i) {
    const auto agent = static_cast<Eigen::Index>(i);
    rewards[agent] -= params_.step_penalty;
    if (params_.team_reward) {
      if (together) rewards[agent] += params_.goal_reward;
    } else if (!paid_[i] && positions_[i] == goal_) {
      rewards[agent] += params_.goal_reward;
      paid_[i] = 1;
    }
  }
  observe(out);
  return together;
}

void CoopGoal::put_cell(int cell, float* out) const {
  out[0] = rows_ > 1 ? static_cast<float>(cell / cols_) / static_cast<float>(rows_ - 1) : 0.0f;
  out[1] = cols_ > 1 ? static_cast<float>(cell % cols_) / static_cast<float>(cols_ - 1) : 0.0f;
}

void CoopGoal::observe(Observations& out) const {
  const int n = params_.agents;
  for (int i = 0; i < n; ++i) {
    float* row = out.row(i).data();
    put_cell(positions_[static_cast<std::size_t>(i)], row);
    if (params_.partial && i > 0) {  // it knows only where it is
      std::fill(row + 2, row + out.cols(), -1.0f);
      continue;
    }
    int column = 2;
    for (int j = 0; j < n; ++j) {
      if (j != i) put_cell(positions_[static_cast<std::size_t>(j)], row + column), column += 2;
    }
    put_cell(goal_, row + column);
  }
}

RgbFrame CoopGoal::render() const {
  constexpr Color kWall{64, 64, 64}, kGoal{200, 235, 200};
  GridPicture picture(rows_, cols_);
  for (int row = 0; row < rows_; ++row) {
    for (int col = 0; col < cols_; ++col) {
      if (wall(row, col)) picture.fill_cell(row, col, kWall);
    }
  }
  picture.fill_cell(goal_ / cols_, goal_ % cols_, kGoal);
  picture.flag(goal_ / cols_, goal_ % cols_);
  std::vector<std::pair<int, int>> agents;
  for (const int cell : positions_) agents.emplace_back(cell / cols_, cell % cols_);
  picture.agents(agents);
  return picture.frame();
}

Eigen::VectorXf CoopGoal::global_state() const {
  Eigen::VectorXf state(observation_size(params_));
  for (std::size_t i = 0; i < positions_.size(); ++i) put_cell(positions_[i], state.data() + 2 * i);
  put_cell(goal_, state.data() + 2 * positions_.size());
  return state;
}

std::vector<double> CoopGoal::state() const {
  std::vector<double> state;
  for (int p : positions_) state.push_back(p / cols_), state.push_back(p % cols_);
  state.push_back(goal_ / cols_);
  state.push_back(goal_ % cols_);
  for (auto paid : paid_) state.push_back(paid);
  return state;
}

void CoopGoal::set_state(const std::vector<double>& state) {
  const std::size_t n = positions_.size();
  if (state.size() != 3 * n + 2) {
    throw std::invalid_argument(fmt::format(
        "CoopGoal-v0: a state is {} numbers (rows and columns of the agents and the goal, then "
        "whether each agent was paid), got {}",
        3 * n + 2, state.size()));
  }
  const auto cell = [&](std::size_t k) {
    const auto whole = [](double v) { return std::isfinite(v) && v >= 0 && v < 1e6; };
    if (!whole(state[k]) || !whole(state[k + 1])) {
      throw std::invalid_argument(
          fmt::format("CoopGoal-v0: ({}, {}) is not a cell", state[k], state[k + 1]));
    }
    const int row = static_cast<int>(state[k]), col = static_cast<int>(state[k + 1]);
    if (row != state[k] || col != state[k + 1] || wall(row, col)) {
      throw std::invalid_argument(
          fmt::format("CoopGoal-v0: ({}, {}) is not a free cell", state[k], state[k + 1]));
    }
    return row * cols_ + col;
  };
  std::vector<int> positions(n);
  for (std::size_t i = 0; i < n; ++i) positions[i] = cell(2 * i);
  const int goal = cell(2 * n);
  positions_ = positions;
  goal_ = goal;
  for (std::size_t i = 0; i < n; ++i) paid_[i] = state[2 * n + 2 + i] != 0;
  observe(observation_buffer());
}

void CoopGoal::save_state(std::ostream& out) const {
  out << "coop_goal " << goal_;
  for (int p : positions_) out << ' ' << p;
  for (auto paid : paid_) out << ' ' << static_cast<int>(paid);
  out << '\n';
  random_.save(out);
}

void CoopGoal::load_state(std::istream& in) {
  std::string tag;
  in >> tag >> goal_;
  for (int& p : positions_) in >> p;
  for (auto& paid : paid_) {
    int value = 0;
    in >> value;
    paid = static_cast<std::uint8_t>(value != 0);
  }
  if (!in || tag != "coop_goal") throw std::runtime_error("CoopGoal-v0: malformed saved state");
  random_.load(in);
}

}  // namespace rl
