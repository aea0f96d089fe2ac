// Market data: the shipped S&P 500 monthly file read as Shiller's layout, a
// daily file read by its Adj Close, and every bad file refused naming the
// file, the line and the column.
#include "envs/finance/market_data.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace rl {
namespace {

std::string refusal(const std::string& text) {
  try {
    parse_market_csv(text, "prices.csv");
  } catch (const MarketDataError& error) {
    return error.what();
  }
  return "";
}

TEST(MarketData_Unit, DatesCountDaysFrom1970) {
  EXPECT_EQ(parse_date("1970-01-01").days, 0);
  EXPECT_EQ(parse_date("2000-03-01").days, 11017);
  EXPECT_EQ(parse_date("1871-01-01").days, -36159);
  EXPECT_EQ(parse_date("2000-02-29").days + 1, parse_date("2000-03-01").days);
  EXPECT_EQ(parse_date("2026-06-01").text(), "2026-06-01");
  for (const char* bad : {"1900-02-29", "2023-13-01", "2023-04-31", "2023-4-1", "20230401", ""}) {
    EXPECT_THROW(parse_date(bad), std::invalid_argument) << bad;
  }
}

TEST(MarketData_Reference, ReadsTheShippedSp500MonthlyFile) {
  const auto series =
      load_market_csv(std::filesystem::path(RL_DATA_DIR) / "sp500-monthly-shiller.csv");
  ASSERT_EQ(series.size(), 1866u);
  EXPECT_EQ(series.layout, MarketSeries::Layout::kShillerMonthly);
  EXPECT_EQ(series.periods_per_year(), 12);
  EXPECT_EQ(series.dates.front().text(), "1871-01-01");
  EXPECT_EQ(series.dates.back().text(), "2026-06-01");
  EXPECT_EQ(series.prices.front(), 4.44);
  EXPECT_EQ(series.dividends.front(), 0.26);
  EXPECT_EQ(series.long_rates.front(), 5.32);
  // February 1871: (4.50 + 0.26 / 12) / 4.44 - 1.
  EXPECT_DOUBLE_EQ(series.total_return(1), (4.5 + 0.26 / 12) / 4.44 - 1);
  // The last 36 months have no dividend (0.0 in the file): price returns only.
  const auto price_only = series.price_only_periods();
  ASSERT_EQ(price_only.size(), 36u);
  EXPECT_EQ(series.dates[price_only.front()].text(), "2023-07-01");
  EXPECT_FALSE(series.dividends.back());
  EXPECT_DOUBLE_EQ(series.total_return(series.size() - 1),
                   series.prices.back() / series.prices[series.size() - 2] - 1);
  const auto fifties = series.between(parse_date("1950-01-01"), parse_date("1959-12-01"));
  EXPECT_EQ(fifties.size(), 120u);
  EXPECT_EQ(fifties.dates.front().text(), "1950-01-01");
}

TEST(MarketData_Unit, ReadsADailyFileByItsAdjustedClose) {
  const auto series = parse_market_csv(
      "Date,Open,High,Low,Close,Adj Close,Volume\r\n"
      "2024-01-02,10,11,9,10.5,10.0,100\r\n"
      "2024-01-03,10.5,12,10,11.5,11.0,120\r\n",
      "daily.csv");
  ASSERT_EQ(series.size(), 2u);
  EXPECT_EQ(series.layout, MarketSeries::Layout::kDaily);
  EXPECT_EQ(series.periods_per_year(), 252);
  EXPECT_EQ(series.prices[1], 11.0);
  EXPECT_DOUBLE_EQ(series.total_return(1), 11.0 / 10.0 - 1);
  EXPECT_TRUE(series.price_only_periods().empty()) << "Adj Close holds the dividends";
}

TEST(MarketData_Unit, RefusesBadFilesNamingFileLineAndColumn) {
  const std::string header = "Date,SP500,Dividend\n";
  struct Case {
    std::string text, expected;
  };
  const std::vector<Case> cases{
      {"", "prices.csv: the file is empty"},
      {header, "prices.csv: a header and no rows"},
      {"Date,Price\n2020-01-01,3\n", "prices.csv:1: no price column"},
      {"When,SP500\n2020-01-01,3\n", "prices.csv:1: no Date column"},
      {header + "2020-01-01,abc,0.1\n", "prices.csv:2: SP500: 'abc' is not a number"},
      {header + "2020-01-01,3,0.1\n2020-01-01,4,0.1\n",
       "prices.csv:3: Date: 2020-01-01 does not come after 2020-01-01"},
      {header + "2020-02-01,3,0.1\n2020-01-01,4,0.1\n", "prices.csv:3: Date:"},
      {header + "2020-01-01,0,0.1\n", "prices.csv:2: SP500: the price 0 is not positive"},
      {header + "2020-01-01,-2,0.1\n", "prices.csv:2: SP500: the price -2 is not positive"},
      {header + "2020-01-01,3,-0.1\n", "prices.csv:2: Dividend: the dividend -0.1 is negative"},
      {header + "2020-01-01,3\n", "prices.csv:2: the row has 2 fields, the header 3"},
      {header + "2020-02-30,3,0.1\n", "prices.csv:2: Date: '2020-02-30' is not a date"},
      {header + "2020-01-01,nan,0.1\n", "prices.csv:2: SP500: 'nan' is not finite"},
      {header + "2020-01-01,inf,0.1\n", "prices.csv:2: SP500: 'inf' is not finite"},
  };
  for (const auto& c : cases) {
    const std::string message = refusal(c.text);
    EXPECT_NE(message.find(c.expected), std::string::npos)
        << "expected '" << c.expected << "', got '" << message << "'";
  }
  try {
    load_market_csv("/nonexistent-folder/prices.csv");
    FAIL() << "a missing file was read";
  } catch (const MarketDataError& error) {
    EXPECT_NE(std::string(error.what()).find("/nonexistent-folder/prices.csv: cannot open"),
              std::string::npos)
        << error.what();
  }
  const auto series = parse_market_csv(header + "2020-01-01,3,0.1\n", "prices.csv");
  try {
    series.between(parse_date("2021-01-01"), std::nullopt);
    FAIL() << "an empty range was accepted";
  } catch (const MarketDataError& error) {
    EXPECT_NE(std::string(error.what()).find("no rows from 2021-01-01 to the end"),
              std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace rl
