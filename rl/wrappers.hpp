#pragma once
// The standard wrappers: TimeLimit (Gymnasium's TimeLimit), EpisodeStatistics
// (Gymnasium's RecordEpisodeStatistics) and ScaleObservation (a fixed
// per-component factor, as Gymnasium's TransformObservation with a product).

#include <Eigen/Core>
#include <deque>
#include <istream>
#include <optional>
#include <ostream>

#include "rl/env.hpp"

namespace rl {

/// Ends an episode with `truncated = true` once it has lasted `max_episode_steps`
/// steps. A time limit is not a terminal state: agents must still bootstrap from
/// the last observation, which is why `terminated` is left as the env said.
template <class Obs, class Act>
class TimeLimit : public Wrapper<Obs, Act> {
 public:
  TimeLimit(std::unique_ptr<Env<Obs, Act>> inner, int max_episode_steps)
      : Wrapper<Obs, Act>(std::move(inner)), max_episode_steps_(max_episode_steps) {
    if (max_episode_steps <= 0) {
      throw std::invalid_argument("TimeLimit: max_episode_steps must be positive, got " +
                                  std::to_string(max_episode_steps));
    }
  }

  std::optional<int> max_episode_steps() const override { return max_episode_steps_; }
  int elapsed_steps() const { return elapsed_steps_; }

 protected:
  void save_state(std::ostream& out) const override {
    out << "time_limit " << elapsed_steps_ << '\n';
    Wrapper<Obs, Act>::save_state(out);
  }
  void load_state(std::istream& in) override {
    std::string tag;
    in >> tag >> elapsed_steps_;
    if (tag != "time_limit") in.setstate(std::ios::failbit);
    Wrapper<Obs, Act>::load_state(in);
  }
  void do_reset(std::optional<std::uint64_t> seed, ObservationRef<Obs> out) override {
    elapsed_steps_ = 0;
    Wrapper<Obs, Act>::do_reset(seed, out);
  }
  StepStatus do_step(const Act& action, ObservationRef<Obs> out) override {
    StepStatus status = Wrapper<Obs, Act>::do_step(action, out);
    if (++elapsed_steps_ >= max_episode_steps_) status.truncated = true;
    return status;
  }

 private:
  int max_episode_steps_;
  int elapsed_steps_ = 0;
};

/// Multiplies each component of a Box observation by a fixed positive factor:
/// inputs of very different magnitudes (a price near 100 beside a cash balance
/// near 10,000) brought to order one for a network. A policy trained on the
/// scaled observations needs the same factors when it is deployed.
template <class Act>
class ScaleObservation : public Wrapper<Eigen::VectorXf, Act> {
 public:
  ScaleObservation(std::unique_ptr<Env<Eigen::VectorXf, Act>> inner, Eigen::VectorXf scale)
      : Wrapper<Eigen::VectorXf, Act>(std::move(inner), scaled_space(inner, scale)),
        scale_(std::move(scale)) {}

  const Eigen::VectorXf& scale() const { return scale_; }

 protected:
  void do_reset(std::optional<std::uint64_t> seed, ObservationRef<Eigen::VectorXf> out) override {
    Wrapper<Eigen::VectorXf, Act>::do_reset(seed, out);
    out.array() *= scale_.array();
  }
  StepStatus do_step(const Act& action, ObservationRef<Eigen::VectorXf> out) override {
    const StepStatus status = Wrapper<Eigen::VectorXf, Act>::do_step(action, out);
    out.array() *= scale_.array();
    return status;
  }

 private:
  static Space scaled_space(const std::unique_ptr<Env<Eigen::VectorXf, Act>>& inner,
                            const Eigen::VectorXf& scale) {
    if (!inner) throw std::invalid_argument("ScaleObservation: the wrapped env is null");
    const auto* box = std::get_if<Box>(&inner->observation_space());
    if (box == nullptr || box->size() != scale.size()) {
      throw std::invalid_argument("ScaleObservation: " + inner->name() +
                                  "'s observations are not a Box of " +
                                  std::to_string(scale.size()) + " values");
    }
    if (!(scale.array() > 0).all() || !scale.allFinite()) {
      throw std::invalid_argument("ScaleObservation: every factor must be positive and finite");
    }
    return Box(box->shape, box->low.cwiseProduct(scale), box->high.cwiseProduct(scale));
  }

  Eigen::VectorXf scale_;
};

/// Return and length of one finished episode.
struct EpisodeRecord {
  double episode_return = 0.0;
  int length = 0;
  bool terminated = false;
};

/// Records the return and length of every episode that ends, keeping the last
/// `window` of them for running means.
template <class Obs, class Act>
class EpisodeStatistics : public Wrapper<Obs, Act> {
 public:
  explicit EpisodeStatistics(std::unique_ptr<Env<Obs, Act>> inner, std::size_t window = 100)
      : Wrapper<Obs, Act>(std::move(inner)), window_(window) {}

  /// The episode that ended last, if any did.
  const std::optional<EpisodeRecord>& last_episode() const { return last_; }
  const std::deque<EpisodeRecord>& recent() const { return recent_; }
  long episodes_finished() const { return finished_; }

 protected:
  void do_reset(std::optional<std::uint64_t> seed, ObservationRef<Obs> out) override {
    current_ = {};
    Wrapper<Obs, Act>::do_reset(seed, out);
  }
  StepStatus do_step(const Act& action, ObservationRef<Obs> out) override {
    StepStatus result = Wrapper<Obs, Act>::do_step(action, out);
    current_.episode_return += result.reward;
    current_.length += 1;
    if (result.done()) {
      current_.terminated = result.terminated;
      last_ = current_;
      recent_.push_back(current_);
      if (recent_.size() > window_) recent_.pop_front();
      ++finished_;
    }
    return result;
  }

 private:
  std::size_t window_;
  EpisodeRecord current_;
  std::optional<EpisodeRecord> last_;
  std::deque<EpisodeRecord> recent_;
  long finished_ = 0;
};

}  // namespace rl
