#include "envs/finance/trading_chart.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "rl/render/canvas.hpp"

namespace rl {

RgbFrame draw_trading_chart(const TradingChart& chart) {
  const auto& prices = chart.prices;
  if (prices.size() < 2 || chart.now >= prices.size()) {
    throw std::invalid_argument("a trading chart needs two prices or more, and `now` among them");
  }
  if (*std::min_element(prices.begin(), prices.end()) <= 0) {
    throw std::invalid_argument("a trading chart's prices must be positive");
  }
  constexpr int kWidth = 600, kHeight = 400;
  constexpr double kLeft = 58, kRight = 540, kTop = 48, kBottom = 360;
  constexpr Color kPlayed{31, 119, 180}, kAhead{190, 205, 225}, kAxis{110, 110, 110};
  constexpr Color kInvested{44, 160, 44}, kCash{200, 200, 200};
  Canvas canvas(kWidth, kHeight, colors::kWhite);

  const auto [low_it, high_it] = std::minmax_element(prices.begin(), prices.end());
  const bool log_axis = *high_it / *low_it > 10;
  const auto scaled = [&](double price) { return log_axis ? std::log(price) : price; };
  double low = scaled(*low_it), high = scaled(*high_it);
  if (high - low < 1e-12) high = low + 1;  // a flat market still gets a line
  const auto x_of = [&](std::size_t k) {
    return kLeft +
           (kRight - kLeft) * static_cast<double>(k) / static_cast<double>(prices.size() - 1);
  };
  const auto y_of = [&](double price) {
    return kBottom - (kBottom - kTop) * (scaled(price) - low) / (high - low);
  };

  canvas.text(chart.caption, kWidth / 2.0, 22, 15, colors::kBlack);
  canvas.line(kLeft, kBottom + 0.5, kRight, kBottom + 0.5, kAxis);
  canvas.line(kLeft - 0.5, kTop, kLeft - 0.5, kBottom, kAxis);
  for (const double price : {*low_it, *high_it}) {
    const std::string label =
        price >= 100 ? fmt::format("{:.0f}", price) : fmt::format("{:.3g}", price);
    canvas.text(label, kLeft / 2, y_of(price), 11, kAxis);
  }
  // The end labels sit inside the axis's span, clear of the bar's label.
  canvas.text(chart.first_label, kLeft + canvas.text_width(chart.first_label, 11) / 2, kBottom + 18,
              11, kAxis);
  canvas.text(chart.last_label, kRight - canvas.text_width(chart.last_label, 11) / 2, kBottom + 18,
              11, kAxis);
  if (log_axis) canvas.text("log scale", (kLeft + kRight) / 2, kBottom + 18, 11, kAxis);

  // Drawn in segments: one line per pixel column at most would be finer, but
  // an episode has at most a few thousand periods.
  for (std::size_t k = 1; k < prices.size(); ++k) {
    canvas.line(x_of(k - 1), y_of(prices[k - 1]), x_of(k), y_of(prices[k]),
                k <= chart.now ? kPlayed : kAhead, 1.5);
  }
  const double x_now = x_of(chart.now);
  canvas.line(x_now, kTop, x_now, kBottom, kAxis, 0.75);
  const double invested = std::clamp(chart.invested, 0.0, 1.0);
  canvas.fill_circle(x_now, y_of(prices[chart.now]), 5, invested > 0 ? kInvested : kAxis);

  // The position bar: green for the share held in the index.
  constexpr double kBarX = 560, kBarWidth = 22;
  canvas.fill_rect(kBarX, kTop, kBarWidth, kBottom - kTop, kCash);
  const double filled = (kBottom - kTop) * invested;
  canvas.fill_rect(kBarX, kBottom - filled, kBarWidth, filled, kInvested);
  canvas.stroke_rect(kBarX + 0.5, kTop + 0.5, kBarWidth - 1, kBottom - kTop - 1, kAxis);
  canvas.text("held", kBarX + kBarWidth / 2, kTop - 10, 11, kAxis);
  return canvas.frame();
}

}  // namespace rl
