#pragma once
// n-step returns for replay (Sutton, "Learning to predict by the methods of
// temporal differences", 1988; used in Rainbow): each env's last n steps are held
// back, and a transition leaves with the discounted sum of its n rewards, the
// observation n steps later, and gamma^n for the bootstrap term. When an episode
// ends every held step leaves with what is left of it; after a truncation the
// final observation is still bootstrapped from, after a termination it is not.

#include <deque>
#include <functional>
#include <iosfwd>
#include <vector>

namespace rl {

/// What leaves the accumulator, ready for a replay buffer.
struct NStepTransition {
  const float* observation;
  long action;
  float reward;
  const float* next_observation;
  bool terminated;
  bool truncated;
  float discount;
};

class NStepAccumulator {
 public:
  using Sink = std::function<void(const NStepTransition&)>;

  NStepAccumulator(int num_envs, int n, double gamma, int observation_size);

  /// One step of env `env`: (observation, action, reward) and what followed.
  /// `next_observation` is the observation after the step (the final one if the
  /// episode ended). Calls `sink` for every transition that is complete.
  void add(int env, const float* observation, long action, float reward,
           const float* next_observation, bool terminated, bool truncated, const Sink& sink);

  /// The held steps, exactly, for checkpoints.
  void save(std::ostream& out) const;
  void load(std::istream& in);

 private:
  struct Held {
    std::vector<float> observation;
    long action;
    float reward;
  };
  void emit_front(int env, const float* next_observation, bool terminated, bool truncated,
                  const Sink& sink);

  int n_;
  double gamma_;
  int observation_size_;
  std::vector<std::deque<Held>> held_;
};

}  // namespace rl
