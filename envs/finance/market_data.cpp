#include "envs/finance/market_data.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

namespace rl {
namespace {

/// Days since 1970-01-01 of a proleptic Gregorian date (the civil-from-days
/// inverse: years counted from March, so the leap day ends a year).
std::int64_t days_from_civil(int year, int month, int day) {
  const std::int64_t y = year - (month <= 2 ? 1 : 0);
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const std::int64_t year_of_era = y - era * 400;
  const std::int64_t day_of_year = (153 * (month + (month > 2 ? -3 : 9)) + 2) / 5 + day - 1;
  const std::int64_t day_of_era =
      year_of_era * 365 + year_of_era / 4 - year_of_era / 100 + day_of_year;
  return era * 146097 + day_of_era - 719468;
}

bool is_leap(int year) { return (year % 4 == 0 && year % 100 != 0) || year % 400 == 0; }

std::string trimmed(std::string text) {
  const auto not_space = [](unsigned char c) { return !std::isspace(c); };
  text.erase(text.begin(), std::find_if(text.begin(), text.end(), not_space));
  text.erase(std::find_if(text.rbegin(), text.rend(), not_space).base(), text.end());
  if (text.size() >= 2 && text.front() == '"' && text.back() == '"') {
    text = text.substr(1, text.size() - 2);
  }
  return text;
}

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream cells(line);
  for (std::string cell; std::getline(cells, cell, ',');) fields.push_back(trimmed(cell));
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

/// Reads one CSV file row by row, naming the file, line and column in errors.
class CsvReader {
 public:
  CsvReader(const std::string& text, std::string source) : source_(std::move(source)) {
    std::stringstream lines(text);
    int number = 0;
    for (std::string line; std::getline(lines, line);) {
      ++number;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (number == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line = line.substr(3);  // a BOM
      if (trimmed(line).empty()) continue;
      rows_.push_back({number, split_fields(line)});
    }
    if (rows_.empty()) throw MarketDataError(source_ + ": the file is empty");
    const auto& header = rows_.front().fields;
    for (std::size_t i = 0; i < header.size(); ++i) columns_[header[i]] = i;
  }

  bool has(const std::string& column) const { return columns_.count(column) != 0; }
  std::size_t rows() const { return rows_.size() - 1; }
  int line(std::size_t row) const { return rows_[row + 1].line; }

  [[noreturn]] void fail(std::size_t row, const std::string& column,
                         const std::string& reason) const {
    throw MarketDataError(fmt::format("{}:{}: {}: {}", source_, line(row), column, reason));
  }

  const std::string& field(std::size_t row, const std::string& column) const {
    const auto& fields = rows_[row + 1].fields;
    const std::size_t index = columns_.at(column);
    if (fields.size() != rows_.front().fields.size()) {
      throw MarketDataError(fmt::format("{}:{}: the row has {} fields, the header {}", source_,
                                        line(row), fields.size(), rows_.front().fields.size()));
    }
    return fields[index];
  }

  double number(std::size_t row, const std::string& column) const {
    const std::string& text = field(row, column);
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size()) {
      fail(row, column, fmt::format("'{}' is not a number", text));
    }
    if (!std::isfinite(value)) fail(row, column, fmt::format("'{}' is not finite", text));
    return value;
  }

  std::vector<std::string> header() const { return rows_.front().fields; }

