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
// RewardScaler is the reward half for agents that scale rewards as they store
// them (PPO's normalize_reward), leaving the env and the reported returns raw.
//
// A policy trained on normalised observations is exported with the
// statistics (PolicyExportOptions::observation_mean/variance), so the saved
// module normalises its input itself.

#include <memory>
#include <vector>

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

/// The reward half on its own, for agents that scale rewards where they store
/// them (so that the env and the reported returns stay raw): one discounted
/// return per env, pooled statistics.
class RewardScaler {
 public:
  RewardScaler(int num_envs, double gamma);

  /// Env i's reward, scaled; `episode_ended` restarts its discounted return
  /// after this step. Frozen (set_updating(false)), the statistics stay put.
  double scale(int i, double reward, bool episode_ended);
  void set_updating(bool updating) { updating_ = updating; }
  const RunningMeanStd& stats() const { return stats_; }

  void save(std::ostream& out) const;
  void load(std::istream& in);

 private:
  double gamma_;
  std::vector<double> returns_;
  RunningMeanStd stats_{1};
  bool updating_ = true;
};

/// Scales env `index`'s rewards with a RewardScaler that a vector env's
/// wrappers share.
template <class Obs, class Act>
class NormalizeReward : public Wrapper<Obs, Act> {
 public:
  NormalizeReward(std::unique_ptr<Env<Obs, Act>> inner, std::shared_ptr<RewardScaler> scaler,
                  int index);

 protected:
  StepStatus do_step(const Act& action, ObservationRef<Obs> out) override {
    StepStatus status = Wrapper<Obs, Act>::do_step(action, out);
    status.reward = scaler_->scale(index_, status.reward, status.done());
    return status;
  }

 private:
  std::shared_ptr<RewardScaler> scaler_;
  int index_;
};

// --- implementation ---------------------------------------------------------------

namespace detail {
template <class Env>
const Space& checked_space(const std::unique_ptr<Env>& env) {
  if (!env) throw std::invalid_argument("NormalizeObservation: the wrapped env is null");
  return env->observation_space();
}
// A box of the same shape as `space` (an image stays an image), without bounds.
inline Box unbounded_like(const Space& space) {
  return Box(std::get<Box>(space).shape, -std::numeric_limits<float>::infinity(),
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
                                           std::shared_ptr<RewardScaler> scaler, int index)
    : Wrapper<Obs, Act>(std::move(inner)), scaler_(std::move(scaler)), index_(index) {
  if (!scaler_) throw std::invalid_argument("NormalizeReward: no scaler");
}

}  // namespace rl
