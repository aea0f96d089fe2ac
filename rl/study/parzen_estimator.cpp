#include "rl/study/parzen_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace rl::study {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kSqrt2 = 1.41421356237309504880;
constexpr double kSqrt2Pi = 2.50662827463100050242;
constexpr double kLogSqrt2Pi = 0.91893853320467274178;  // log(sqrt(2 pi))
constexpr double kMinSigma = 1e-12;                     // Optuna's EPS, without the magic clip

// Standard normal distribution function.
double ndtr(double z) { return 0.5 * std::erfc(-z / kSqrt2); }

// log ndtr(z), accurate in the far left tail (where ndtr underflows) by the
// asymptotic series of Mills' ratio: ndtr(z) ~ phi(z) / -z * (1 - 1/z^2 + 3/z^4 - ...).
double log_ndtr(double z) {
  if (z > 6.0) return std::log1p(-ndtr(-z));
  if (z > -30.0) return std::log(ndtr(z));
  const double inverse_square = 1.0 / (z * z);
  double sum = 1.0;
  double term = 1.0;
  for (int k = 1; k < 10; ++k) {
    term *= -(2.0 * k - 1.0) * inverse_square;
    sum += term;
  }
  return -0.5 * z * z - kLogSqrt2Pi - std::log(-z) + std::log(sum);
}

// log(exp(a) - exp(b)) for a >= b.
double log_diff(double log_a, double log_b) {
  if (log_b == -kInf) return log_a;
  return log_a + std::log1p(-std::exp(log_b - log_a));
}

// log of the standard normal mass in [a, b], a <= b, computed in the left tail
// (where ndtr keeps its relative precision) as SciPy's truncnorm does; in log
// space only where the mass underflows.
double log_gauss_mass(double a, double b) {
  if (a > 0.0) return log_gauss_mass(-b, -a);
  if (b > 0.0) return std::log1p(-ndtr(a) - ndtr(-b));
  const double mass = ndtr(b) - ndtr(a);
  if (mass > 1e-280) return std::log(mass);
  return log_diff(log_ndtr(b), log_ndtr(a));
}

// Inverse of ndtr: Acklam's rational approximation, then one Halley step on
// erfc, which brings it to about double precision.
double ndtri(double p) {
  if (p <= 0.0) return -kInf;
  if (p >= 1.0) return kInf;
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  constexpr double kLowTail = 0.02425;
  auto tail = [&](double q) {
    return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
           ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  };
  double x;
  if (p < kLowTail) {
    x = tail(std::sqrt(-2.0 * std::log(p)));
  } else if (p > 1.0 - kLowTail) {
    x = -tail(std::sqrt(-2.0 * std::log1p(-p)));
  } else {
    const double q = p - 0.5;
    const double r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  }
  if (std::abs(x) < 37.0) {  // beyond, exp(x^2 / 2) overflows and x is already exact enough
    const double error = ndtr(x) - p;
    const double u = error * kSqrt2Pi * std::exp(0.5 * x * x);
    x -= u / (1.0 + 0.5 * x * u);
  }
  return x;
}

// A standard normal draw restricted to [a, b], by inverting the distribution
// function on the side of zero where its values are precise.
double truncated_standard_normal(double a, double b, Rng& rng) {
  if (a > 0.0) return -truncated_standard_normal(-b, -a, rng);
  const double lower = ndtr(a);
  const double upper = ndtr(b);
  const double u = uniform01(rng);
  // Both bounds deep in the left tail: the masses underflow. Kernels are centred
  // inside their bounds, so this does not arise; a uniform draw keeps it defined.
  if (!(upper > lower)) return a + u * (b - a);
  return std::clamp(ndtri(lower + u * (upper - lower)), a, b);
}

// log(sum of exp(term)) in one pass, rescaling whenever a larger term arrives.
// A term below e^-50 of the largest so far is dropped: with a thousand kernels
// that changes the sum by under 1e-18 of itself, and it spares exp() its slow
// underflow path for the many far kernels.
class LogSumExp {
 public:
  void add(double term) {
    if (term == -kInf) return;
    if (term <= max_) {
      if (term - max_ > -50.0) sum_ += std::exp(term - max_);
    } else {
      sum_ = sum_ * std::exp(max_ - term) + 1.0;
      max_ = term;
    }
  }
  double value() const { return max_ == -kInf ? -kInf : max_ + std::log(sum_); }

