#pragma once
// A bounded Box action space as the actor-critic agents see it: the networks
// act in [-1, 1]^dims, the env and the replay buffer in the Box's own units.

#include <torch/torch.h>

#include <Eigen/Core>
#include <vector>

#include "rl/spaces.hpp"

namespace rl {

class BoxActions {
 public:
  /// Throws std::invalid_argument (prefixed by `agent`) unless every bound is
  /// finite and high > low.
  BoxActions(const Box& box, const std::string& agent);

  /// Env actions [B, dims] -> [-1, 1], and back.
  torch::Tensor to_unit(const torch::Tensor& actions) const {
    return (actions - center_) / half_range_;
  }
  torch::Tensor from_unit(const torch::Tensor& actions) const {
    return center_ + half_range_ * actions;
  }
  /// Unit actions [B, dims] as one env action per row, in the Box's units.
  std::vector<Eigen::VectorXf> env_actions(const torch::Tensor& unit_actions) const;
  /// `n` actions uniform in the Box (the random start before learning).
  std::vector<Eigen::VectorXf> uniform(std::size_t n, Rng& rng) const;
  /// Whether `other` is this Box (an env's, checked against the agent's).
  bool same_as(const Box& other) const {
    return other.size() == dims() && other.low == box_.low && other.high == box_.high;
  }

  const Box& box() const { return box_; }
  int dims() const { return box_.size(); }

 private:
  Box box_;
  torch::Tensor center_, half_range_;
};

}  // namespace rl
