#include "rl/normalize.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "rl/serialize.hpp"

namespace rl {

RewardScaler::RewardScaler(int num_envs, double gamma)
    : gamma_(gamma), returns_(static_cast<std::size_t>(num_envs), 0.0) {
  if (num_envs < 1) throw std::invalid_argument("RewardScaler: needs at least one env");
  if (!(gamma >= 0 && gamma <= 1)) throw std::invalid_argument("RewardScaler: gamma in [0, 1]");
}

double RewardScaler::scale(int i, double reward, bool episode_ended) {
  double& discounted = returns_.at(static_cast<std::size_t>(i));
  discounted = discounted * gamma_ + reward;
  if (updating_) {
    const float sample = static_cast<float>(discounted);
    stats_.update(&sample);
  }
  if (episode_ended) discounted = 0;
  return reward / std::sqrt(stats_.variance()[0] + kNormalizeEpsilon);
}

void RewardScaler::save(std::ostream& out) const {
  out << "reward_scaler " << returns_.size() << ' ';
  for (double r : returns_) write_exact(out, r);
  out << '\n';
  stats_.save(out);
}

void RewardScaler::load(std::istream& in) {
  std::string tag;
  std::size_t n = 0;
  in >> tag >> n;
  if (tag != "reward_scaler" || n != returns_.size()) {
    in.setstate(std::ios::failbit);
    return;
  }
  for (double& r : returns_) r = read_exact(in);
  stats_.load(in);
}

}  // namespace rl
