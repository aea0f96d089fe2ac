#include "envs/multi_agent/level_based_foraging.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <istream>
#include <ostream>
#include <stdexcept>

#include "envs/multi_agent/grid_picture.hpp"

namespace rl {
namespace {

int food_level_cap(const ForagingParams& p) {
  return p.max_food_level.value_or(p.max_player_level * std::min(3, p.players));
}

int observation_size(const ForagingParams& p) {
  return 3 * p.max_num_food + (p.observe_agent_levels ? 3 : 2) * p.players;
}

Box observation_box(const ForagingParams& p) {
  const int size = observation_size(p);
  Eigen::VectorXf low = Eigen::VectorXf::Constant(size, -1.0f);
  Eigen::VectorXf high(size);
  int k = 0;
  // lbforaging gives a row the bound cols - 1 and a column rows - 1, which
  // its own observations leave on a field that is not square: here each gets
  // its own (the same on square fields).
  for (int f = 0; f < p.max_num_food; ++f) {
    low[k + 2] = 0.0f;
    high[k++] = static_cast<float>(p.rows - 1);
    high[k++] = static_cast<float>(p.cols - 1);
    high[k++] = static_cast<float>(food_level_cap(p));
  }
  for (int i = 0; i < p.players; ++i) {
    high[k++] = static_cast<float>(p.rows - 1);
    high[k++] = static_cast<float>(p.cols - 1);
    if (p.observe_agent_levels) {
      low[k] = 0.0f;
      high[k++] = static_cast<float>(p.max_player_level);
    }
  }
  return Box(low, high);
}

Box state_box(const ForagingParams& p) {
  ForagingParams with_levels = p;
  with_levels.observe_agent_levels = true;
  return observation_box(with_levels);
}

constexpr int kRowStep[] = {0, -1, 1, 0, 0, 0};
constexpr int kColStep[] = {0, 0, 0, -1, 1, 0};

}  // namespace

void ForagingParams::validate() const {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("Level-Based Foraging: " + what);
  };
  require(players >= 1 && players <= 32, fmt::format("players must be 1 to 32, got {}", players));
  require(rows >= 3 && cols >= 3 && rows <= 256 && cols <= 256,
          fmt::format("the field must be 3x3 to 256x256, got {}x{}", rows, cols));
  require(  // after the sides' limits, so that rows * cols cannot overflow
      players < rows * cols,
      fmt::format("{} players do not fit on a {}x{} field with room to move", players, rows, cols));
  require(min_player_level >= 1 && min_player_level <= max_player_level,
          fmt::format("player levels must satisfy 1 <= min <= max, got {} and {}", min_player_level,
                      max_player_level));
  require(min_food_level >= 1, fmt::format("min_food_level must be >= 1, got {}", min_food_level));
  require(!max_food_level || *max_food_level >= min_food_level,
          fmt::format("max_food_level {} is below min_food_level {}", max_food_level.value_or(0),
                      min_food_level));
  require(max_num_food >= 1 && max_num_food <= 64,
          fmt::format("max_num_food must be 1 to 64, got {}", max_num_food));
  // A sight of the field's longest side already sees all of it (and 2 * sight
  // must not overflow): 1 to 256, as the sides.
  require(sight >= 1 && sight <= 256, fmt::format("sight must be 1 to 256, got {}", sight));
  require(max_episode_steps >= 1,
          fmt::format("max_episode_steps must be >= 1, got {}", max_episode_steps));
  require(penalty >= 0, fmt::format("penalty must be >= 0, got {}", penalty));
}

LevelBasedForaging::LevelBasedForaging(ForagingParams params)
    : MultiAgentEnv("Level-Based Foraging", (params.validate(), params.players),
                    observation_box(params), 6, state_box(params)),
      params_(std::move(params)) {
  field_.assign(static_cast<std::size_t>(params_.rows * params_.cols), 0);
  rows_of_players_.assign(static_cast<std::size_t>(params_.players), -1);
  cols_of_players_.assign(static_cast<std::size_t>(params_.players), -1);
  levels_.assign(static_cast<std::size_t>(params_.players), 0);
  if (params_.truncate_at_limit) set_episode_limit(params_.max_episode_steps);
}

bool LevelBasedForaging::occupied(int row, int col) const {
  if (field_[cell(row, col)] != 0) return true;
  for (std::size_t i = 0; i < levels_.size(); ++i) {
    if (rows_of_players_[i] == row && cols_of_players_[i] == col) return true;
  }
  return false;
}

