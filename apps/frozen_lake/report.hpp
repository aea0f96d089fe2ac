#pragma once
// The frozen_lake app's pictures: learning curve, Q-table heatmaps, greedy policy.

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "rl/csv_log.hpp"

namespace rl::app {

/// learning_curve.png: success rate per logging interval and its running mean,
/// with epsilon, against episodes.
void plot_learning_curve(const std::filesystem::path& path, const CsvLog& progress,
                         const std::string& title);

/// q_table.png: one heatmap per action (Left, Down, Right, Up) over the map.
void plot_q_table(const std::filesystem::path& path, const Eigen::MatrixXd& q, int rows, int cols,
                  const std::string& title);

/// policy.png: the map with the greedy action of every non-terminal tile.
void plot_policy(const std::filesystem::path& path, const std::vector<std::string>& desc,
                 const Eigen::MatrixXd& q, const std::string& title);

}  // namespace rl::app
