#include "rl/spaces.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace rl {
namespace {

// std::visit with one lambda per alternative.
template <class... Fs>
struct Overloaded : Fs... {
  using Fs::operator()...;
};
template <class... Fs>
Overloaded(Fs...) -> Overloaded<Fs...>;

int checked_size(int size) {
  if (size <= 0)
    throw std::invalid_argument(fmt::format("Box: size must be positive, got {}", size));
  return size;
}

// The number of elements of `shape`; throws unless every dimension is positive.
int shape_product(const std::vector<int>& shape) {
  if (shape.empty()) throw std::invalid_argument("Box: shape must have at least one dimension");
  long long product = 1;
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (shape[i] <= 0) {
      throw std::invalid_argument(fmt::format("Box: shape ({}) has dimension {} of size {}",
                                              fmt::join(shape, ", "), i, shape[i]));
    }
    product *= shape[i];
    if (product > std::numeric_limits<int>::max()) {
      throw std::invalid_argument(
          fmt::format("Box: shape ({}) has too many elements", fmt::join(shape, ", ")));
    }
  }
  return static_cast<int>(product);
}

// A float as Python prints it: shortest exact form, with ".0" on whole numbers.
std::string python_float(float x) {
  std::string text = fmt::format("{}", x);
  if (text.find_first_of(".eni") == std::string::npos) text += ".0";
  return text;
}

// A tuple as Python prints it: "(4,)" or "(4, 10, 10)".
std::string python_tuple(const std::vector<int>& shape) {
  return shape.size() == 1 ? fmt::format("({},)", shape[0])
                           : fmt::format("({})", fmt::join(shape, ", "));
}

// Gymnasium's Box bound repr: one number when all equal, else the values (the
// middle elided for long ones, as numpy does).
std::string bound_repr(const Eigen::VectorXf& v) {
  if (v.minCoeff() == v.maxCoeff()) return python_float(v[0]);
  std::vector<std::string> parts;
  constexpr Eigen::Index kEdge = 3;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (v.size() > 2 * kEdge && i == kEdge) {
      parts.emplace_back("...");
      i = v.size() - kEdge;
    }
    parts.push_back(python_float(v[i]));
  }
  return fmt::format("[{}]", fmt::join(parts, " "));
}

// numpy's int array repr: "[3 2]".
std::string int_array_repr(const Eigen::VectorXi& v) {
  return fmt::format("[{}]", fmt::join(v.data(), v.data() + v.size(), " "));
}

nlohmann::json int_list(const Eigen::VectorXi& v) {
  return nlohmann::json(std::vector<int>(v.data(), v.data() + v.size()));
}

}  // namespace

Discrete::Discrete(int n_values, int first) : n(n_values), start(first) {
  if (n <= 0) throw std::invalid_argument(fmt::format("Discrete: n must be positive, got {}", n));
}

MultiDiscrete::MultiDiscrete(std::vector<int> counts, std::vector<int> first) {
  if (counts.empty()) throw std::invalid_argument("MultiDiscrete: nvec must not be empty");
  if (first.empty()) first.assign(counts.size(), 0);
  if (first.size() != counts.size()) {
    throw std::invalid_argument(
        fmt::format("MultiDiscrete: start [{}] has {} elements, nvec [{}] has {}",
                    fmt::join(first, ", "), first.size(), fmt::join(counts, ", "), counts.size()));
  }
  for (std::size_t i = 0; i < counts.size(); ++i) {
    if (counts[i] <= 0) {
      throw std::invalid_argument(
          fmt::format("MultiDiscrete: nvec [{}] has element {} = {}; counts must be positive",
                      fmt::join(counts, ", "), i, counts[i]));
    }
  }
  nvec = Eigen::Map<const Eigen::VectorXi>(counts.data(), static_cast<Eigen::Index>(counts.size()));
  start = Eigen::Map<const Eigen::VectorXi>(first.data(), static_cast<Eigen::Index>(first.size()));
}

bool MultiDiscrete::contains(const Eigen::VectorXi& value) const {
  if (value.size() != nvec.size()) return false;
  for (Eigen::Index i = 0; i < value.size(); ++i) {
    if (value[i] < start[i] || value[i] - start[i] >= nvec[i]) return false;
  }
  return true;
}

Eigen::VectorXi MultiDiscrete::sample(Rng& rng) const {
  Eigen::VectorXi value(nvec.size());
  for (Eigen::Index i = 0; i < nvec.size(); ++i) value[i] = start[i] + uniform_int(rng, nvec[i]);
  return value;
}

