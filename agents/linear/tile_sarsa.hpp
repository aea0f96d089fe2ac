#pragma once
// Linear Sarsa(lambda) over tile-coded features, with replacing traces (Sutton
// & Barto, 2nd ed., section 12.7): the classic solution of Mountain Car, a
// baseline that trains in a fraction of a second and whose value function can
// be read off a plot.
//
//   Q(s, a) = sum of w[a][f] over the active cells f of s (one per tiling)
//   delta   = r + gamma Q(s', a') - Q(s, a)   (no bootstrap past a termination;
//             a time-limit truncation bootstraps from the last observation)
//   z[a][f] = 1 for the active cells of (s, a), others decay by gamma lambda
//   w      += (alpha / tilings) delta z
//
// With timeout_penalty > 0 a truncation is learned as a failure instead: a
// terminal step costing that much more, which makes the agent prefer reaching
// the goal within the limit to reaching it fast on average.
//
// trace = "dutch" runs true online Sarsa(lambda) instead (van Seijen, Mahmood,
// Pilarski, Machado & Sutton, "True Online Temporal-Difference Learning",
// 2016; Sutton & Barto section 12.8), whose updates match the online
// lambda-return exactly.
//
// Exploration is epsilon-greedy (decayed linearly per episode); with rewards of
// -1 per step and zero initial weights the values start optimistic, so epsilon
// 0 already explores (the book's setting). Ties between equal values are broken
// at random during training; the greedy policy takes the first best action.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "agents/linear/tile_coder.hpp"
#include "rl/env.hpp"
#include "rl/random.hpp"
#include "rl/wrappers.hpp"

namespace rl {

class Config;

struct TileSarsaConfig {
  int tiles = 8;                   ///< cells per dimension in each tiling
  int tilings = 8;                 ///< overlapping tilings
  double alpha = 0.5;              ///< step size, shared among the tilings (alpha / tilings each)
  double lambda = 0.9;             ///< trace decay
  double gamma = 1.0;              ///< discount
  double epsilon = 0.0;            ///< exploration at the first episode...
  double epsilon_end = 0.0;        ///< ...decayed linearly to this...
  int epsilon_decay_episodes = 1;  ///< ...over this many episodes
  std::vector<double> low, high;   ///< the tiled box; empty: the env's observation Box
  /// 0: a time-limit truncation bootstraps (the task goes on, the episode is
  /// cut). > 0: training treats it as failure, a terminal step with this much
  /// extra cost, so the agent trades speed for reaching the goal in time.
  double timeout_penalty = 0.0;
  /// replacing: Sarsa(lambda) with replacing traces; dutch: true online
  /// Sarsa(lambda) (van Seijen et al., 2016), exact online lambda-returns.
  std::string trace = "replacing";

  void validate() const;
  void bind(Config& config, const std::string& prefix = "");
};

class TileSarsa {
 public:
  TileSarsa(TileCoder coder, int num_actions, TileSarsaConfig config, std::uint64_t seed);

  /// Q(s, a) for every action of observation `s`.
  Eigen::VectorXd values(const float* observation) const;
  /// The first action with the highest value.
  int greedy(const float* observation) const;
  /// Plays one episode with learning (reset with `seed` if given).
  EpisodeRecord train_episode(Env<Eigen::VectorXf, int>& env,
                              std::optional<std::uint64_t> seed = std::nullopt);
  double epsilon() const;
  int episodes() const { return episodes_; }
  std::int64_t steps() const { return steps_; }

  const TileCoder& coder() const { return coder_; }
  const TileSarsaConfig& config() const { return config_; }
  const Eigen::VectorXd& weights() const { return weights_; }  ///< [actions x features]
  /// Puts back weights taken from weights() (keeping the best policy seen).
  void set_weights(const Eigen::VectorXd& weights);
  /// Writes the tiling and the weights (text, atomically); load() checks that
  /// the file's tiling matches this agent's and names what differs.
  void save(const std::filesystem::path& path) const;
  void load(const std::filesystem::path& path);

 private:
  double value(const std::int64_t* cells, int action) const;
  int explore(const std::int64_t* cells);

  TileCoder coder_;
  int num_actions_;
  TileSarsaConfig config_;
  Eigen::VectorXd weights_, traces_;
  Rng rng_;
  int episodes_ = 0;
  std::int64_t steps_ = 0;
};

/// The tile coder for `config` on an env with observation Box `box`.
TileCoder make_tile_coder(const TileSarsaConfig& config, const Space& observation_space);

}  // namespace rl
