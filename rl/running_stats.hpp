#pragma once
// Running mean and variance of a stream of vectors, merged batch by batch with
// Chan et al.'s parallel update (as Gymnasium's and Stable-Baselines3's
// RunningMeanStd, which start from a count of 1e-4 so that the first batch
// dominates at once without dividing by zero).

#include <Eigen/Core>
#include <istream>
#include <ostream>

namespace rl {

class RunningMeanStd {
 public:
  explicit RunningMeanStd(int size);

  int size() const { return static_cast<int>(mean_.size()); }
  /// Adds one sample of size() values.
  void update(const float* sample);
  /// Adds a batch with the given mean, (population) variance and count.
  void merge(const Eigen::VectorXd& mean, const Eigen::VectorXd& variance, double count);

  const Eigen::VectorXd& mean() const { return mean_; }
  const Eigen::VectorXd& variance() const { return variance_; }
  double count() const { return count_; }

  /// Exact text round trip, for checkpoints.
  void save(std::ostream& out) const;
  void load(std::istream& in);

 private:
  Eigen::VectorXd mean_, variance_;
  double count_ = 1e-4;
};

}  // namespace rl
