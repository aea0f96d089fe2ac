#include "agents/tabular/tabular_agent.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "rl/config.hpp"

namespace rl {

void TabularConfig::validate() const {
  alpha.validate("alpha");
  epsilon.validate("epsilon");
  for (double a : {alpha.start, alpha.end}) {
    if (!(a > 0.0 && a <= 1.0)) {
      throw std::invalid_argument(fmt::format("alpha must be in (0, 1], got {}", a));
    }
  }
  for (double e : {epsilon.start, epsilon.end}) {
    if (!(e >= 0.0 && e <= 1.0)) {
      throw std::invalid_argument(fmt::format("epsilon must be in [0, 1], got {}", e));
    }
  }
  if (!(gamma >= 0.0 && gamma <= 1.0)) {
    throw std::invalid_argument(fmt::format("gamma must be in [0, 1], got {}", gamma));
  }
  if (tie_break != "random" && tie_break != "first") {
    throw std::invalid_argument("tie_break must be random or first, got " + tie_break);
  }
  if (!std::isfinite(initial_q)) throw std::invalid_argument("initial_q must be finite");
}

void TabularConfig::bind(Config& config, const std::string& prefix) {
  bind_schedule(config, prefix + "alpha", &alpha);
  config.bind(prefix + "gamma", &gamma, "discount factor in [0, 1]");
  bind_schedule(config, prefix + "epsilon", &epsilon);
  config.bind_choice(prefix + "tie_break", &tie_break, {"random", "first"},
                     "greedy choice among equal Q-values");
  config.bind(prefix + "initial_q", &initial_q, "initial value of every Q-table entry");
}

TabularAgent::TabularAgent(int num_states, int num_actions, TabularConfig config,
                           std::uint64_t seed)
    : config_(std::move(config)), rng_(seed) {
  config_.validate();
  if (num_states <= 0 || num_actions <= 0) {
    throw std::invalid_argument(
        fmt::format("TabularAgent: needs at least one state and action, got {} and {}", num_states,
                    num_actions));
  }
  q_ = Eigen::MatrixXd::Constant(num_states, num_actions, config_.initial_q);
}

EpisodeRecord TabularAgent::train_episode(DiscreteEnv& env,
                                          std::optional<std::uint64_t> reset_seed) {
  EpisodeRecord record;
  int state = env.reset(reset_seed);
  int action = explore(state);
  while (true) {
    const auto step = env.step(action);
    // The next action is chosen before the update, from the same policy, so that
    // on-policy methods learn about the action actually taken next.
    const int next_action = step.terminated ? -1 : explore(step.observation);
    learn({state, action, step.reward, step.observation, step.terminated}, next_action);
    ++steps_;
    record.episode_return += step.reward;
    record.length += 1;
    if (step.done()) {
      record.terminated = step.terminated;
      last_state_ = step.observation;
      break;
    }
    state = step.observation;
    action = next_action;
  }
  ++episodes_;
  return record;
}

int TabularAgent::explore(int state) {
  if (uniform01(rng_) < epsilon()) return uniform_int(rng_, num_actions());
  return greedy(state, rng_);
}

int TabularAgent::greedy(int state, Rng& rng) const { return argmax_row(q_, state, rng); }

int TabularAgent::argmax_row(const Eigen::MatrixXd& table, int state, Rng& rng) const {
  // A row of the (column-major) table: its entries are `rows` apart.
  return argmax(table.data() + state, static_cast<int>(table.cols()),
                static_cast<int>(table.rows()), config_.tie_break, rng);
}

int argmax(const double* values, int n, int stride, const std::string& tie_break, Rng& rng) {
  const auto value = [&](int a) { return values[static_cast<std::ptrdiff_t>(a) * stride]; };
  int best = 0;
  if (tie_break == "first") {
    for (int a = 1; a < n; ++a) {
      if (value(a) > value(best)) best = a;
    }
    return best;
  }
  // Uniform among the tied maxima, by reservoir sampling in one pass.
  int ties = 0;
  double best_value = -std::numeric_limits<double>::infinity();
  for (int a = 0; a < n; ++a) {
    if (value(a) > best_value) {
      best_value = value(a), best = a, ties = 1;
    } else if (value(a) == best_value && uniform_int(rng, ++ties) == 0) {
      best = a;
    }
  }
  return best;
}

double TabularAgent::expected_q(int state) const {
  // Epsilon spread evenly over all actions, the rest on a greedy action; every tied
  // greedy action has the same value, so the tie rule does not change the sum.
  const auto row = q_.row(state);
  const double eps = epsilon();
  return eps / static_cast<double>(row.size()) * row.sum() + (1.0 - eps) * row.maxCoeff();
}

void TabularAgent::set_q_table(const Eigen::MatrixXd& q) {
  if (q.rows() != q_.rows() || q.cols() != q_.cols()) {
    throw std::invalid_argument(
        fmt::format("Q-table has shape {}x{}, the agent expects {}x{} (states x actions)", q.rows(),
                    q.cols(), q_.rows(), q_.cols()));
  }
  if (!q.allFinite()) throw std::invalid_argument("Q-table has non-finite values");
  q_ = q;
}

double TabularAgent::learn(const Transition& t, int next_action) {
  const double bootstrap =
      t.terminated ? 0.0 : config_.gamma * next_value(t.next_state, next_action);
  return move_toward(q_, t.state, t.action, t.reward + bootstrap);
}

double TabularAgent::next_value(int next_state, int /*next_action*/) const {
  return max_q(next_state);
}

double TabularAgent::move_toward(Eigen::MatrixXd& table, int state, int action, double target) {
  const double td_error = target - table(state, action);
  table(state, action) += alpha() * td_error;
  max_td_error_ = max_keeping_nan(max_td_error_, std::abs(td_error));
  return td_error;
}

double TabularAgent::take_max_td_error() {
  const double value = max_td_error_;
  max_td_error_ = 0.0;
  return value;
}

}  // namespace rl
