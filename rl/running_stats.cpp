#include "rl/running_stats.hpp"

#include <stdexcept>
#include <string>

#include "rl/serialize.hpp"

namespace rl {

RunningMeanStd::RunningMeanStd(int size)
    : mean_(Eigen::VectorXd::Zero(size)), variance_(Eigen::VectorXd::Ones(size)) {
  if (size < 1) throw std::invalid_argument("RunningMeanStd: size must be at least 1");
}

void RunningMeanStd::update(const float* sample) {
  const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXf>(sample, size()).cast<double>();
  merge(x, Eigen::VectorXd::Zero(size()), 1.0);
}

void RunningMeanStd::merge(const Eigen::VectorXd& mean, const Eigen::VectorXd& variance,
                           double count) {
  if (mean.size() != size() || variance.size() != size() || !(count > 0)) {
    throw std::invalid_argument("RunningMeanStd::merge: wrong sizes or an empty batch");
  }
  const double total = count_ + count;
  const Eigen::VectorXd delta = mean - mean_;
  mean_ += delta * (count / total);
  const Eigen::VectorXd m2 =
      variance_ * count_ + variance * count + delta.cwiseProduct(delta) * (count_ * count / total);
  variance_ = m2 / total;
  count_ = total;
}

void RunningMeanStd::save(std::ostream& out) const {
  out << "running_mean_std " << size() << ' ';
  write_exact(out, count_);
  for (int i = 0; i < size(); ++i) write_exact(out, mean_[i]), write_exact(out, variance_[i]);
  out << '\n';
}

void RunningMeanStd::load(std::istream& in) {
  std::string tag;
  int n = 0;
  in >> tag >> n;
  if (tag != "running_mean_std" || n != size()) {
    in.setstate(std::ios::failbit);
    return;
  }
  count_ = read_exact(in);
  for (int i = 0; i < size(); ++i) mean_[i] = read_exact(in), variance_[i] = read_exact(in);
}

}  // namespace rl
