#include <algorithm>
#include <cmath>

#include "rl/study/sampler.hpp"

namespace rl::study {

nlohmann::json RandomSampler::sample_param(const Param& param, Rng& rng) {
  if (param.type == ParamType::kCategorical) {
    return param.choices[static_cast<std::size_t>(
        uniform_int(rng, static_cast<int>(param.choices.size())))];
  }
  if (param.type == ParamType::kInt && param.is_single()) {
    return static_cast<std::int64_t>(param.low);
  }
  if (param.is_single()) return param.low;
  // Uniform over the range (widened by half a step either side for an int, so
  // that rounding gives each value the same share), in log space if log.
  const double half_step =
      param.type == ParamType::kInt ? 0.5 * static_cast<double>(param.step) : 0.0;
  double low = param.low - half_step;
  double high = param.high + half_step;
  if (param.log) low = std::log(low), high = std::log(high);
  double x = low + uniform01(rng) * (high - low);
  if (param.log) x = std::exp(x);
  if (param.type == ParamType::kFloat) return std::clamp(x, param.low, param.high);
  const auto step = static_cast<double>(param.step);
  x = param.low + std::nearbyint((x - param.low) / step) * step;
  return static_cast<std::int64_t>(std::clamp(x, param.low, param.high));
}

Params RandomSampler::sample(const SearchSpace& space, const std::vector<Trial>& /*history*/,
                             Direction /*direction*/, Rng& rng) const {
  if (space.empty()) throw std::invalid_argument("RandomSampler: the search space is empty");
  Params params;
  for (const auto& [name, param] : space) params[name] = sample_param(param, rng);
  return params;
}

}  // namespace rl::study