void LevelBasedForaging::spawn_players(numpy::Generator& rng) {
  rng.permutation(params_.players);  // of the level bounds: drawn, and moot with one bound each
  for (std::size_t i = 0; i < levels_.size(); ++i) {
    for (int attempt = 0; attempt < 1000; ++attempt) {
      const int row = static_cast<int>(rng.integers(0, params_.rows));
      const int col = static_cast<int>(rng.integers(0, params_.cols));
      if (occupied(row, col)) continue;
      rows_of_players_[i] = row;
      cols_of_players_[i] = col;
      levels_[i] =
          static_cast<int>(rng.integers(params_.min_player_level, params_.max_player_level + 1));
      break;
    }
    // lbforaging leaves such a player where it was; one never placed has nowhere to be.
    if (rows_of_players_[i] < 0) {
      throw std::runtime_error(
          fmt::format("{}: player {} found no free cell in 1,000 draws on a {}x{} field", name(), i,
                      params_.rows, params_.cols));
    }
  }
}

void LevelBasedForaging::spawn_food(numpy::Generator& rng) {
  std::vector<int> sorted = levels_;
  std::sort(sorted.begin(), sorted.end());
  int lowest_three = 0;
  for (std::size_t i = 0; i < std::min<std::size_t>(3, sorted.size()); ++i)
    lowest_three += sorted[i];
  const int high = params_.max_food_level.value_or(lowest_three);
  const int low = params_.force_coop ? high : params_.min_food_level;
  rng.permutation(params_.max_num_food);  // of the level bounds, as above
  const auto sum = [&](int r0, int r1, int c0, int c1) {
    int total = 0;
    for (int r = std::max(r0, 0); r <= std::min(r1, params_.rows - 1); ++r) {
      for (int c = std::max(c0, 0); c <= std::min(c1, params_.cols - 1); ++c) {
        total += field_[cell(r, c)];
      }
    }
    return total;
  };
  int count = 0;
  for (int attempt = 0; count < params_.max_num_food && attempt < 1000; ++attempt) {
    const int row = static_cast<int>(rng.integers(1, params_.rows - 1));
    const int col = static_cast<int>(rng.integers(1, params_.cols - 1));
    if (sum(row - 1, row + 1, col - 1, col + 1) > 0) continue;
    if (sum(row - 2, row + 2, col, col) + sum(row, row, col - 2, col + 2) > 0) continue;
    if (occupied(row, col)) continue;
    field_[cell(row, col)] = static_cast<int>(rng.integers(low, high + 1));
    ++count;
  }
}

void LevelBasedForaging::do_reset(std::optional<std::uint64_t> seed, Observations& out) {
  numpy::Generator& rng = random_.reset(seed);
  std::fill(field_.begin(), field_.end(), 0);
  spawn_players(rng);
  spawn_food(rng);
  index_food();
  food_spawned_ = 0;
  for (int level : field_) food_spawned_ += level;
  current_step_ = 0;
  observe(out);
}

bool LevelBasedForaging::next_to_food(int row, int col) const {
  const int r0 = std::max(row - 1, 0), r1 = std::min(row + 1, params_.rows - 1);
  const int c0 = std::max(col - 1, 0), c1 = std::min(col + 1, params_.cols - 1);
  return field_[cell(r0, col)] + field_[cell(r1, col)] + field_[cell(row, c0)] +
             field_[cell(row, c1)] >
         0;
}

bool LevelBasedForaging::valid(int player, int action) const {
  const int row = rows_of_players_[static_cast<std::size_t>(player)];
  const int col = cols_of_players_[static_cast<std::size_t>(player)];
  if (action == kNone) return true;
  if (action == kLoad) return next_to_food(row, col);
  const int r = row + kRowStep[action], c = col + kColStep[action];
  return r >= 0 && c >= 0 && r < params_.rows && c < params_.cols && field_[cell(r, c)] == 0;
}

MultiAgentEnv::ActionMasks LevelBasedForaging::action_masks() const {
  ActionMasks masks(params_.players, 6);
  for (int i = 0; i < params_.players; ++i) {
    for (int a = 0; a < 6; ++a) masks(i, a) = valid(i, a);
  }
  return masks;
}

