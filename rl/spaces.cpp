#include "rl/spaces.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace rl {

Discrete::Discrete(int n_values, int first) : n(n_values), start(first) {
  if (n <= 0) throw std::invalid_argument(fmt::format("Discrete: n must be positive, got {}", n));
}

Box::Box(Eigen::VectorXf low_bounds, Eigen::VectorXf high_bounds)
    : low(std::move(low_bounds)), high(std::move(high_bounds)) {
  if (low.size() != high.size() || low.size() == 0) {
    throw std::invalid_argument(
        fmt::format("Box: low and high must have the same non-zero size, got {} and {}", low.size(),
                    high.size()));
  }
  for (Eigen::Index i = 0; i < low.size(); ++i) {
    if (std::isnan(low[i]) || std::isnan(high[i]) || low[i] > high[i]) {
      throw std::invalid_argument(
          fmt::format("Box: dimension {} has low {} above high {}", i, low[i], high[i]));
    }
  }
}

Box::Box(int size, float low_bound, float high_bound)
    : Box(Eigen::VectorXf::Constant(size, low_bound), Eigen::VectorXf::Constant(size, high_bound)) {
}

bool Box::contains(const Eigen::VectorXf& value) const {
  if (value.size() != low.size()) return false;
  for (Eigen::Index i = 0; i < value.size(); ++i) {
    // Written so that NaN is outside every box.
    if (!(value[i] >= low[i] && value[i] <= high[i])) return false;
  }
  return true;
}

Eigen::VectorXf Box::sample(Rng& rng) const {
  Eigen::VectorXf value(low.size());
  for (Eigen::Index i = 0; i < low.size(); ++i) {
    const bool bounded_below = std::isfinite(low[i]);
    const bool bounded_above = std::isfinite(high[i]);
    double x;
    if (bounded_below && bounded_above) {
      x = low[i] + (static_cast<double>(high[i]) - low[i]) * uniform01(rng);
    } else if (bounded_below) {
      x = low[i] - std::log1p(-uniform01(rng));
    } else if (bounded_above) {
      x = high[i] + std::log1p(-uniform01(rng));
    } else {
      x = standard_normal(rng);
    }
    // Rounding to float may land a hair outside the bounds.
    value[i] = std::clamp(static_cast<float>(x), low[i], high[i]);
  }
  return value;
}

namespace {
std::vector<float> to_vector(const Eigen::VectorXf& v) { return {v.data(), v.data() + v.size()}; }
}  // namespace

std::string describe(const Space& space) {
  if (const auto* discrete = std::get_if<Discrete>(&space)) {
    return discrete->start == 0
               ? fmt::format("Discrete({})", discrete->n)
               : fmt::format("Discrete({}, start={})", discrete->n, discrete->start);
  }
  const auto& box = std::get<Box>(space);
  return fmt::format("Box(low={}, high={}, shape=({},))", to_json(box)["low"].dump(),
                     to_json(box)["high"].dump(), box.size());
}

nlohmann::json to_json(const Space& space) {
  if (const auto* discrete = std::get_if<Discrete>(&space)) {
    return {{"type", "Discrete"}, {"n", discrete->n}, {"start", discrete->start}};
  }
  const auto& box = std::get<Box>(space);
  // JSON has no infinity: unbounded sides are written as null.
  auto bounds = [](const Eigen::VectorXf& v) {
    nlohmann::json out = nlohmann::json::array();
    for (float x : to_vector(v)) out.push_back(std::isfinite(x) ? nlohmann::json(x) : nullptr);
    return out;
  };
  return {{"type", "Box"},
          {"shape", {box.size()}},
          {"dtype", "float32"},
          {"low", bounds(box.low)},
          {"high", bounds(box.high)}};
}

int discrete_size(const Space& space, const std::string& what) {
  if (const auto* discrete = std::get_if<Discrete>(&space)) return discrete->n;
  throw std::invalid_argument(what + " must be Discrete, but it is " + describe(space));
}

}  // namespace rl
