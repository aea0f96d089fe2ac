#include "agents/linear/tile_sarsa.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "rl/config.hpp"
#include "rl/files.hpp"
#include "rl/serialize.hpp"

namespace rl {

void TileSarsaConfig::validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("tile_sarsa: " + what); };
  if (tiles < 1 || tilings < 1) fail("tiles and tilings must be at least 1");
  if (!(alpha > 0)) fail(fmt::format("alpha must be > 0, got {}", alpha));
  if (!(lambda >= 0 && lambda <= 1)) fail(fmt::format("lambda must be in [0, 1], got {}", lambda));
  if (!(gamma >= 0 && gamma <= 1)) fail(fmt::format("gamma must be in [0, 1], got {}", gamma));
  if (!(epsilon >= 0 && epsilon <= 1) || !(epsilon_end >= 0 && epsilon_end <= 1)) {
    fail("epsilon and epsilon_end must be in [0, 1]");
  }
  if (epsilon_decay_episodes < 1) fail("epsilon_decay_episodes must be at least 1");
  if (low.size() != high.size()) fail("low and high need the same number of values");
  if (!(timeout_penalty >= 0)) fail("timeout_penalty must be >= 0");
  if (trace != "replacing" && trace != "dutch") fail("trace must be replacing or dutch");
}

void TileSarsaConfig::bind(Config& config, const std::string& p) {
  config.bind(p + "tiles", &tiles, "cells per dimension in each tiling");
  config.bind(p + "tilings", &tilings, "overlapping tilings");
  config.bind(p + "alpha", &alpha, "step size, shared among the tilings");
  config.bind(p + "lambda", &lambda, "trace decay");
  config.bind(p + "gamma", &gamma, "discount factor");
  config.bind(p + "epsilon", &epsilon, "exploration at the first episode");
  config.bind(p + "epsilon_end", &epsilon_end, "exploration after the decay");
  config.bind(p + "epsilon_decay_episodes", &epsilon_decay_episodes,
              "episodes of linear epsilon decay");
  config.bind_choice(p + "trace", &trace, {"replacing", "dutch"},
                     "eligibility traces: replacing (Sarsa(lambda)) or dutch (true online)");
  config.bind(p + "timeout_penalty", &timeout_penalty,
              "training cost of a time-limit truncation, learned as a failure (0: bootstrap)");
  config.bind(p + "low", &low, "lower corner of the tiled box (empty: the observation Box's)");
  config.bind(p + "high", &high, "upper corner of the tiled box (empty: the observation Box's)");
}

TileCoder make_tile_coder(const TileSarsaConfig& config, const Space& observation_space) {
  const auto* box = std::get_if<Box>(&observation_space);
  if (!box) throw std::invalid_argument("tile_sarsa: observations must be a Box");
  Eigen::VectorXd low = box->low.cast<double>(), high = box->high.cast<double>();
  if (!config.low.empty()) {
    if (static_cast<int>(config.low.size()) != box->size()) {
      throw std::invalid_argument(fmt::format(
          "tile_sarsa: low/high have {} values, observations {}", config.low.size(), box->size()));
    }
    low = Eigen::Map<const Eigen::VectorXd>(config.low.data(), box->size());
    high = Eigen::Map<const Eigen::VectorXd>(config.high.data(), box->size());
  }
  return TileCoder(low, high, config.tiles, config.tilings);
}

TileSarsa::TileSarsa(TileCoder coder, int num_actions, TileSarsaConfig config, std::uint64_t seed)
    : coder_(std::move(coder)),
      num_actions_(num_actions),
      config_((config.validate(), std::move(config))),
      weights_(Eigen::VectorXd::Zero(num_actions * coder_.features())),
      traces_(Eigen::VectorXd::Zero(weights_.size())),
      rng_(derive_seed(seed, "tile_sarsa")) {
  if (num_actions < 1) throw std::invalid_argument("tile_sarsa: needs at least one action");
}

double TileSarsa::value(const std::int64_t* cells, int action) const {
  const double* w = weights_.data() + action * coder_.features();
  double sum = 0;
  for (int k = 0; k < coder_.tilings(); ++k) sum += w[cells[k]];
  return sum;
}

Eigen::VectorXd TileSarsa::values(const float* observation) const {
  std::vector<std::int64_t> cells(static_cast<std::size_t>(coder_.tilings()));
  coder_.active(observation, cells.data());
  Eigen::VectorXd q(num_actions_);
  for (int a = 0; a < num_actions_; ++a) q[a] = value(cells.data(), a);
  return q;
}

int TileSarsa::greedy(const float* observation) const {
  Eigen::Index best = 0;
  values(observation).maxCoeff(&best);
  return static_cast<int>(best);
}

double TileSarsa::epsilon() const {
  const double progress =
      std::min(1.0, static_cast<double>(episodes_) / config_.epsilon_decay_episodes);
  return config_.epsilon + (config_.epsilon_end - config_.epsilon) * progress;
}

