#pragma once
// A trainee of this app (tile-coded Sarsa or PPO) whose final evaluation also
// plays the random and the heuristic driver over the same episodes, and whose
// diagnostics say when the learned policy falls short of them.

#include <cstdint>
#include <functional>
#include <memory>
#include <utility>

#include "apps/windy_mountain_car/policy_score.hpp"
#include "rl/env.hpp"

namespace rl::app::windy_mountain_car {

template <class Base>
class ScoredTrainee : public Base {
 public:
  using CarMaker = std::function<std::unique_ptr<Env<Eigen::VectorXf, int>>()>;

  /// `run_seed` draws the random driver's actions; the rest builds Base.
  template <class... BaseArgs>
  ScoredTrainee(std::uint64_t run_seed, CarMaker make_car, BaseArgs&&... base_args)
      : Base(std::forward<BaseArgs>(base_args)...),
        run_seed_(run_seed),
        make_car_(std::move(make_car)) {}

  Evaluation evaluate_policy_file(const std::filesystem::path& path, int episodes,
                                  std::uint64_t seed) override {
    const Evaluation learned = Base::evaluate_policy_file(path, episodes, seed);
    scores_ = score_with_baselines(learned, *make_car_(), seed, run_seed_);
    return learned;
  }
  void diagnose(Diagnostics& diagnostics, const RunFacts& facts) const override {
    Base::diagnose(diagnostics, facts);
    warn_against_baselines(diagnostics, scores_);
  }
  /// The three scores of the last evaluation.
  const Scores& scores() const { return scores_; }

 private:
  std::uint64_t run_seed_;
  CarMaker make_car_;
  Scores scores_;
};

}  // namespace rl::app::windy_mountain_car