bool LevelBasedForaging::do_step(const std::vector<int>& actions, Observations& out,
                                 Eigen::VectorXd& rewards) {
  ++current_step_;
  const auto n = static_cast<std::size_t>(params_.players);
  // Effective actions and the cells they claim (a player standing still claims its own).
  int effective[32], target_row[32], target_col[32];
  for (std::size_t i = 0; i < n; ++i) {
    const int action = actions[i];
    effective[i] = valid(static_cast<int>(i), action) ? action : kNone;
    target_row[i] = rows_of_players_[i] + kRowStep[effective[i]];
    target_col[i] = cols_of_players_[i] + kColStep[effective[i]];
  }
  for (std::size_t i = 0; i < n; ++i) {
    int claims = 0;
    for (std::size_t j = 0; j < n; ++j) {
      claims += target_row[j] == target_row[i] && target_col[j] == target_col[i];
    }
    if (claims == 1) rows_of_players_[i] = target_row[i], cols_of_players_[i] = target_col[i];
  }
  // Loading: each group of loaders around one food, in index order.
  bool loading[32];
  for (std::size_t i = 0; i < n; ++i) loading[i] = effective[i] == kLoad;
  for (std::size_t p = 0; p < n; ++p) {
    if (!loading[p]) continue;
    const int row = rows_of_players_[p], col = cols_of_players_[p];
    int food_row = -1, food_col = -1;
    if (row > 0 && field_[cell(row - 1, col)] > 0) {
      food_row = row - 1, food_col = col;
    } else if (row < params_.rows - 1 && field_[cell(row + 1, col)] > 0) {
      food_row = row + 1, food_col = col;
    } else if (col > 0 && field_[cell(row, col - 1)] > 0) {
      food_row = row, food_col = col - 1;
    } else if (col < params_.cols - 1 && field_[cell(row, col + 1)] > 0) {
      food_row = row, food_col = col + 1;
    }
    if (food_row < 0) {
      loading[p] = false;
      continue;
    }
    bool group[32] = {};
    int level_sum = 0;
    for (std::size_t g = 0; g < n; ++g) {
      if (!loading[g]) continue;
      if (std::abs(rows_of_players_[g] - food_row) + std::abs(cols_of_players_[g] - food_col) != 1)
        continue;
      group[g] = true;
      loading[g] = false;
      level_sum += levels_[g];
    }
    const int food_level = field_[cell(food_row, food_col)];
    for (std::size_t g = 0; g < n; ++g) {
      if (!group[g]) continue;
      const auto agent = static_cast<Eigen::Index>(g);
      if (level_sum < food_level) {
        rewards[agent] -= params_.penalty;
      } else {
        rewards[agent] = static_cast<double>(levels_[g] * food_level);
        if (params_.normalize_reward) {
          rewards[agent] /= static_cast<double>(level_sum * food_spawned_);
        }
      }
    }
    if (level_sum >= food_level) {
      const int eaten = static_cast<int>(cell(food_row, food_col));
      field_[static_cast<std::size_t>(eaten)] = 0;
      food_cells_.erase(std::find(food_cells_.begin(), food_cells_.end(), eaten));
    }
  }
  observe(out);
  const bool cleared = food_cells_.empty();
  if (params_.truncate_at_limit) return cleared;  // the base's limit truncates
  return cleared || current_step_ >= params_.max_episode_steps;
}

void LevelBasedForaging::observe(Observations& out) const {
  const int sight = params_.sight;
  const int per_player = params_.observe_agent_levels ? 3 : 2;
  const int food_slots = params_.max_num_food;
  for (int i = 0; i < params_.players; ++i) {
    const auto me = static_cast<std::size_t>(i);
    const int row = rows_of_players_[me], col = cols_of_players_[me];
    const int origin_row = std::max(row - sight, 0), origin_col = std::max(col - sight, 0);
    auto obs = out.row(i);
    for (int k = 0; k < food_slots; ++k) {
      obs[3 * k] = -1.0f, obs[3 * k + 1] = -1.0f, obs[3 * k + 2] = 0.0f;
    }
    const int last_row = std::min(row + sight, params_.rows - 1);
    const int last_col = std::min(col + sight, params_.cols - 1);
    int slot = 0;
    for (int food_cell : food_cells_) {
      const int r = food_cell / params_.cols, c = food_cell % params_.cols;
      if (r < origin_row || r > last_row || c < origin_col || c > last_col) continue;
      if (slot == food_slots) break;
      obs[3 * slot] = static_cast<float>(r - origin_row);
      obs[3 * slot + 1] = static_cast<float>(c - origin_col);
      obs[3 * slot + 2] = static_cast<float>(field_[static_cast<std::size_t>(food_cell)]);
      ++slot;
    }
    int at = 3 * food_slots;
    const auto put = [&](std::size_t j) {
      obs[at] = static_cast<float>(rows_of_players_[j] - origin_row);
      obs[at + 1] = static_cast<float>(cols_of_players_[j] - origin_col);
      if (per_player == 3) obs[at + 2] = static_cast<float>(levels_[j]);
      at += per_player;
    };
    put(me);
    for (std::size_t j = 0; j < levels_.size(); ++j) {
      if (j == me) continue;
      const int dr = rows_of_players_[j] - origin_row, dc = cols_of_players_[j] - origin_col;
      if (dr >= 0 && dc >= 0 && dr <= 2 * sight && dc <= 2 * sight) put(j);
    }
    for (; at < obs.size(); at += per_player) {
      obs[at] = -1.0f, obs[at + 1] = -1.0f;
      if (per_player == 3) obs[at + 2] = 0.0f;
    }
  }
}