int TileSarsa::explore(const std::int64_t* cells) {
  if (uniform01(rng_) < epsilon()) return uniform_int(rng_, num_actions_);
  double best = -std::numeric_limits<double>::infinity();
  int chosen = 0, ties = 0;
  for (int a = 0; a < num_actions_; ++a) {
    const double q = value(cells, a);
    if (q > best) {
      best = q, chosen = a, ties = 1;
    } else if (q == best && uniform_int(rng_, ++ties) == 0) {
      chosen = a;  // each of the tied actions kept with probability 1 / ties
    }
  }
  return chosen;
}

EpisodeRecord TileSarsa::train_episode(Env<Eigen::VectorXf, int>& env,
                                       std::optional<std::uint64_t> seed) {
  const int tilings = coder_.tilings();
  const auto features = coder_.features();
  const double step_size = config_.alpha / tilings;
  std::vector<std::int64_t> cells(static_cast<std::size_t>(tilings)), next(cells.size());
  Eigen::VectorXf observation = env.reset(seed);
  coder_.active(observation.data(), cells.data());
  int action = explore(cells.data());
  traces_.setZero();
  const bool dutch = config_.trace == "dutch";
  const double decay = config_.gamma * config_.lambda;
  double previous_next_value = 0;  // true online Sarsa's Q_old
  EpisodeRecord record;
  while (true) {
    const StepStatus status = env.step(action, observation);
    ++steps_;
    record.episode_return += status.reward;
    ++record.length;
    const double q = value(cells.data(), action);
    double reward = status.reward, next_value = 0;
    int next_action = 0;
    const bool failed = status.truncated && !status.terminated && config_.timeout_penalty > 0;
    if (failed) reward -= config_.timeout_penalty;
    if (!status.terminated && !failed) {
      coder_.active(observation.data(), next.data());
      next_action = explore(next.data());
      next_value = value(next.data(), next_action);
    }
    const double delta = reward + config_.gamma * next_value - q;
    double* z = traces_.data() + action * features;
    if (dutch) {
      // z = gamma lambda z + (1 - alpha gamma lambda z.x) x, then
      // w += alpha (delta + Q - Q_old) z - alpha (Q - Q_old) x.
      double zx = 0;
      for (int k = 0; k < tilings; ++k) zx += z[cells[static_cast<std::size_t>(k)]];
      traces_ *= decay;
      for (int k = 0; k < tilings; ++k) {
        z[cells[static_cast<std::size_t>(k)]] += 1 - step_size * decay * zx;
      }
      weights_ += (step_size * (delta + q - previous_next_value)) * traces_;
      double* w = weights_.data() + action * features;
      for (int k = 0; k < tilings; ++k) {
        w[cells[static_cast<std::size_t>(k)]] -= step_size * (q - previous_next_value);
      }
      previous_next_value = next_value;
    } else {
      // Replacing traces: the active cells' traces become 1, the other
      // actions' traces of those cells 0.
      for (int a = 0; a < num_actions_; ++a) {
        double* za = traces_.data() + a * features;
        for (int k = 0; k < tilings; ++k) za[cells[static_cast<std::size_t>(k)]] = a == action;
      }
      weights_ += (step_size * delta) * traces_;
      traces_ *= decay;
    }
    if (status.done()) {
      record.terminated = status.terminated;
      break;
    }
    cells.swap(next);
    action = next_action;
  }
  ++episodes_;
  return record;
}

void TileSarsa::set_weights(const Eigen::VectorXd& weights) {
  if (weights.size() != weights_.size()) {
    throw std::invalid_argument(fmt::format("tile_sarsa: {} weights given, the agent has {}",
                                            weights.size(), weights_.size()));
  }
  weights_ = weights;
}

void TileSarsa::save(const std::filesystem::path& path) const {
  std::ostringstream out;
  out << "tile_sarsa 1\n"
      << coder_.dimensions() << ' ' << coder_.tiles() << ' ' << coder_.tilings() << ' '
      << num_actions_ << '\n';
  for (Eigen::Index i = 0; i < weights_.size(); ++i) write_exact(out, weights_[i]);
  out << '\n';
  write_file_atomically(path, out.str());
}

void TileSarsa::load(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open", path.string()));
  std::string tag;
  int version = 0, dimensions = 0, tiles = 0, tilings = 0, actions = 0;
  in >> tag >> version >> dimensions >> tiles >> tilings >> actions;
  if (!in || tag != "tile_sarsa" || version != 1) {
    throw std::runtime_error(fmt::format("{}: not a tile_sarsa weights file", path.string()));
  }
  if (dimensions != coder_.dimensions() || tiles != coder_.tiles() || tilings != coder_.tilings() ||
      actions != num_actions_) {
    throw std::runtime_error(fmt::format(
        "{}: tiling {} dims x {} tiles x {} tilings, {} actions; this agent has {} x {} x {}, {}",
        path.string(), dimensions, tiles, tilings, actions, coder_.dimensions(), coder_.tiles(),
        coder_.tilings(), num_actions_));
  }
  Eigen::VectorXd loaded(weights_.size());
  for (Eigen::Index i = 0; i < loaded.size(); ++i) loaded[i] = read_exact(in);
  if (!in) throw std::runtime_error(fmt::format("{}: truncated weights", path.string()));
  weights_ = loaded;
}

}  // namespace rl
