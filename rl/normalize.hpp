#pragma once
// Observation and reward normalisation, as Gymnasium 1.2's NormalizeObservation
// and NormalizeReward wrappers: observations become (obs - mean) / sqrt(var +
// 1e-8) with running statistics of the observations seen; rewards are divided
// by sqrt(var + 1e-8) of a running estimate of the discounted return, so that
// returns have roughly unit scale. The statistics are shared (a shared_ptr):
// give one to every env of a vector env and they pool their samples, as
// Stable-Baselines3's VecNormalize does. Freeze them (set_updating(false)) to
// evaluate without changing them. The discounted return restarts at 0 with
// every episode (Gymnasium carries it over truncations; a new episode owes
// nothing to the last one's rewards).
//
// A policy trained on normalised observations is exported with the
// statistics (PolicyExportOptions::observation_mean/variance), so the saved
// module normalises its input itself.

#include <memory>

#include "rl/env.hpp"
#include "rl/running_stats.hpp"

namespace rl {

inline constexpr double kNormalizeEpsilon = 1e-8;

/// The statistics one NormalizeObservation or NormalizeReward family shares.
struct NormalizerStats {
  explicit NormalizerStats(int size) : stats(size) {}
  RunningMeanStd stats;
  bool updating = true;
};

template <class Act>
class NormalizeObservation : public Wrapper<Eigen::VectorXf, Act> {
 public:
  NormalizeObservation(std::unique_ptr<Env<Eigen::VectorXf, Act>> inner,
                       std::shared_ptr<NormalizerStats> stats);

  const NormalizerStats& stats() const { return *stats_; }

 protected:
  void do_reset(std::optional<std::uint64_t> seed, Eigen::Ref<Eigen::VectorXf> out) override {
    Wrapper<Eigen::VectorXf, Act>::do_reset(seed, out);
    normalize(out);
  }
  StepStatus do_step(const Act& action, Eigen::Ref<Eigen::VectorXf> out) override {
    const StepStatus status = Wrapper<Eigen::VectorXf, Act>::do_step(action, out);
    normalize(out);
    return status;
  }

 private:
  void normalize(Eigen::Ref<Eigen::VectorXf> out);
  std::shared_ptr<NormalizerStats> stats_;
};

template <class Obs, class Act>
class NormalizeReward : public Wrapper<Obs, Act> {
 public:
  NormalizeReward(std::unique_ptr<Env<Obs, Act>> inner, std::shared_ptr<NormalizerStats> stats,
                  double gamma);

 protected:
  void do_reset(std::optional<std::uint64_t> seed, ObservationRef<Obs> out) override {
    discounted_return_ = 0;
    Wrapper<Obs, Act>::do_reset(seed, out);
  }
  StepStatus do_step(const Act& action, ObservationRef<Obs> out) override;

 private:
  std::shared_ptr<NormalizerStats> stats_;
  double gamma_;
  double discounted_return_ = 0;
};

// --- implementation ---------------------------------------------------------------

namespace detail {
template <class Env>
const Space& checked_space(const std::unique_ptr<Env>& env) {
  if (!env) throw std::invalid_argument("NormalizeObservation: the wrapped env is null");
  return env->observation_space();
}
inline Box unbounded_like(const Space& space) {
  return Box(std::get<Box>(space).size(), -std::numeric_limits<float>::infinity(),
             std::numeric_limits<float>::infinity());
}
}  // namespace detail

template <class Act>
NormalizeObservation<Act>::NormalizeObservation(std::unique_ptr<Env<Eigen::VectorXf, Act>> inner,
                                                std::shared_ptr<NormalizerStats> stats)
    : Wrapper<Eigen::VectorXf, Act>(std::move(inner),
                                    detail::unbounded_like(detail::checked_space(inner))),
      stats_(std::move(stats)) {
  if (!stats_ || stats_->stats.size() != std::get<Box>(this->observation_space()).size()) {
    throw std::invalid_argument("NormalizeObservation: statistics of the wrong size");
  }
}

template <class Act>
void NormalizeObservation<Act>::normalize(Eigen::Ref<Eigen::VectorXf> out) {
  if (stats_->updating) stats_->stats.update(out.data());
  const auto& s = stats_->stats;
  out = ((out.template cast<double>() - s.mean()).array() /
         (s.variance().array() + kNormalizeEpsilon).sqrt())
            .matrix()
            .template cast<float>();
}

template <class Obs, class Act>
NormalizeReward<Obs, Act>::NormalizeReward(std::unique_ptr<Env<Obs, Act>> inner,
                                           std::shared_ptr<NormalizerStats> stats, double gamma)
    : Wrapper<Obs, Act>(std::move(inner)), stats_(std::move(stats)), gamma_(gamma) {
  if (!stats_ || stats_->stats.size() != 1) {
    throw std::invalid_argument("NormalizeReward: needs statistics of size 1");
  }
  if (!(gamma >= 0 && gamma <= 1)) throw std::invalid_argument("NormalizeReward: gamma in [0, 1]");
}

template <class Obs, class Act>
StepStatus NormalizeReward<Obs, Act>::do_step(const Act& action, ObservationRef<Obs> out) {
  StepStatus status = Wrapper<Obs, Act>::do_step(action, out);
  discounted_return_ = discounted_return_ * gamma_ + status.reward;
  if (stats_->updating) {
    const float sample = static_cast<float>(discounted_return_);
    stats_->stats.update(&sample);
  }
  status.reward /= std::sqrt(stats_->stats.variance()[0] + kNormalizeEpsilon);
  return status;
}

}  // namespace rl
