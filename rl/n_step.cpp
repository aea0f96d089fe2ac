#include "rl/n_step.hpp"

#include <cmath>
#include <stdexcept>

namespace rl {

NStepAccumulator::NStepAccumulator(int num_envs, int n, double gamma, int observation_size)
    : n_(n),
      gamma_(gamma),
      observation_size_(observation_size),
      held_(static_cast<std::size_t>(num_envs)) {
  if (n < 1) throw std::invalid_argument("n_step must be at least 1");
}

void NStepAccumulator::emit_front(int env, const float* next_observation, bool terminated,
                                  bool truncated, const Sink& sink) {
  auto& queue = held_[static_cast<std::size_t>(env)];
  double total = 0.0, discount = 1.0;
  for (const Held& h : queue) {
    total += discount * h.reward;
    discount *= gamma_;
  }
  const Held& front = queue.front();
  sink({front.observation.data(), front.action, static_cast<float>(total), next_observation,
        terminated, truncated, static_cast<float>(discount)});
  queue.pop_front();
}

void NStepAccumulator::add(int env, const float* observation, long action, float reward,
                           const float* next_observation, bool terminated, bool truncated,
                           const Sink& sink) {
  auto& queue = held_[static_cast<std::size_t>(env)];
  if (n_ == 1) {  // nothing to hold back
    sink({observation, action, reward, next_observation, terminated, truncated,
          static_cast<float>(gamma_)});
    return;
  }
  queue.push_back(
      {std::vector<float>(observation, observation + observation_size_), action, reward});
  if (terminated || truncated) {
    while (!queue.empty()) emit_front(env, next_observation, terminated, truncated, sink);
  } else if (static_cast<int>(queue.size()) == n_) {
    emit_front(env, next_observation, false, false, sink);
  }
}

}  // namespace rl
