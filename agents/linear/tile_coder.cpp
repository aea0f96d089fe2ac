#include "agents/linear/tile_coder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rl {

TileCoder::TileCoder(Eigen::VectorXd low, Eigen::VectorXd high, int tiles, int tilings)
    : low_(std::move(low)), tiles_(tiles), tilings_(tilings) {
  if (low_.size() == 0 || low_.size() != high.size()) {
    throw std::invalid_argument("TileCoder: low and high need the same, non-zero size");
  }
  if (tiles < 1 || tilings < 1) {
    throw std::invalid_argument(
        fmt::format("TileCoder: tiles and tilings must be >= 1, got {} and {}", tiles, tilings));
  }
  scale_.resize(low_.size());
  for (Eigen::Index i = 0; i < low_.size(); ++i) {
    if (!(high[i] > low_[i]) || !std::isfinite(high[i] - low_[i])) {
      throw std::invalid_argument(
          fmt::format("TileCoder: dimension {} needs finite bounds low < high", i));
    }
    scale_[i] = tiles / (high[i] - low_[i]);
    features_per_tiling_ *= tiles + 1;
  }
}

void TileCoder::active(const float* input, std::int64_t* out) const {
  for (int k = 0; k < tilings_; ++k) {
    std::int64_t index = 0;
    for (int i = 0; i < dimensions(); ++i) {
      const double cells = std::clamp((input[i] - low_[i]) * scale_[i], 0.0, double(tiles_));
      const double shift = std::fmod(double(k) * (2 * i + 1) / tilings_, 1.0);
      const auto cell = std::min(static_cast<std::int64_t>(cells + shift), std::int64_t{tiles_});
      index = index * (tiles_ + 1) + cell;
    }
    out[k] = k * features_per_tiling_ + index;
  }
}

}  // namespace rl
