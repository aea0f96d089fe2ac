#pragma once
// The frame both trading envs render: the episode's prices as a line (the
// part already played dark, the rest pale), the current period marked, and
// beside it a bar of how much of the portfolio is in the index, under a
// caption of the period, the position and the portfolio's value. 600 x 400
// pixels, as a classic-control frame; the price axis turns logarithmic when
// the prices span more than a factor of ten (a century of the S&P 500).
// No Gymnasium env draws a market; this is the project's own picture.

#include <cstddef>
#include <string>
#include <vector>

#include "rl/render/rgb_frame.hpp"

namespace rl {

struct TradingChart {
  std::vector<double> prices;           ///< the episode's, first to last
  std::size_t now = 0;                  ///< index of the current period in `prices`
  double invested = 0;                  ///< share of the portfolio in the index now, 0-1
  std::string caption;                  ///< above the chart: when, the position, the value
  std::string first_label, last_label;  ///< under the chart's ends (dates, steps)
};

/// Throws std::invalid_argument for fewer than two prices, a non-positive
/// price, or `now` past the last one.
RgbFrame draw_trading_chart(const TradingChart& chart);

}  // namespace rl
