#include "rl/study/pruner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "rl/stats.hpp"

namespace rl::study {
namespace {

constexpr std::int64_t kMaxStep = std::numeric_limits<std::int64_t>::max();

// Optuna's _is_first_in_interval_step: whether no earlier report of the trial
// already took the check that falls on or before `step`.
bool first_report_in_interval(const Trial& trial, std::int64_t step, std::int64_t warmup,
                              std::int64_t interval) {
  const std::int64_t check_step = (step - warmup) / interval * interval + warmup;
  std::int64_t previous = -1;
  for (const auto& [s, value] : trial.intermediate_values) {
    if (s != step) previous = std::max(previous, s);
  }
  return previous < check_step;
}

}  // namespace

void PercentilePrunerOptions::validate() const {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("PercentilePrunerOptions: " + what);
  };
  if (n_startup_trials < 0)
    fail("n_startup_trials must be >= 0, got " + std::to_string(n_startup_trials));
  if (n_warmup_steps < 0)
    fail("n_warmup_steps must be >= 0, got " + std::to_string(n_warmup_steps));
  if (interval_steps < 1)
    fail("interval_steps must be >= 1, got " + std::to_string(interval_steps));
  if (n_min_trials < 1) fail("n_min_trials must be >= 1, got " + std::to_string(n_min_trials));
}

PercentilePruner::PercentilePruner(double percentile, PercentilePrunerOptions options)
    : percentile_(percentile), options_(options) {
  if (!(percentile >= 0.0 && percentile <= 100.0)) {
    throw std::invalid_argument("PercentilePruner: percentile must be in [0, 100], got " +
                                std::to_string(percentile));
  }
  options_.validate();
}

bool PercentilePruner::should_prune(const Trial& trial, const std::vector<Trial>& history,
                                    Direction direction) {
  std::vector<const Trial*> complete;
  for (const auto& other : history) {
    if (other.state == TrialState::kComplete && other.number != trial.number) {
      complete.push_back(&other);
    }
  }
  if (complete.empty() || complete.size() < static_cast<std::size_t>(options_.n_startup_trials)) {
    return false;
  }
  const auto step = trial.last_step();
  if (!step || *step < options_.n_warmup_steps) return false;
  if (!first_report_in_interval(trial, *step, options_.n_warmup_steps, options_.interval_steps)) {
    return false;
  }

  const bool maximize = direction == Direction::kMaximize;
  double best = std::numeric_limits<double>::quiet_NaN();
  for (const auto& [s, value] : trial.intermediate_values) {
    if (!std::isnan(value) && (std::isnan(best) || is_better(value, best, direction))) best = value;
  }
  if (std::isnan(best)) return true;

  std::size_t reported = 0;
  std::vector<double> values;
  for (const Trial* other : complete) {
    const auto found = other->intermediate_values.find(*step);
    if (found == other->intermediate_values.end()) continue;
    ++reported;
    if (!std::isnan(found->second)) values.push_back(found->second);
  }
  if (reported < static_cast<std::size_t>(options_.n_min_trials) || values.empty()) return false;
  const double threshold = rl::percentile(values, maximize ? 100.0 - percentile_ : percentile_);
  return maximize ? best < threshold : best > threshold;
}

void SuccessiveHalvingOptions::validate() const {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("SuccessiveHalvingOptions: " + what);
  };
  if (min_resource && *min_resource < 1) {
    fail("min_resource must be >= 1 or auto, got " + std::to_string(*min_resource));
  }
  if (reduction_factor < 2)
    fail("reduction_factor must be >= 2, got " + std::to_string(reduction_factor));
  if (min_early_stopping_rate < 0) {
    fail("min_early_stopping_rate must be >= 0, got " + std::to_string(min_early_stopping_rate));
  }
  if (bootstrap_count < 0)
    fail("bootstrap_count must be >= 0, got " + std::to_string(bootstrap_count));
  if (bootstrap_count > 0 && !min_resource)
    fail("bootstrap_count > 0 needs an explicit min_resource");
}

SuccessiveHalvingPruner::SuccessiveHalvingPruner(SuccessiveHalvingOptions options)
    : options_(options), min_resource_(options.min_resource) {
  options_.validate();
}

std::int64_t SuccessiveHalvingPruner::rung_step(int rung) const {
  if (!min_resource_) throw std::logic_error("SuccessiveHalvingPruner: min_resource not known yet");
  std::int64_t step = *min_resource_;
  for (int i = 0; i < options_.min_early_stopping_rate + rung; ++i) {
    if (step > kMaxStep / options_.reduction_factor) return kMaxStep;
    step *= options_.reduction_factor;
  }
  return step;
}

std::optional<double> SuccessiveHalvingPruner::rung_value(const Trial& trial, int rung) const {
  const auto found = trial.intermediate_values.lower_bound(rung_step(rung));
  if (found == trial.intermediate_values.end() || std::isnan(found->second)) return std::nullopt;
  return found->second;
}

bool SuccessiveHalvingPruner::should_prune(const Trial& trial, const std::vector<Trial>& history,
                                           Direction direction) {
  const auto step = trial.last_step();
  if (!step) return false;
  if (!min_resource_) {
    std::optional<std::int64_t> last;
    for (const auto& other : history) {
      const auto other_last = other.last_step();
      if (other.state == TrialState::kComplete && other_last)
        last = std::max(last.value_or(*other_last), *other_last);
    }
    if (!last) return false;
    min_resource_ = std::max<std::int64_t>(*last / 100, 1);
  }
  const double value = trial.intermediate_values.rbegin()->second;

  // The rungs this trial passed with its earlier reports.
  int rung = 0;
  if (trial.intermediate_values.size() > 1) {
    const std::int64_t previous = std::prev(trial.intermediate_values.end(), 2)->first;
    while (rung_step(rung) <= previous && rung_step(rung) < kMaxStep) ++rung;
  }
  for (;; ++rung) {
    if (*step < rung_step(rung) || rung_step(rung) == kMaxStep) return false;
    if (std::isnan(value)) return true;
    std::vector<double> competing{value};
    for (const auto& other : history) {
      if (other.number == trial.number) continue;
      if (const auto other_value = rung_value(other, rung)) competing.push_back(*other_value);
    }
    if (competing.size() <= static_cast<std::size_t>(options_.bootstrap_count)) return true;
    // The best floor(count / rf) go on; while fewer than rf trials reached the
    // rung, only the best (Optuna's rule, as trials cannot wait to be promoted).
    const std::size_t keep = std::max<std::size_t>(
        competing.size() / static_cast<std::size_t>(options_.reduction_factor), 1);
    std::sort(competing.begin(), competing.end());
    const bool promoted = direction == Direction::kMaximize
                              ? value >= competing[competing.size() - keep]
                              : value <= competing[keep - 1];
    if (!promoted) return true;
  }
}

}  // namespace rl::study
