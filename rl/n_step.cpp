#include "rl/n_step.hpp"

#include <cmath>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>

#include "rl/serialize.hpp"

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

void NStepAccumulator::save(std::ostream& out) const {
  out << "n_step " << held_.size() << '\n';
  for (const auto& queue : held_) {
    out << queue.size() << ' ';
    for (const Held& h : queue) {
      out << h.action << ' ';
      write_exact(out, h.reward);
      for (float x : h.observation) write_exact(out, x);
    }
    out << '\n';
  }
}

void NStepAccumulator::load(std::istream& in) {
  std::string tag;
  std::size_t envs = 0;
  in >> tag >> envs;
  if (tag != "n_step" || envs != held_.size())
    throw std::runtime_error("n-step state is malformed");
  for (auto& queue : held_) {
    std::size_t count = 0;
    in >> count;
    queue.clear();
    for (std::size_t i = 0; i < count && in; ++i) {
      Held h{std::vector<float>(static_cast<std::size_t>(observation_size_)), 0, 0.0f};
      in >> h.action;
      h.reward = static_cast<float>(read_exact(in));
      for (float& x : h.observation) x = static_cast<float>(read_exact(in));
      queue.push_back(std::move(h));
    }
  }
  if (!in) throw std::runtime_error("n-step state is malformed");
}

}  // namespace rl