void LevelBasedForaging::index_food() {
  food_cells_.clear();
  for (std::size_t k = 0; k < field_.size(); ++k) {
    if (field_[k] > 0) food_cells_.push_back(static_cast<int>(k));
  }
}

RgbFrame LevelBasedForaging::render() const {
  GridPicture picture(params_.rows, params_.cols);
  for (const int cell : food_cells_) picture.apple(cell / params_.cols, cell % params_.cols);
  std::vector<std::pair<int, int>> players;
  for (int i = 0; i < num_agents(); ++i) {
    if (player_row(i) >= 0) players.emplace_back(player_row(i), player_col(i));
  }
  picture.agents(players);
  for (const int cell : food_cells_) {
    picture.badge(cell / params_.cols, cell % params_.cols, field_[static_cast<std::size_t>(cell)]);
  }
  for (int i = 0; i < static_cast<int>(players.size()); ++i) {
    picture.badge(player_row(i), player_col(i), player_level(i));
  }
  return picture.frame();
}

Eigen::VectorXf LevelBasedForaging::global_state() const {
  Eigen::VectorXf state(state_space().size());
  int k = 0, foods = 0;
  for (int r = 0; r < params_.rows; ++r) {
    for (int c = 0; c < params_.cols; ++c) {
      if (field_[cell(r, c)] == 0 || foods == params_.max_num_food) continue;
      state[k++] = static_cast<float>(r), state[k++] = static_cast<float>(c);
      state[k++] = static_cast<float>(field_[cell(r, c)]);
      ++foods;
    }
  }
  for (; foods < params_.max_num_food; ++foods) state[k++] = -1, state[k++] = -1, state[k++] = 0;
  for (std::size_t i = 0; i < levels_.size(); ++i) {
    state[k++] = static_cast<float>(rows_of_players_[i]);
    state[k++] = static_cast<float>(cols_of_players_[i]);
    state[k++] = static_cast<float>(levels_[i]);
  }
  return state;
}

std::vector<double> LevelBasedForaging::state() const {
  std::vector<double> state;
  for (std::size_t i = 0; i < levels_.size(); ++i) {
    state.push_back(rows_of_players_[i]);
    state.push_back(cols_of_players_[i]);
    state.push_back(levels_[i]);
  }
  for (int level : field_) state.push_back(level);
  return state;
}

void LevelBasedForaging::set_state(const std::vector<double>& state) {
  const std::size_t n = levels_.size();
  if (state.size() != 3 * n + field_.size()) {
    throw std::invalid_argument(fmt::format(
        "{}: a state is {} numbers (row, column and level of each player, then the field's food "
        "levels row by row), got {}",
        name(), 3 * n + field_.size(), state.size()));
  }
  for (double v : state) {
    if (!std::isfinite(v) || v < 0 || v > 1e6 || v != static_cast<int>(v)) {
      throw std::invalid_argument(
          fmt::format("{}: state values are whole numbers >= 0, got {}", name(), v));
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const int row = static_cast<int>(state[3 * i]), col = static_cast<int>(state[3 * i + 1]);
    if (row >= params_.rows || col >= params_.cols || state[3 * i + 2] < 1) {
      throw std::invalid_argument(
          fmt::format("{}: player {} at ({}, {}) level {} is not on the field with a level", name(),
                      i, row, col, state[3 * i + 2]));
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    rows_of_players_[i] = static_cast<int>(state[3 * i]);
    cols_of_players_[i] = static_cast<int>(state[3 * i + 1]);
    levels_[i] = static_cast<int>(state[3 * i + 2]);
  }
  food_spawned_ = 0;
  for (std::size_t k = 0; k < field_.size(); ++k) {
    field_[k] = static_cast<int>(state[3 * n + k]);
    food_spawned_ += field_[k];
  }
  index_food();
  observe(observation_buffer());
}

void LevelBasedForaging::save_state(std::ostream& out) const {
  out << "lbf " << current_step_ << ' ' << food_spawned_;
  for (std::size_t i = 0; i < levels_.size(); ++i) {
    out << ' ' << rows_of_players_[i] << ' ' << cols_of_players_[i] << ' ' << levels_[i];
  }
  for (int level : field_) out << ' ' << level;
  out << '\n';
  random_.save(out);
}

void LevelBasedForaging::load_state(std::istream& in) {
  std::string tag;
  in >> tag >> current_step_ >> food_spawned_;
  for (std::size_t i = 0; i < levels_.size(); ++i) {
    in >> rows_of_players_[i] >> cols_of_players_[i] >> levels_[i];
  }
  for (int& level : field_) in >> level;
  if (!in || tag != "lbf") throw std::runtime_error(name() + ": malformed saved state");
  index_food();
  random_.load(in);
}

}  // namespace rl
