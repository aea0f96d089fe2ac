#pragma once
// The saved form of a tabular policy: a CSV file with one row per state,
// "state,q0,q1,...", written atomically. Loading checks every line and names the
// file and line of anything malformed.

#include <Eigen/Core>
#include <filesystem>

namespace rl {

void save_q_table(const std::filesystem::path& path, const Eigen::MatrixXd& q);

/// Throws std::runtime_error naming the file (and line) if it is unreadable,
/// malformed, or has rows of different widths or out of order.
Eigen::MatrixXd load_q_table(const std::filesystem::path& path);

}  // namespace rl
