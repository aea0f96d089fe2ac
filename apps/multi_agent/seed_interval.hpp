#pragma once
// What multi_agent reports of a figure measured once per seed.

#include <nlohmann/json.hpp>
#include <vector>

#include "rl/robust_stats.hpp"

namespace rl::app::multi_agent {

/// {"iqm", "low", "high"} (the interquartile mean over seeds with its 95 %
/// stratified-bootstrap interval) and "seeds", the values themselves.
inline nlohmann::json seed_interval(const std::vector<double>& values, Rng& rng) {
  const Interval iqm = iqm_interval({values}, rng);
  return {{"iqm", iqm.estimate}, {"low", iqm.low}, {"high", iqm.high}, {"seeds", values}};
}

}  // namespace rl::app::multi_agent