namespace {

// The checks every Box constructor ends with.
void check_box(const Box& box) {
  const Eigen::VectorXf& low = box.low;
  const Eigen::VectorXf& high = box.high;
  if (low.size() != high.size() || low.size() == 0) {
    throw std::invalid_argument(
        fmt::format("Box: low and high must have the same non-zero size, got {} and {}", low.size(),
                    high.size()));
  }
  const int elements = shape_product(box.shape);
  if (elements != low.size()) {
    throw std::invalid_argument(fmt::format("Box: shape {} has {} elements, the bounds have {}",
                                            python_tuple(box.shape), elements, low.size()));
  }
  for (Eigen::Index i = 0; i < low.size(); ++i) {
    if (std::isnan(low[i]) || std::isnan(high[i]) || low[i] > high[i]) {
      throw std::invalid_argument(
          fmt::format("Box: dimension {} has low {} above high {}", i, low[i], high[i]));
    }
  }
}

}  // namespace

Box::Box(Eigen::VectorXf low_bounds, Eigen::VectorXf high_bounds)
    : low(std::move(low_bounds)),
      high(std::move(high_bounds)),
      shape{static_cast<int>(low.size())} {
  check_box(*this);
}

Box::Box(int size, float low_bound, float high_bound)
    : Box(std::vector<int>{checked_size(size)}, low_bound, high_bound) {}

Box::Box(std::vector<int> dims, float low_bound, float high_bound)
    : Box(dims, Eigen::VectorXf::Constant(shape_product(dims), low_bound),
          Eigen::VectorXf::Constant(shape_product(dims), high_bound)) {}