 private:
  double max_ = -kInf;
  double sum_ = 0.0;
};

}  // namespace

void ParzenOptions::validate() const {
  if (!(prior_weight >= 0.0) || !std::isfinite(prior_weight)) {
    throw std::invalid_argument("ParzenOptions: prior_weight must be finite and >= 0, got " +
                                std::to_string(prior_weight));
  }
}

int tpe_gamma(int n) { return std::min((n + 9) / 10, 25); }  // ceil(0.1 n) for n >= 0

std::vector<double> tpe_weights(int n) {
  if (n <= 0) return {};
  if (n < 25) return std::vector<double>(static_cast<std::size_t>(n), 1.0);
  // numpy.linspace(1 / n, 1, n - 25), then 25 ones.
  std::vector<double> weights;
  weights.reserve(static_cast<std::size_t>(n));
  const int ramp = n - 25;
  const double first = 1.0 / n;
  for (int i = 0; i < ramp; ++i) {
    weights.push_back(ramp == 1 ? first : first + (1.0 - first) * i / (ramp - 1));
  }
  weights.resize(static_cast<std::size_t>(n), 1.0);
  return weights;
}

ParzenEstimator::ParzenEstimator(const Param& param, const std::vector<double>& observations,
                                 const std::vector<double>& weights, const ParzenOptions& options)
    : type_(param.type), log_(param.log), param_low_(param.low), param_high_(param.high) {
  options.validate();
  if (observations.size() != weights.size()) {
    throw std::invalid_argument("ParzenEstimator: " + std::to_string(observations.size()) +
                                " observations but " + std::to_string(weights.size()) + " weights");
  }
  for (double weight : weights) {
    if (!(weight >= 0.0) || !std::isfinite(weight))
      throw std::invalid_argument("ParzenEstimator: weight " + std::to_string(weight));
  }
  const std::size_t n = observations.size();

  // Kernel weights: the observations', then the prior's, normalised.
  weights_ = weights;
  weights_.push_back(n == 0 ? 1.0 : options.prior_weight);
  const double total = std::accumulate(weights_.begin(), weights_.end(), 0.0);
  if (!(total > 0.0)) throw std::invalid_argument("ParzenEstimator: all weights are zero");
  for (double& weight : weights_) weight /= total;
  std::vector<double> log_weights;
  for (double weight : weights_) log_weights.push_back(std::log(weight));

  if (type_ == ParamType::kCategorical) {
    const std::size_t n_choices = param.choices.size();
    const double fill = n == 0 ? 1.0 : options.prior_weight / static_cast<double>(n + 1);
    choice_prob_.assign(n + 1, std::vector<double>(n_choices, fill));
    for (std::size_t i = 0; i < n; ++i) {
      const auto index = static_cast<std::size_t>(observations[i]);
      if (index >= n_choices)
        throw std::invalid_argument("ParzenEstimator: choice index out of range");
      choice_prob_[i][index] += 1.0;
    }
    log_choice_prob_.resize(n + 1);
    for (std::size_t k = 0; k <= n; ++k) {
      auto& row = choice_prob_[k];
      const double sum = std::accumulate(row.begin(), row.end(), 0.0);
      if (sum > 0.0) {
        for (double& p : row) p /= sum;
      }
      for (double p : row) log_choice_prob_[k].push_back(log_weights[k] + std::log(p));
    }
    return;
  }

  low_ = param.low;
  high_ = param.high;
  if (type_ == ParamType::kInt) {
    step_ = static_cast<double>(param.step);
    low_ -= 0.5 * step_;
    high_ += 0.5 * step_;
  }
  if (log_) {
    low_ = std::log(low_);
    high_ = std::log(high_);
  }
  mus_.reserve(n + 1);
  for (double x : observations) mus_.push_back(log_ ? std::log(x) : x);

  // Each kernel is as wide as the larger gap to its neighbours in sorted order,
  // the bounds counting as neighbours; without consider_endpoints the outermost
  // kernels take the gap to their inner neighbour instead.
  sigmas_.assign(n, 0.0);
  if (n > 0) {
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t i, std::size_t j) { return mus_[i] < mus_[j]; });
    std::vector<double> sorted{low_};
    for (std::size_t i : order) sorted.push_back(mus_[i]);
    sorted.push_back(high_);
    std::vector<double> sorted_sigmas(n);
    for (std::size_t k = 0; k < n; ++k) {
      sorted_sigmas[k] = std::max(sorted[k + 1] - sorted[k], sorted[k + 2] - sorted[k + 1]);
    }
    if (!options.consider_endpoints && n >= 2) {
      sorted_sigmas[0] = sorted[2] - sorted[1];
      sorted_sigmas[n - 1] = sorted[n] - sorted[n - 1];
    }
    const double max_sigma = high_ - low_;
    const double min_sigma =
        options.consider_magic_clip
            ? (high_ - low_) / std::min(100.0, 1.0 + static_cast<double>(n + 1))
            : kMinSigma;
    for (std::size_t k = 0; k < n; ++k) {
      sigmas_[order[k]] = std::clamp(sorted_sigmas[k], min_sigma, max_sigma);
    }
  }
  mus_.push_back(0.5 * (low_ + high_));  // the prior
  sigmas_.push_back(high_ - low_);
  // The constant part of each kernel's log density (or log mass, for an int):
  // its weight, over its mass within the bounds.
  for (std::size_t k = 0; k <= n; ++k) {
    const double log_mass =
        log_gauss_mass((low_ - mus_[k]) / sigmas_[k], (high_ - mus_[k]) / sigmas_[k]);
    log_offset_.push_back(log_weights[k] - log_mass -
                          (type_ == ParamType::kInt ? 0.0 : kLogSqrt2Pi + std::log(sigmas_[k])));
  }
}