 private:
  struct Row {
    int line;
    std::vector<std::string> fields;
  };
  std::string source_;
  std::vector<Row> rows_;
  std::map<std::string, std::size_t> columns_;
};

}  // namespace

std::string Date::text() const { return fmt::format("{:04}-{:02}-{:02}", year, month, day); }

Date parse_date(const std::string& text) {
  int year = 0, month = 0, day = 0;
  char dash1 = 0, dash2 = 0;
  std::istringstream in(text);
  const bool shaped = text.size() == 10 && text[4] == '-' && text[7] == '-' &&
                      std::all_of(text.begin(), text.end(), [](char c) {
                        return std::isdigit(static_cast<unsigned char>(c)) || c == '-';
                      });
  if (!shaped || !(in >> year >> dash1 >> month >> dash2 >> day)) {
    throw std::invalid_argument(fmt::format("'{}' is not a date (YYYY-MM-DD)", text));
  }
  static const int kDays[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const int days_in_month =
      month >= 1 && month <= 12 ? kDays[month - 1] + (month == 2 && is_leap(year) ? 1 : 0) : 0;
  if (day < 1 || day > days_in_month) {
    throw std::invalid_argument(fmt::format("'{}' is not a date (YYYY-MM-DD)", text));
  }
  return {days_from_civil(year, month, day), year, month, day};
}

double MarketSeries::total_return(std::size_t t) const {
  if (t == 0 || t >= size()) {
    throw std::out_of_range(fmt::format("{}: no return for period {} of {}", source, t, size()));
  }
  double gain = prices[t];
  if (layout == Layout::kShillerMonthly && dividends[t]) gain += *dividends[t] / 12;
  return gain / prices[t - 1] - 1;
}

std::vector<std::size_t> MarketSeries::price_only_periods() const {
  std::vector<std::size_t> periods;
  if (layout != Layout::kShillerMonthly) return periods;
  for (std::size_t t = 1; t < size(); ++t) {
    if (!dividends[t]) periods.push_back(t);
  }
  return periods;
}

MarketSeries MarketSeries::between(std::optional<Date> start, std::optional<Date> end) const {
  MarketSeries part;
  part.layout = layout;
  part.source = source;
  for (std::size_t t = 0; t < size(); ++t) {
    if ((start && dates[t] < *start) || (end && *end < dates[t])) continue;
    part.dates.push_back(dates[t]);
    part.prices.push_back(prices[t]);
    part.dividends.push_back(dividends[t]);
    part.long_rates.push_back(long_rates[t]);
  }
  if (part.size() == 0) {
    throw MarketDataError(fmt::format("{}: no rows from {} to {} (the file has {} to {})", source,
                                      start ? start->text() : "the start",
                                      end ? end->text() : "the end", dates.front().text(),
                                      dates.back().text()));
  }
  return part;
}

MarketSeries parse_market_csv(const std::string& text, const std::string& source) {
  const CsvReader csv(text, source);
  MarketSeries series;
  series.source = source;
  std::string price_column;
  if (csv.has("SP500")) {
    series.layout = MarketSeries::Layout::kShillerMonthly;
    price_column = "SP500";
  } else if (csv.has("Adj Close")) {
    series.layout = MarketSeries::Layout::kDaily;
    price_column = "Adj Close";
  } else {
    throw MarketDataError(fmt::format(
        "{}:1: no price column: a monthly file has Date,SP500,Dividend,...; a daily one "
        "Date,Open,High,Low,Close,Adj Close,Volume (the header has {})",
        source, fmt::join(csv.header(), ",")));
  }
  if (!csv.has("Date")) throw MarketDataError(source + ":1: no Date column");
  if (csv.rows() == 0) throw MarketDataError(source + ": a header and no rows");
  // In the monthly file 0.0 means "missing" everywhere but in SP500.
  const auto optional_column = [&](std::size_t row, const std::string& column) {
    if (!csv.has(column)) return std::optional<double>();
    const double value = csv.number(row, column);
    return value == 0.0 ? std::optional<double>() : std::optional<double>(value);
  };
  for (std::size_t row = 0; row < csv.rows(); ++row) {
    Date date;
    try {
      date = parse_date(csv.field(row, "Date"));
    } catch (const std::invalid_argument& error) {
      csv.fail(row, "Date", error.what());
    }
    if (!series.dates.empty() && date <= series.dates.back()) {
      csv.fail(row, "Date",
               fmt::format("{} does not come after {}: dates must increase", date.text(),
                           series.dates.back().text()));
    }
    const double price = csv.number(row, price_column);
    if (!(price > 0))
      csv.fail(row, price_column, fmt::format("the price {} is not positive", price));
    series.dates.push_back(date);
    series.prices.push_back(price);
    if (series.layout == MarketSeries::Layout::kShillerMonthly) {
      const auto dividend = optional_column(row, "Dividend");
      if (dividend && *dividend < 0) {
        csv.fail(row, "Dividend", fmt::format("the dividend {} is negative", *dividend));
      }
      series.dividends.push_back(dividend);
      series.long_rates.push_back(optional_column(row, "Long Interest Rate"));
    } else {
      series.dividends.emplace_back();
      series.long_rates.emplace_back();
    }
  }
  return series;
}

MarketSeries load_market_csv(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MarketDataError(path.string() + ": cannot open the file (missing or unreadable)");
  std::stringstream text;
  text << in.rdbuf();
  if (in.bad()) throw MarketDataError(path.string() + ": cannot read the file");
  return parse_market_csv(text.str(), path.string());
}

}  // namespace rl