Box::Box(std::vector<int> dims, Eigen::VectorXf low_bounds, Eigen::VectorXf high_bounds)
    : low(std::move(low_bounds)), high(std::move(high_bounds)), shape(std::move(dims)) {
  check_box(*this);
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

bool contains(const Space& space, const SpaceValue& value) {
  return std::visit(
      [&](const auto& s) {
        using Value = decltype(s.sample(std::declval<Rng&>()));
        const auto* typed = std::get_if<Value>(&value);
        return typed != nullptr && s.contains(*typed);
      },
      space);
}

SpaceValue sample(const Space& space, Rng& rng) {
  return std::visit([&](const auto& s) { return SpaceValue(s.sample(rng)); }, space);
}

std::string describe(const Space& space) {
  return std::visit(
      Overloaded{[](const Discrete& discrete) {
                   return discrete.start == 0
                              ? fmt::format("Discrete({})", discrete.n)
                              : fmt::format("Discrete({}, start={})", discrete.n, discrete.start);
                 },
                 [](const MultiDiscrete& multi) {
                   return multi.start.any()
                              ? fmt::format("MultiDiscrete({}, start={})",
                                            int_array_repr(multi.nvec), int_array_repr(multi.start))
                              : fmt::format("MultiDiscrete({})", int_array_repr(multi.nvec));
                 },
                 [](const Box& box) {
                   return fmt::format("Box({}, {}, {}, float32)", bound_repr(box.low),
                                      bound_repr(box.high), python_tuple(box.shape));
                 }},
      space);
}

nlohmann::json to_json(const Space& space) {
  return std::visit(
      Overloaded{[](const Discrete& discrete) -> nlohmann::json {
                   return {{"type", "Discrete"}, {"n", discrete.n}, {"start", discrete.start}};
                 },
                 [](const MultiDiscrete& multi) -> nlohmann::json {
                   return {{"type", "MultiDiscrete"},
                           {"shape", {multi.size()}},
                           {"dtype", "int64"},
                           {"nvec", int_list(multi.nvec)},
                           {"start", int_list(multi.start)}};
                 },
                 [](const Box& box) -> nlohmann::json {
                   // JSON has no infinity: unbounded sides are written as null.
                   auto bounds = [](const Eigen::VectorXf& v) {
                     nlohmann::json out = nlohmann::json::array();
                     for (Eigen::Index i = 0; i < v.size(); ++i) {
                       out.push_back(std::isfinite(v[i]) ? nlohmann::json(v[i]) : nullptr);
                     }
                     return out;
                   };
                   return {{"type", "Box"},
                           {"shape", box.shape},
                           {"dtype", "float32"},
                           {"low", bounds(box.low)},
                           {"high", bounds(box.high)}};
                 }},
      space);
}

int discrete_size(const Space& space, const std::string& what) {
  if (const auto* discrete = std::get_if<Discrete>(&space)) return discrete->n;
  throw std::invalid_argument(what + " must be Discrete, but it is " + describe(space));
}

Dict::Dict(std::vector<std::pair<std::string, Space>> entries) : spaces(std::move(entries)) {
  if (spaces.empty()) throw std::invalid_argument("Dict: needs at least one space");
  for (std::size_t i = 0; i < spaces.size(); ++i) {
    const std::string& key = spaces[i].first;
    if (key.empty()) throw std::invalid_argument(fmt::format("Dict: entry {} has an empty key", i));
    for (std::size_t j = 0; j < i; ++j) {
      if (spaces[j].first == key) {
        throw std::invalid_argument(
            fmt::format("Dict: key '{}' appears twice (entries {} and {})", key, j, i));
      }
    }
  }
}

int Dict::index_of(const std::string& key) const {
  for (std::size_t i = 0; i < spaces.size(); ++i) {
    if (spaces[i].first == key) return static_cast<int>(i);
  }
  throw std::invalid_argument(
      fmt::format("Dict: no key '{}'; keys: {}", key, fmt::join(keys(), ", ")));
}

const Space& Dict::at(const std::string& key) const {
  return spaces[static_cast<std::size_t>(index_of(key))].second;
}

std::vector<std::string> Dict::keys() const {
  std::vector<std::string> names;
  for (const auto& entry : spaces) names.push_back(entry.first);
  return names;
}

bool Dict::contains(const std::vector<SpaceValue>& values) const {
  if (values.size() != spaces.size()) return false;
  for (std::size_t i = 0; i < spaces.size(); ++i) {
    if (!rl::contains(spaces[i].second, values[i])) return false;
  }
  return true;
}

std::vector<SpaceValue> Dict::sample(Rng& rng) const {
  std::vector<SpaceValue> values;
  for (const auto& entry : spaces) values.push_back(rl::sample(entry.second, rng));
  return values;
}

Tuple::Tuple(std::vector<Space> entries) : spaces(std::move(entries)) {
  if (spaces.empty()) throw std::invalid_argument("Tuple: needs at least one space");
}

bool Tuple::contains(const std::vector<SpaceValue>& values) const {
  if (values.size() != spaces.size()) return false;
  for (std::size_t i = 0; i < spaces.size(); ++i) {
    if (!rl::contains(spaces[i], values[i])) return false;
  }
  return true;
}

std::vector<SpaceValue> Tuple::sample(Rng& rng) const {
  std::vector<SpaceValue> values;
  for (const auto& space : spaces) values.push_back(rl::sample(space, rng));
  return values;
}

std::string describe(const Dict& space) {
  std::vector<std::string> parts;
  for (const auto& [key, entry] : space.spaces) {
    parts.push_back(fmt::format("'{}': {}", key, describe(entry)));
  }
  return fmt::format("Dict({})", fmt::join(parts, ", "));
}

nlohmann::json to_json(const Dict& space) {
  nlohmann::json entries = nlohmann::json::object();
  for (const auto& [key, entry] : space.spaces) entries[key] = to_json(entry);
  return {{"type", "Dict"}, {"keys", space.keys()}, {"spaces", entries}};
}

std::string describe(const Tuple& space) {
  std::vector<std::string> parts;
  for (const auto& entry : space.spaces) parts.push_back(describe(entry));
  return fmt::format("Tuple({})", fmt::join(parts, ", "));
}

nlohmann::json to_json(const Tuple& space) {
  nlohmann::json entries = nlohmann::json::array();
  for (const auto& entry : space.spaces) entries.push_back(to_json(entry));
  return {{"type", "Tuple"}, {"spaces", entries}};
}

ActionMask::ActionMask(const Discrete& space)
    : space_(space), legal_(static_cast<std::size_t>(space.n), 1) {}

ActionMask::ActionMask(const Discrete& space, std::vector<std::uint8_t> legal)
    : space_(space), legal_(std::move(legal)) {
  if (legal_.size() != static_cast<std::size_t>(space_.n)) {
    throw std::invalid_argument(fmt::format("ActionMask: {} flags for {}, which has {} values",
                                            legal_.size(), describe(space_), space_.n));
  }
  for (std::size_t i = 0; i < legal_.size(); ++i) {
    if (legal_[i] > 1) {
      throw std::invalid_argument(
          fmt::format("ActionMask: flag {} is {}; flags are 0 or 1", i, legal_[i]));
    }
  }
}

void ActionMask::set(int value, bool legal) {
  if (!space_.contains(value)) {
    throw std::invalid_argument(
        fmt::format("ActionMask: value {} is outside {}", value, describe(space_)));
  }
  legal_[static_cast<std::size_t>(value - space_.start)] = legal ? 1 : 0;
}

int ActionMask::num_legal() const {
  return static_cast<int>(std::count(legal_.begin(), legal_.end(), std::uint8_t{1}));
}

int ActionMask::sample(Rng& rng) const {
  const int count = num_legal();
  if (count == 0) {
    throw std::invalid_argument(
        fmt::format("ActionMask: no legal value in {} to sample", describe(space_)));
  }
  // The k-th legal value, k uniform: one draw, whatever the mask.
  int k = uniform_int(rng, count);
  for (std::size_t i = 0;; ++i) {
    if (legal_[i] && k-- == 0) return space_.start + static_cast<int>(i);
  }
}

}  // namespace rl