std::size_t ParzenEstimator::pick_kernel(Rng& rng) const {
  const double u = uniform01(rng);
  double cumulative = 0.0;
  for (std::size_t k = 0; k + 1 < weights_.size(); ++k) {
    cumulative += weights_[k];
    if (u < cumulative) return k;
  }
  return weights_.size() - 1;
}

double ParzenEstimator::sample(Rng& rng) const {
  const std::size_t k = pick_kernel(rng);
  if (type_ == ParamType::kCategorical) {
    const auto& row = choice_prob_[k];
    const double u = uniform01(rng);
    double cumulative = 0.0;
    for (std::size_t i = 0; i + 1 < row.size(); ++i) {
      cumulative += row[i];
      if (u < cumulative) return static_cast<double>(i);
    }
    return static_cast<double>(row.size() - 1);
  }
  const double mu = mus_[k];
  const double sigma = sigmas_[k];
  double x = mu + sigma * truncated_standard_normal((low_ - mu) / sigma, (high_ - mu) / sigma, rng);
  if (log_) x = std::exp(x);
  if (type_ == ParamType::kInt) {
    x = param_low_ + std::nearbyint((x - param_low_) / step_) * step_;
  }
  return std::clamp(x, param_low_, param_high_);
}

double ParzenEstimator::log_pdf(double x) const {
  LogSumExp total;
  if (type_ == ParamType::kCategorical) {
    const auto index = static_cast<std::size_t>(x);
    if (x < 0.0 || index >= choice_prob_.front().size()) return -kInf;
    for (const auto& row : log_choice_prob_) total.add(row[index]);
    return total.value();
  }
  if (!(x >= param_low_ && x <= param_high_)) return -kInf;
  if (type_ == ParamType::kInt) {
    // The kernel's mass over this value's step, within the truncation.
    double left = x - 0.5 * step_;
    double right = x + 0.5 * step_;
    if (log_) left = std::log(left), right = std::log(right);
    for (std::size_t k = 0; k < mus_.size(); ++k) {
      total.add(log_offset_[k] +
                log_gauss_mass((left - mus_[k]) / sigmas_[k], (right - mus_[k]) / sigmas_[k]));
    }
    return total.value();
  }
  const double t = log_ ? std::log(x) : x;
  for (std::size_t k = 0; k < mus_.size(); ++k) {
    const double z = (t - mus_[k]) / sigmas_[k];
    total.add(log_offset_[k] - 0.5 * z * z);
  }
  return total.value();
}

}  // namespace rl::study
