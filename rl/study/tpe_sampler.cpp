#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <tuple>

#include "rl/study/sampler.hpp"

namespace rl::study {
namespace {

// A value's internal form for the estimators (the choice's index for a
// categorical parameter), if the parameter contains it.
std::optional<double> internal_value(const Param& param, const Params& params,
                                     const std::string& name) {
  const auto found = params.find(name);
  if (found == params.end() || !param.contains(found->second)) return std::nullopt;
  if (param.type == ParamType::kCategorical) return param.choice_index(found->second);
  return found->second.get<double>();
}

nlohmann::json external_value(const Param& param, double x) {
  switch (param.type) {
    case ParamType::kCategorical:
      return param.choices[static_cast<std::size_t>(x)];
    case ParamType::kInt:
      return static_cast<std::int64_t>(std::llround(x));
    case ParamType::kFloat:
      break;
  }
  return x;
}

// Optuna's _get_pruned_trial_score: further steps first, then better values.
std::tuple<double, double> pruned_rank(const Trial& trial, Direction direction) {
  const auto step = trial.last_step();
  if (!step) return {1.0, 0.0};
  const double value = trial.intermediate_values.rbegin()->second;
  if (std::isnan(value))
    return {-static_cast<double>(*step), std::numeric_limits<double>::infinity()};
  return {-static_cast<double>(*step), direction == Direction::kMinimize ? value : -value};
}

}  // namespace

void TpeOptions::validate() const {
  if (n_startup_trials < 0) {
    throw std::invalid_argument("TpeOptions: n_startup_trials must be >= 0, got " +
                                std::to_string(n_startup_trials));
  }
  if (n_ei_candidates < 1) {
    throw std::invalid_argument("TpeOptions: n_ei_candidates must be >= 1, got " +
                                std::to_string(n_ei_candidates));
  }
  parzen.validate();
}

TpeSampler::TpeSampler(TpeOptions options) : options_(options) { options_.validate(); }

std::pair<std::vector<const Trial*>, std::vector<const Trial*>> TpeSampler::split(
    const std::vector<Trial>& history, Direction direction,
    std::optional<Direction> intermediate_direction) {
  std::vector<const Trial*> complete;
  std::vector<const Trial*> pruned;
  for (const auto& trial : history) {
    if (trial.state == TrialState::kComplete && trial.value && std::isfinite(*trial.value)) {
      complete.push_back(&trial);
    } else if (trial.state == TrialState::kPruned) {
      pruned.push_back(&trial);
    }
  }
  const int n = static_cast<int>(complete.size() + pruned.size());
  auto n_below = static_cast<std::size_t>(tpe_gamma(n));

  std::stable_sort(complete.begin(), complete.end(), [&](const Trial* a, const Trial* b) {
    return is_better(*a->value, *b->value, direction);
  });
  std::stable_sort(pruned.begin(), pruned.end(), [&](const Trial* a, const Trial* b) {
    const Direction by = intermediate_direction.value_or(direction);
    return pruned_rank(*a, by) < pruned_rank(*b, by);
  });
  std::vector<const Trial*> below;
  std::vector<const Trial*> above;
  for (const auto* group : {&complete, &pruned}) {
    const std::size_t take = std::min(n_below, group->size());
    below.insert(below.end(), group->begin(), group->begin() + static_cast<long>(take));
    above.insert(above.end(), group->begin() + static_cast<long>(take), group->end());
    n_below -= take;
  }
  auto by_number = [](const Trial* a, const Trial* b) { return a->number < b->number; };
  std::stable_sort(below.begin(), below.end(), by_number);
  std::stable_sort(above.begin(), above.end(), by_number);
  return {below, above};
}

Params TpeSampler::sample(const SearchSpace& space, const std::vector<Trial>& history,
                          Direction direction, Rng& rng) const {
  if (space.empty()) throw std::invalid_argument("TpeSampler: the search space is empty");
  const auto [below, above] = split(history, direction, options_.intermediate_direction);
  if (below.size() + above.size() < static_cast<std::size_t>(options_.n_startup_trials)) {
    return RandomSampler().sample(space, history, direction, rng);
  }

  Params params;
  for (const auto& [name, param] : space) {
    if (param.is_single()) {
      params[name] = RandomSampler::sample_param(param, rng);
      continue;
    }
    auto estimator = [&, &name = name, &param = param](const std::vector<const Trial*>& group) {
      std::vector<double> observations;
      for (const Trial* trial : group) {
        if (const auto x = internal_value(param, trial->params, name)) observations.push_back(*x);
      }
      const auto weights = tpe_weights(static_cast<int>(observations.size()));
      return ParzenEstimator(param, observations, weights, options_.parzen);
    };
    const ParzenEstimator good = estimator(below);
    const ParzenEstimator bad = estimator(above);
    double best_x = 0.0;
    double best_score = -std::numeric_limits<double>::infinity();
    for (int i = 0; i < options_.n_ei_candidates; ++i) {
      const double x = good.sample(rng);
      const double score = good.log_pdf(x) - bad.log_pdf(x);
      if (i == 0 || score > best_score) best_x = x, best_score = score;
    }
    params[name] = external_value(param, best_x);
  }
  return params;
}

}  // namespace rl::study
