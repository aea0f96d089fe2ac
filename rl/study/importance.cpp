#include "rl/study/importance.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

namespace rl::study {
namespace {

/// Bin index of each trial's value of one parameter.
std::vector<int> bins_of(const Param& param, const std::vector<const Trial*>& trials,
                         const std::string& name) {
  std::vector<int> bins(trials.size());
  if (param.type == ParamType::kCategorical) {
    for (std::size_t i = 0; i < trials.size(); ++i) {
      bins[i] = param.choice_index(trials[i]->params.at(name));
    }
    return bins;
  }
  // Numbers: equal-count groups by rank (ties stay together, in one bin).
  std::vector<std::size_t> order(trials.size());
  std::iota(order.begin(), order.end(), 0);
  auto value = [&](std::size_t i) { return trials[i]->params.at(name).get<double>(); };
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return value(a) < value(b); });
  const std::size_t n = trials.size();
  const std::size_t groups = std::min<std::size_t>(kImportanceBins, n);
  int bin = 0;
  for (std::size_t rank = 0; rank < n; ++rank) {
    const std::size_t i = order[rank];
    const bool tie = rank > 0 && value(i) == value(order[rank - 1]);
    const int by_rank = static_cast<int>(rank * groups / n);
    if (!tie) bin = by_rank;
    bins[i] = bin;
  }
  return bins;
}

}  // namespace

std::vector<ParamImportance> param_importances(const SearchSpace& space,
                                               const std::vector<Trial>& history) {
  std::vector<const Trial*> trials;
  for (const auto& trial : history) {
    if (trial.state != TrialState::kComplete || !trial.value || !std::isfinite(*trial.value)) {
      continue;
    }
    const bool has_all = std::all_of(space.begin(), space.end(), [&](const auto& named) {
      const auto found = trial.params.find(named.first);
      return found != trial.params.end() && named.second.contains(found->second);
    });
    if (has_all) trials.push_back(&trial);
  }
  std::vector<ParamImportance> result;
  for (const auto& [name, param] : space) result.push_back({name, 0.0, 0.0});
  if (trials.size() < 2) return result;

  const double n = static_cast<double>(trials.size());
  double mean = 0;
  for (const Trial* t : trials) mean += *t->value / n;
  double total = 0;
  for (const Trial* t : trials) total += (*t->value - mean) * (*t->value - mean);
  if (!(total > 0)) return result;

  double sum = 0;
  std::size_t k = 0;
  for (const auto& [name, param] : space) {
    const auto bins = bins_of(param, trials, name);
    std::map<int, std::pair<double, int>> groups;  // bin -> (sum of values, count)
    for (std::size_t i = 0; i < trials.size(); ++i) {
      auto& group = groups[bins[i]];
      group.first += *trials[i]->value;
      ++group.second;
    }
    double between = 0;
    for (const auto& [bin, group] : groups) {
      const double group_mean = group.first / group.second;
      between += group.second * (group_mean - mean) * (group_mean - mean);
    }
    // Hays' omega^2: eta^2 less what k bins explain by chance alone.
    const double k_bins = static_cast<double>(groups.size());
    if (n > k_bins && k_bins > 1) {
      const double within = (total - between) / (n - k_bins);
      result[k].omega_squared =
          std::clamp((between - (k_bins - 1) * within) / (total + within), 0.0, 1.0);
    }
    sum += result[k].omega_squared;
    ++k;
  }
  for (auto& entry : result) entry.importance = sum > 0 ? entry.omega_squared / sum : 0.0;
  std::stable_sort(result.begin(), result.end(),
                   [](const auto& a, const auto& b) { return a.importance > b.importance; });
  return result;
}

}  // namespace rl::study
