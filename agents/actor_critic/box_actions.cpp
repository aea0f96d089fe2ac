#include "agents/actor_critic/box_actions.hpp"

#include <stdexcept>

namespace rl {
namespace {

torch::Tensor tensor_of(const Eigen::VectorXf& values) {
  return torch::from_blob(const_cast<float*>(values.data()), {values.size()}).clone();
}

}  // namespace

BoxActions::BoxActions(const Box& box, const std::string& agent) : box_(box) {
  if (!box.low.allFinite() || !box.high.allFinite() ||
      !(box.high.array() > box.low.array()).all()) {
    throw std::invalid_argument(agent + ": the action Box must have finite bounds, high above low");
  }
  center_ = tensor_of((box.high + box.low) / 2);
  half_range_ = tensor_of((box.high - box.low) / 2);
}

std::vector<Eigen::VectorXf> BoxActions::env_actions(const torch::Tensor& unit_actions) const {
  const auto actions = from_unit(unit_actions).contiguous();
  const auto n = actions.size(0), dims = actions.size(1);
  std::vector<Eigen::VectorXf> rows(static_cast<std::size_t>(n));
  const float* data = actions.data_ptr<float>();
  for (std::int64_t i = 0; i < n; ++i) {
    rows[static_cast<std::size_t>(i)] = Eigen::Map<const Eigen::VectorXf>(data + i * dims, dims);
  }
  return rows;
}

std::vector<Eigen::VectorXf> BoxActions::uniform(std::size_t n, Rng& rng) const {
  std::vector<Eigen::VectorXf> actions(n);
  for (auto& action : actions) action = box_.sample(rng);
  return actions;
}

}  // namespace rl
