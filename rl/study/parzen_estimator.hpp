#pragma once
// The one-dimensional Parzen estimator of the tree-structured Parzen estimator
// (Bergstra et al., "Algorithms for Hyper-Parameter Optimization", NeurIPS 2011),
// with the rules of Optuna's optuna/samplers/_tpe/parzen_estimator.py: one
// truncated-normal kernel per observation plus a prior kernel over the whole
// range, kernel widths from the gaps to the neighbouring observations, clipped
// below by the "magic clip". Log-scaled parameters live in log space; integer
// parameters are a truncated normal over bounds widened by half a step, whose
// mass is taken per step (a discretised truncated normal); a categorical
// parameter is a weighted count of the observed choices plus a uniform prior.

#include <vector>

#include "rl/random.hpp"
#include "rl/study/search_space.hpp"

namespace rl::study {

/// Optuna's _ParzenEstimatorParameters, with its TPESampler defaults.
struct ParzenOptions {
  /// Weight of the prior kernel against an observation's weight (up to 1); >= 0.
  double prior_weight = 1.0;
  /// Kernel widths at least (range) / min(100, 1 + number of kernels).
  bool consider_magic_clip = true;
  /// Let the lowest and highest observations' kernels reach to the bounds
  /// (Optuna's default: no, their width is the gap to their inner neighbour).
  bool consider_endpoints = false;

  /// Throws std::invalid_argument for a negative prior weight.
  void validate() const;
};

/// Optuna's default_gamma: how many of n trials form the good group,
/// min(ceil(0.1 n), 25).
int tpe_gamma(int n);

/// Optuna's default_weights: the weight of each of n observations, oldest first:
/// all 1 below 25, else a ramp linspace(1/n, 1, n - 25) followed by 25 ones.
std::vector<double> tpe_weights(int n);

/// A mixture of kernels over one parameter. Values in and out are in the
/// parameter's internal form: the number itself for float and int parameters
/// (not its logarithm), the choice's index for a categorical one.
class ParzenEstimator {
 public:
  /// `observations` are values the parameter contains; `weights` one per
  /// observation (tpe_weights()). Throws std::invalid_argument if the sizes
  /// differ or a weight is negative or not finite.
  ParzenEstimator(const Param& param, const std::vector<double>& observations,
                  const std::vector<double>& weights, const ParzenOptions& options = {});

  /// One draw from the mixture: a kernel by weight, then a value from it (an int
  /// rounded onto the step, within the bounds).
  double sample(Rng& rng) const;
  /// Log density at `x`; for int and categorical parameters the log probability
  /// of the value; for a log-scaled float the density of log(x), as in Optuna
  /// (the two estimators TPE compares share the missing 1/x). -infinity outside
  /// the range.
  double log_pdf(double x) const;

  /// The kernels, the prior last (not for categorical parameters: mus() and
  /// sigmas() are empty there). Centres and widths are in log space for a
  /// log-scaled parameter.
  const std::vector<double>& weights() const { return weights_; }
  const std::vector<double>& mus() const { return mus_; }
  const std::vector<double>& sigmas() const { return sigmas_; }

 private:
  std::size_t pick_kernel(Rng& rng) const;

  ParamType type_;
  bool log_ = false;
  double param_low_ = 0.0;   ///< the parameter's own bounds
  double param_high_ = 0.0;  ///<
  double step_ = 0.0;        ///< int parameters; 0 for floats
  double low_ = 0.0;         ///< the kernels' truncation, widened by step/2 and logged
  double high_ = 0.0;        ///<
  std::vector<double> weights_;
  std::vector<double> mus_;
  std::vector<double> sigmas_;
  /// Per kernel: log weight - log mass within [low_, high_] (- log(sqrt(2 pi) sigma)
  /// for a float).
  std::vector<double> log_offset_;
  std::vector<std::vector<double>> choice_prob_;      ///< categorical: per kernel, per choice
  std::vector<std::vector<double>> log_choice_prob_;  ///< log weight + log choice_prob_
};

}  // namespace rl::study
