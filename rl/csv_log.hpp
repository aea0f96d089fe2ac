#pragma once
// progress.csv: one row per logging interval, with fixed column names. Rows are
// kept in memory and the whole file is rewritten atomically on flush(), so the
// file on disk is always complete.

#include <filesystem>
#include <string>
#include <vector>

namespace rl {

class CsvLog {
 public:
  CsvLog(std::filesystem::path path, std::vector<std::string> columns);

  /// Appends one row; throws std::invalid_argument if it has the wrong width.
  void add_row(const std::vector<double>& values);
  /// Writes every row so far.
  void flush() const;

  const std::vector<std::string>& columns() const { return columns_; }
  const std::vector<std::vector<double>>& rows() const { return rows_; }
  /// One column's values, by name.
  std::vector<double> column(const std::string& name) const;

 private:
  std::filesystem::path path_;
  std::vector<std::string> columns_;
  std::vector<std::vector<double>> rows_;
};

}  // namespace rl
