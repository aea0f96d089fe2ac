#include "agents/tabular/q_table_file.hpp"

#include <fmt/format.h>

#include <sstream>
#include <stdexcept>
#include <vector>

#include "rl/files.hpp"
#include "rl/parse.hpp"

namespace rl {

void save_q_table(const std::filesystem::path& path, const Eigen::MatrixXd& q) {
  std::string text = "state";
  for (Eigen::Index a = 0; a < q.cols(); ++a) text += fmt::format(",q{}", a);
  text += '\n';
  for (Eigen::Index s = 0; s < q.rows(); ++s) {
    text += std::to_string(s);
    // 17 significant digits: the double comes back bit for bit.
    for (Eigen::Index a = 0; a < q.cols(); ++a) text += fmt::format(",{:.17g}", q(s, a));
    text += '\n';
  }
  write_file_atomically(path, text);
}

Eigen::MatrixXd load_q_table(const std::filesystem::path& path) {
  std::istringstream in(read_text_file(path));
  auto fail = [&](int line, const std::string& problem) {
    throw std::runtime_error(fmt::format("{}:{}: {}", path.string(), line, problem));
  };
  std::string line;
  if (!std::getline(in, line)) fail(1, "empty file; expected a header 'state,q0,q1,...'");
  const auto header = split_list(line);
  if (header.size() < 2 || header[0] != "state") fail(1, "expected a header 'state,q0,q1,...'");
  const std::size_t actions = header.size() - 1;

  std::vector<std::vector<double>> rows;
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    const auto cells = split_list(line);
    if (cells.size() != actions + 1) {
      fail(number, fmt::format("{} values, the header has {}", cells.size(), actions + 1));
    }
    const auto state = parse_int(cells[0]);
    if (!state || *state != static_cast<std::int64_t>(rows.size())) {
      fail(number, fmt::format("state '{}' out of order; expected {}", cells[0], rows.size()));
    }
    std::vector<double> values;
    for (std::size_t a = 1; a < cells.size(); ++a) {
      const auto value = parse_double(cells[a]);
      if (!value || !std::isfinite(*value))
        fail(number, fmt::format("'{}' is not a finite number", cells[a]));
      values.push_back(*value);
    }
    rows.push_back(std::move(values));
  }
  if (rows.empty()) fail(number, "no states");
  Eigen::MatrixXd q(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(actions));
  for (std::size_t s = 0; s < rows.size(); ++s) {
    for (std::size_t a = 0; a < actions; ++a)
      q(static_cast<Eigen::Index>(s), static_cast<Eigen::Index>(a)) = rows[s][a];
  }
  return q;
}

}  // namespace rl
