#pragma once
// Samplers propose the parameters of a study's next trial from the search space
// and the trials so far. They keep no state between calls: everything they know
// comes from the history, and every random draw from the generator passed in,
// so a study replayed with the same seed proposes the same trials.
//
//   TpeSampler sampler;
//   Params params = sampler.sample(space, history, Direction::kMaximize, rng);

#include <optional>
#include <stdexcept>
#include <vector>

#include "rl/random.hpp"
#include "rl/study/parzen_estimator.hpp"
#include "rl/study/search_space.hpp"
#include "rl/study/trial.hpp"

namespace rl::study {

class Sampler {
 public:
  virtual ~Sampler() = default;

  /// A value for every parameter of `space` (Params holds them by name).
  /// `history` is the study's trials, in any state; `direction` says which
  /// values are good. Throws std::invalid_argument for an empty space.
  virtual Params sample(const SearchSpace& space, const std::vector<Trial>& history,
                        Direction direction, Rng& rng) const = 0;

  /// Whether the sampler has nothing left to propose; only a grid runs out.
  virtual bool exhausted(const SearchSpace& /*space*/,
                         const std::vector<Trial>& /*history*/) const {
    return false;
  }
};

/// Independent uniform draws, as Optuna's RandomSampler: floats uniform in
/// [low, high) (in log space if log), ints uniform over the step's values
/// (uniform in log space over [low - 1/2, high + 1/2], rounded, if log), choices
/// uniform.
class RandomSampler : public Sampler {
 public:
  Params sample(const SearchSpace& space, const std::vector<Trial>& history, Direction direction,
                Rng& rng) const override;

  /// One draw for one parameter.
  static nlohmann::json sample_param(const Param& param, Rng& rng);
};

/// The grid sampler ran out of points.
class GridExhausted : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Every combination of the parameters' grid points (Param::grid_points(): a
/// float parameter needs an explicit `grid: [...]`), each proposed once. A point
/// is taken once any trial in the history has its values, whatever that trial's
/// state (a failed point is not retried; re-running it is the caller's choice).
/// Among the points not taken one is picked at random, as Optuna does, so a study
/// stopped early has spread over the grid rather than swept one corner.
/// sample() throws GridExhausted once every point is taken.
class GridSampler : public Sampler {
 public:
  /// Grids beyond this many points are refused (a typo like an int range of
  /// step 1 over a million values).
  static constexpr std::size_t kMaxPoints = 10'000'000;

  Params sample(const SearchSpace& space, const std::vector<Trial>& history, Direction direction,
                Rng& rng) const override;
  bool exhausted(const SearchSpace& space, const std::vector<Trial>& history) const override;

  /// Every point, the last parameter varying fastest. Throws
  /// std::invalid_argument for a float parameter without a grid or a grid over
  /// kMaxPoints.
  static std::vector<Params> grid(const SearchSpace& space);
  /// The points no trial of `history` has taken, in grid() order.
  static std::vector<Params> untaken(const SearchSpace& space, const std::vector<Trial>& history);
};

/// Optuna's TPESampler defaults (Optuna 3.x/4.x), univariate.
struct TpeOptions {
  /// Trials (COMPLETE or PRUNED) sampled at random before the model is used.
  int n_startup_trials = 10;
  /// Candidates drawn from the good trials' estimator; the one with the highest
  /// l(x) / g(x) wins.
  int n_ei_candidates = 24;
  ParzenOptions parzen;
  /// Which way the intermediate values that rank PRUNED trials are better, if
  /// not the study's: a study that minimises steps to solve can prune on
  /// greedy-check returns, which are better higher.
  std::optional<Direction> intermediate_direction;

  /// Throws std::invalid_argument naming the bad value.
  void validate() const;
};

/// The tree-structured Parzen estimator (Bergstra et al., "Algorithms for
/// Hyper-Parameter Optimization", NeurIPS 2011) as Optuna's TPESampler does it
/// with its defaults, each parameter on its own (multivariate=False):
///  - the first n_startup_trials trials are RandomSampler's;
///  - then the n finished trials are split: the best tpe_gamma(n) form the good
///    group, the rest the bad one. COMPLETE trials rank by value. PRUNED trials
///    (Optuna's rule) rank after every complete one, among themselves by the
///    furthest step reached, then by their value at that step (a NaN value
///    last, no intermediate value at all after those), so they fill the good
///    group only when fewer than tpe_gamma(n) trials completed. RUNNING and FAIL
///    trials, and COMPLETE ones without a finite value, are left out;
///  - each group, in trial order, gets a ParzenEstimator with tpe_weights();
///    n_ei_candidates draws from the good one are scored by log l(x) - log g(x),
///    and the first best is proposed.
/// A trial whose value for a parameter is missing or outside the space does not
/// count for that parameter's estimators.
class TpeSampler : public Sampler {
 public:
  explicit TpeSampler(TpeOptions options = {});

  Params sample(const SearchSpace& space, const std::vector<Trial>& history, Direction direction,
                Rng& rng) const override;

  /// The good and bad groups of `history` for a study going in `direction`
  /// (pruned trials ranked by `intermediate_direction`, if given), each in trial
  /// order (the rule above; exposed for tests and reports).
  static std::pair<std::vector<const Trial*>, std::vector<const Trial*>> split(
      const std::vector<Trial>& history, Direction direction,
      std::optional<Direction> intermediate_direction = std::nullopt);

  const TpeOptions& options() const { return options_; }

 private:
  TpeOptions options_;
};

}  // namespace rl::study
