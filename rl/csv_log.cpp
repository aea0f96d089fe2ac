#include "rl/csv_log.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "rl/files.hpp"

namespace rl {

CsvLog::CsvLog(std::filesystem::path path, std::vector<std::string> columns)
    : path_(std::move(path)), columns_(std::move(columns)) {}

void CsvLog::add_row(const std::vector<double>& values) {
  if (values.size() != columns_.size()) {
    throw std::invalid_argument(fmt::format("{}: row has {} values for {} columns", path_.string(),
                                            values.size(), columns_.size()));
  }
  rows_.push_back(values);
}

void CsvLog::flush() const {
  std::string text = fmt::format("{}\n", fmt::join(columns_, ","));
  for (const auto& row : rows_) {
    // %.10g keeps counts exact and rates readable.
    for (std::size_t i = 0; i < row.size(); ++i) {
      text += fmt::format(i == 0 ? "{:.10g}" : ",{:.10g}", row[i]);
    }
    text += '\n';
  }
  write_file_atomically(path_, text);
}

std::vector<double> CsvLog::column(const std::string& name) const {
  const auto found = std::find(columns_.begin(), columns_.end(), name);
  if (found == columns_.end()) throw std::invalid_argument("CsvLog: no column " + name);
  const auto index = static_cast<std::size_t>(found - columns_.begin());
  std::vector<double> values;
  values.reserve(rows_.size());
  for (const auto& row : rows_) values.push_back(row[index]);
  return values;
}

}  // namespace rl
