#include <set>

#include "rl/study/sampler.hpp"

namespace rl::study {
namespace {

// A trial's values for the space's parameters only (other keys do not matter).
Params project(const SearchSpace& space, const Params& params) {
  Params projected;
  for (const auto& [name, param] : space) {
    const auto found = params.find(name);
    if (found != params.end()) projected[name] = found->second;
  }
  return projected;
}

}  // namespace

std::vector<Params> GridSampler::grid(const SearchSpace& space) {
  if (space.empty()) throw std::invalid_argument("GridSampler: the search space is empty");
  std::vector<std::pair<std::string, std::vector<nlohmann::json>>> axes;
  std::size_t count = 1;
  for (const auto& [name, param] : space) {
    std::vector<nlohmann::json> points;
    try {
      points = param.grid_points();
    } catch (const std::invalid_argument& error) {
      throw std::invalid_argument("GridSampler: " + name + ": " + error.what());
    }
    if (points.size() > kMaxPoints / count) {
      throw std::invalid_argument("GridSampler: the grid has more than " +
                                  std::to_string(kMaxPoints) + " points (at parameter " + name +
                                  ")");
    }
    count *= points.size();
    axes.emplace_back(name, std::move(points));
  }
  // Count in mixed radix, the last axis fastest.
  std::vector<Params> grid;
  grid.reserve(count);
  std::vector<std::size_t> index(axes.size(), 0);
  for (std::size_t n = 0; n < count; ++n) {
    Params point;
    for (std::size_t a = 0; a < axes.size(); ++a) point[axes[a].first] = axes[a].second[index[a]];
    grid.push_back(std::move(point));
    for (std::size_t a = axes.size(); a-- > 0;) {
      if (++index[a] < axes[a].second.size()) break;
      index[a] = 0;
    }
  }
  return grid;
}

std::vector<Params> GridSampler::untaken(const SearchSpace& space,
                                         const std::vector<Trial>& history) {
  // nlohmann::json orders numbers by value whatever their type, so 1 and 1.0
  // are the same point here, as they are for operator==.
  std::set<Params> taken;
  for (const auto& trial : history) taken.insert(project(space, trial.params));
  std::vector<Params> points;
  for (auto& point : grid(space)) {
    if (taken.count(point) == 0) points.push_back(std::move(point));
  }
  return points;
}

bool GridSampler::exhausted(const SearchSpace& space, const std::vector<Trial>& history) const {
  return untaken(space, history).empty();
}

Params GridSampler::sample(const SearchSpace& space, const std::vector<Trial>& history,
                           Direction /*direction*/, Rng& rng) const {
  auto points = untaken(space, history);
  if (points.empty()) {
    throw GridExhausted("GridSampler: every one of the grid's " +
                        std::to_string(grid(space).size()) + " points has had its trial");
  }
  return points[static_cast<std::size_t>(uniform_int(rng, static_cast<int>(points.size())))];
}

}  // namespace rl::study
