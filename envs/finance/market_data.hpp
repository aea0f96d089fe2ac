#pragma once
// Price series from CSV files, for the trading envs. Two layouts are read:
//  - Shiller's monthly file (data/sp500-monthly-shiller.csv): Date, SP500,
//    Dividend (per share, annual rate), Long Interest Rate (percent a year),
//    and other columns that are ignored. A 0.0 outside SP500 means "missing".
//  - the common daily layout: Date,Open,High,Low,Close,Adj Close,Volume, whose
//    Adj Close (dividends and splits folded in) is the price.
// Dates are YYYY-MM-DD and must increase; prices must be positive and finite.
// Every refusal names the file, the line and the column:
//   "data.csv:14: SP500: 'abc' is not a number".

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace rl {

class MarketDataError : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A date as its days since 1970-01-01 (proleptic Gregorian), for ordering and
/// ranges; parse_date reads "YYYY-MM-DD".
struct Date {
  std::int64_t days = 0;
  int year = 1970, month = 1, day = 1;
  std::string text() const;  ///< "YYYY-MM-DD"
  friend bool operator<(const Date& a, const Date& b) { return a.days < b.days; }
  friend bool operator<=(const Date& a, const Date& b) { return a.days <= b.days; }
  friend bool operator==(const Date& a, const Date& b) { return a.days == b.days; }
};
/// Throws std::invalid_argument naming `text` if it is not a valid YYYY-MM-DD date.
Date parse_date(const std::string& text);

struct MarketSeries {
  enum class Layout { kShillerMonthly, kDaily };
  Layout layout = Layout::kDaily;
  std::string source;  ///< the file, for messages
  std::vector<Date> dates;
  std::vector<double> prices;
  /// Shiller's layout only: the annual dividend per share, and the long rate in
  /// percent a year; nullopt where the file says 0.0 (missing) or has no column.
  std::vector<std::optional<double>> dividends;
  std::vector<std::optional<double>> long_rates;

  std::size_t size() const { return prices.size(); }
  /// Periods per year: 12 for the monthly layout, 252 for the daily one.
  int periods_per_year() const { return layout == Layout::kShillerMonthly ? 12 : 252; }
  /// The return from period t - 1 to t (t >= 1): (P_t + D_t / 12) / P_{t-1} - 1
  /// where the monthly file knows D_t, the price return P_t / P_{t-1} - 1 else.
  double total_return(std::size_t t) const;
  /// Periods whose total return is the price return alone for want of a
  /// dividend (the monthly file's last months).
  std::vector<std::size_t> price_only_periods() const;
  /// The rows from `start` to `end` (both included; nullopt: the file's first or
  /// last). Throws MarketDataError naming the file and the range if no row is in it.
  MarketSeries between(std::optional<Date> start, std::optional<Date> end) const;
};

/// Parses CSV text in either layout; `source` names it in errors.
MarketSeries parse_market_csv(const std::string& text, const std::string& source);
/// Reads and parses a file; a missing or unreadable file is a MarketDataError.
MarketSeries load_market_csv(const std::filesystem::path& path);

}  // namespace rl
