#include "envs/toy_text/frozen_lake.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <istream>
#include <ostream>
#include <stdexcept>

namespace rl {
namespace {

int move(int row, int col, int action, int rows, int cols) {
  switch (action) {
    case FrozenLake::kLeft:
      col = std::max(col - 1, 0);
      break;
    case FrozenLake::kDown:
      row = std::min(row + 1, rows - 1);
      break;
    case FrozenLake::kRight:
      col = std::min(col + 1, cols - 1);
      break;
    case FrozenLake::kUp:
      row = std::max(row - 1, 0);
      break;
  }
  return row * cols + col;
}

TabularModel build_model(const FrozenLakeParams& params) {
  const auto& desc = params.desc;
  const int rows = static_cast<int>(desc.size());
  const int cols = static_cast<int>(desc.front().size());
  TabularModel model;
  model.num_states = rows * cols;
  model.num_actions = FrozenLake::kNumActions;
  model.transitions.assign(model.num_states, std::vector<std::vector<Outcome>>(4));
  model.initial_distribution.assign(model.num_states, 0.0);

  auto outcome = [&](int row, int col, int direction, double probability) {
    const int next = move(row, col, direction, rows, cols);
    const char letter = desc[next / cols][next % cols];
    const double reward = letter == 'G'   ? params.reward_schedule[0]
                          : letter == 'H' ? params.reward_schedule[1]
                                          : params.reward_schedule[2];
    return Outcome{probability, next, reward, letter == 'G' || letter == 'H'};
  };

  int starts = 0;
  for (int row = 0; row < rows; ++row) {
    for (int col = 0; col < cols; ++col) {
      const int s = row * cols + col;
      const char letter = desc[row][col];
      if (letter == 'S') model.initial_distribution[s] = 1.0, ++starts;
      for (int a = 0; a < 4; ++a) {
        auto& outcomes = model.transitions[s][a];
        if (letter == 'G' || letter == 'H') {
          outcomes.push_back({1.0, s, 0.0, true});
        } else if (params.is_slippery) {
          // At the default 1/3, (1 - 1/3) / 2 rounds to 0.33333333333333337; use 1/3
          // itself so the table equals Gymnasium's to the last bit.
          const double sideways =
              params.success_rate == 1.0 / 3.0 ? 1.0 / 3.0 : (1.0 - params.success_rate) / 2.0;
          // Gymnasium's order: (a - 1) % 4, a, (a + 1) % 4.
          outcomes.push_back(outcome(row, col, (a + 3) % 4, sideways));
          outcomes.push_back(outcome(row, col, a, params.success_rate));
          outcomes.push_back(outcome(row, col, (a + 1) % 4, sideways));
        } else {
          outcomes.push_back(outcome(row, col, a, 1.0));
        }
      }
    }
  }
  for (double& p : model.initial_distribution) p /= starts;
  return model;
}

// Gymnasium's categorical_sample, np.argmax(np.cumsum(p) > np_random.random()):
// one draw even for a single outcome, and the first index whose cumulative
// probability exceeds it; 0 if none does (argmax of all False), which only a
// sum rounded below 1 allows.
template <class ProbabilityOf>
int categorical(numpy::Generator& rng, int count, ProbabilityOf probability_of) {
  const double u = rng.random();
  double cumulative = 0.0;
  for (int i = 0; i < count; ++i) {
    cumulative += probability_of(i);
    if (cumulative > u) return i;
  }
  return 0;
}

}  // namespace

void FrozenLakeParams::validate() const {
  if (desc.empty() || desc.front().empty()) {
    throw std::invalid_argument("FrozenLake: desc (the map) is empty");
  }
  int starts = 0;
  for (std::size_t r = 0; r < desc.size(); ++r) {
    if (desc[r].size() != desc.front().size()) {
      throw std::invalid_argument(fmt::format(
          "FrozenLake: desc row {} ('{}') has {} tiles, row 0 has {}: the map must be rectangular",
          r, desc[r], desc[r].size(), desc.front().size()));
    }
    for (char c : desc[r]) {
      if (c != 'S' && c != 'F' && c != 'H' && c != 'G') {
        throw std::invalid_argument(
            fmt::format("FrozenLake: desc row {} ('{}') has tile '{}'; tiles are S, F, H and G", r,
                        desc[r], c));
      }
      starts += c == 'S';
    }
  }
  if (starts == 0) throw std::invalid_argument("FrozenLake: desc has no start tile S");
  if (!(success_rate >= 0.0 && success_rate <= 1.0)) {
    throw std::invalid_argument(
        fmt::format("FrozenLake: success_rate must be in [0, 1], got {}", success_rate));
  }
  for (double r : reward_schedule) {
    if (!std::isfinite(r))
      throw std::invalid_argument("FrozenLake: reward_schedule must be finite");
  }
}

const std::vector<std::string>& FrozenLake::map_4x4() {
  static const std::vector<std::string> map{"SFFF", "FHFH", "FFFH", "HFFG"};
  return map;
}

const std::vector<std::string>& FrozenLake::map_8x8() {
  static const std::vector<std::string> map{"SFFFFFFF", "FFFFFFFF", "FFFHFFFF", "FFFFFHFF",
                                            "FFFHFFFF", "FHHFFFHF", "FHFFHFHF", "FFFHFFFG"};
  return map;
}

FrozenLake::FrozenLake(FrozenLakeParams params)
    : DiscreteEnv("FrozenLake",
                  Discrete((params.validate(),
                            static_cast<int>(params.desc.size() * params.desc.front().size()))),
                  Discrete(kNumActions)),
      params_(std::move(params)),
      model_(build_model(params_)) {}

void FrozenLake::do_reset(std::optional<std::uint64_t> seed, int& out) {
  const auto& initial = model_.initial_distribution;
  position_ = categorical(rng_.reset(seed), model_.num_states, [&](int s) { return initial[s]; });
  out = position_;
}

StepStatus FrozenLake::do_step(const int& action, int& out) {
  const auto& outcomes = model_.outcomes(position_, action);
  const int count = static_cast<int>(outcomes.size());
  const Outcome& chosen =
      outcomes[categorical(*rng_, count, [&](int i) { return outcomes[i].probability; })];
  out = position_ = chosen.next_state;
  return {chosen.reward, chosen.terminated, false};
}

void FrozenLake::save_state(std::ostream& out) const {
  out << "frozen_lake " << position_ << ' ';
  rng_.save(out);
  out << '\n';
}

void FrozenLake::load_state(std::istream& in) {
  std::string tag;
  in >> tag >> position_;
  rng_.load(in);
  if (tag != "frozen_lake" || position_ < 0 || position_ >= model_.num_states) {
    in.setstate(std::ios::failbit);
  }
}

void FrozenLake::set_state(const std::vector<double>& state) {
  if (state.size() != 1 || state[0] != std::floor(state[0]) || state[0] < 0 ||
      state[0] >= model_.num_states) {
    throw std::invalid_argument(
        fmt::format("FrozenLake: state must be one position in [0, {}), got {} values",
                    model_.num_states, state.size()));
  }
  position_ = static_cast<int>(state[0]);
}

bool has_path_to_goal(const std::vector<std::string>& desc) {
  const int size_r = static_cast<int>(desc.size());
  const int size_c = size_r == 0 ? 0 : static_cast<int>(desc.front().size());
  if (size_r == 0 || size_c == 0) return false;
  std::vector<char> seen(static_cast<std::size_t>(size_r * size_c), 0);
  std::vector<std::pair<int, int>> frontier{{0, 0}};
  seen[0] = 1;
  while (!frontier.empty()) {
    auto [r, c] = frontier.back();
    frontier.pop_back();
    if (desc[r][c] == 'G') return true;
    const int dr[] = {1, 0, -1, 0};
    const int dc[] = {0, 1, 0, -1};
    for (int k = 0; k < 4; ++k) {
      const int nr = r + dr[k], nc = c + dc[k];
      if (nr < 0 || nr >= size_r || nc < 0 || nc >= size_c) continue;
      char& visited = seen[static_cast<std::size_t>(nr * size_c + nc)];
      if (visited || desc[nr][nc] == 'H') continue;
      visited = 1;
      frontier.emplace_back(nr, nc);
    }
  }
  return false;
}

std::vector<std::string> generate_random_map(int size, double p, numpy::Generator& rng) {
  if (size < 2 || size > kMaxRandomMapSize) {
    throw std::invalid_argument(
        fmt::format("generate_random_map: size must be 2 to {}, got {}", kMaxRandomMapSize, size));
  }
  if (!(p > 0.0 && p <= 1.0)) {
    throw std::invalid_argument(fmt::format("generate_random_map: p must be in (0, 1], got {}", p));
  }
  std::vector<std::string> board(static_cast<std::size_t>(size),
                                 std::string(static_cast<std::size_t>(size), 'F'));
  const double frozen_below = p / (p + (1 - p));  // cumsum([p, 1 - p]) / its last
  const std::int64_t tiles = static_cast<std::int64_t>(size) * size;
  std::int64_t drawn = 0;
  do {
    if (drawn + tiles > std::max(kMaxRandomMapTiles, tiles)) {
      throw std::invalid_argument(fmt::format(
          "generate_random_map: {} maps of size {} with p = {} had no path from S to G; raise p",
          drawn / tiles, size, p));
    }
    drawn += tiles;
    // np_random.choice(["F", "H"], (size, size), p=[p, 1 - p]): one uniform a
    // tile, row by row, frozen below the first entry of the normalised cdf
    // (searchsorted side="right"), computed once as numpy computes it.
    for (auto& row : board) {
      for (char& tile : row) tile = rng.random() < frozen_below ? 'F' : 'H';
    }
    board.front().front() = 'S';
    board.back().back() = 'G';
  } while (!has_path_to_goal(board));
  return board;
}

}  // namespace rl
