// The market-data CSV, in either layout: parsed, or refused with a
// MarketDataError; a parsed series answers its queries.
#include <cstdint>

#include "envs/finance/market_data.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto series = rl::parse_market_csv(rl::fuzz::as_text(data, size), "fuzz.csv");
    (void)series.price_only_periods();
    (void)series.between(std::nullopt, std::nullopt);
  } catch (const rl::MarketDataError&) {
  }
  return 0;
}
